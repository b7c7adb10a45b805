#include "language/event_teller.hpp"

#include <fmt/format.h>

#include "language/json.hpp"

namespace slp {

namespace {

std::string six(const Vector6& v) {
  return fmt::format("[{},{},{},{},{},{}]", json_number(v[0]), json_number(v[1]), json_number(v[2]),
                     json_number(v[3]), json_number(v[4]), json_number(v[5]));
}

// `(x, y, z, o, a, t)` for people: six significant digits.
std::string pose_text(const Pose& p) {
  const Vector6& v = p.vector();
  return fmt::format("({:.6g}, {:.6g}, {:.6g}, {:.6g}, {:.6g}, {:.6g})", v[0], v[1], v[2], v[3], v[4], v[5]);
}

}  // namespace

void EventTeller::tell(EventKind kind, const SourceRange& site, std::string what, std::string fields) {
  RunEvent e;
  e.kind = kind;
  e.cycle = cycle_;
  if (engine_) e.time_s = engine_->simulated_time_s();
  if (site.file) e.site = fmt::format("{}:{}:{}", site.file_name(), site.begin.line, site.begin.column);
  e.what = std::move(what);
  e.fields = std::move(fields);
  sink_->event(e);
}

void EventTeller::servo_begin(const SourceRange& site, std::string_view actuator, std::string_view state,
                              std::size_t conditions) {
  if (!wanted(EventKind::servo_begin)) return;
  // A feed-forward names no actuator: it reads `conditions` components and moves nothing.
  tell(EventKind::servo_begin, site,
       actuator.empty()
           ? fmt::format("feed-forward at {} ({} component{})", state, conditions, conditions == 1 ? "" : "s")
       : state.empty()
           ? fmt::format("servo of {} ({} condition{})", actuator, conditions, conditions == 1 ? "" : "s")
           : fmt::format("servo of {} at {} ({} condition{})", actuator, state, conditions,
                         conditions == 1 ? "" : "s"),
       fmt::format("\"actuator\":{},\"state\":{},\"conditions\":{}", json_string(actuator),
                   state.empty() ? "null" : json_string(state), conditions));
}

void EventTeller::guard_stop(const SourceRange& site, std::string_view actuator, std::string_view test,
                             int increments) {
  if (!wanted(EventKind::guard_stop)) return;
  tell(EventKind::guard_stop, site,
       fmt::format("{} stopped: `{}` held after {} increment{}", actuator, test, increments,
                   increments == 1 ? "" : "s"),
       fmt::format("\"actuator\":{},\"test\":{},\"increments\":{}", json_string(actuator), json_string(test),
                   increments));
}

void EventTeller::fault(const SourceRange& site, std::string_view kind, std::string_view message,
                        bool handled) {
  if (!wanted(EventKind::fault)) return;
  tell(EventKind::fault, site, fmt::format("{} fault: {}", kind, message),
       fmt::format("\"fault\":{},\"message\":{},\"handled\":{}", json_string(kind), json_string(message),
                   handled ? "true" : "false"));
}

void EventTeller::handler(const SourceRange& handler, std::string_view kind) {
  if (!wanted(EventKind::handler)) return;
  tell(EventKind::handler, handler, fmt::format("the ON handler here runs for the {} fault", kind),
       fmt::format("\"fault\":{}", json_string(kind)));
}

void EventTeller::retry(const SourceRange& site, long long attempt, long long limit) {
  if (!wanted(EventKind::retry)) return;
  tell(EventKind::retry, site,
       attempt <= limit
           ? fmt::format("retry {} of at most {}", attempt, limit)
           : fmt::format("retried {} time{} already: the fault goes on", limit, limit == 1 ? "" : "s"),
       fmt::format("\"count\":{},\"limit\":{},\"retried\":{}", attempt, limit,
                   attempt <= limit ? "true" : "false"));
}

void EventTeller::raise(const SourceRange& site, std::string_view kind, std::string_view message) {
  if (!wanted(EventKind::raise)) return;
  tell(EventKind::raise, site, fmt::format("RAISE: the {} fault goes on: {}", kind, message),
       fmt::format("\"fault\":{},\"message\":{}", json_string(kind), json_string(message)));
}

void EventTeller::search(const SourceRange& site, std::string_view state, int points,
                         const std::optional<Correction>& offset) {
  if (!wanted(EventKind::search)) return;
  if (offset) {
    const Eigen::Vector3d& t = offset->translation;
    tell(
        EventKind::search, site,
        fmt::format("search around {}: found after {} point{}, ({:.6g}, {:.6g}, {:.6g}) mm from its estimate",
                    state, points, points == 1 ? "" : "s", t.x(), t.y(), t.z()),
        fmt::format("\"state\":{},\"points\":{},\"found\":true,\"offset_mm\":[{},{},{}]", json_string(state),
                    points, json_number(t.x()), json_number(t.y()), json_number(t.z())));
  } else {
    tell(EventKind::search, site,
         fmt::format("search around {}: not found at any of {} point{}", state, points,
                     points == 1 ? "" : "s"),
         fmt::format("\"state\":{},\"points\":{},\"found\":false,\"offset_mm\":null", json_string(state),
                     points));
  }
}

void EventTeller::io_set(const SourceRange& site, std::string_view channel, bool on) {
  if (!wanted(EventKind::io_set)) return;
  tell(EventKind::io_set, site, fmt::format("{} set {}", channel, on ? "ON" : "OFF"),
       fmt::format("\"channel\":{},\"level\":{}", json_string(channel), on ? "\"ON\"" : "\"OFF\""));
}

void EventTeller::io_wait(const SourceRange& site, std::string_view channel, bool on, double waited_s,
                          double limit_s, bool met) {
  if (!wanted(EventKind::io_wait)) return;
  tell(EventKind::io_wait, site,
       met ? fmt::format("{} read {} after {:.6g} s", channel, on ? "ON" : "OFF", waited_s)
           : fmt::format("{} did not read {} within {:.6g} s", channel, on ? "ON" : "OFF", limit_s),
       fmt::format("\"for\":\"input\",\"channel\":{},\"level\":{},\"waited_s\":{},\"limit_s\":{},\"met\":{}",
                   json_string(channel), on ? "\"ON\"" : "\"OFF\"", json_number(waited_s),
                   json_number(limit_s), met ? "true" : "false"));
}

void EventTeller::wait(const SourceRange& site, double seconds) {
  if (!wanted(EventKind::io_wait)) return;
  tell(EventKind::io_wait, site, fmt::format("waited {:.6g} s", seconds),
       fmt::format("\"for\":\"time\",\"waited_s\":{}", json_number(seconds)));
}

void EventTeller::feed_forward(const SourceRange& site, std::string_view state, const Pose& before,
                               const Pose& after) {
  if (!wanted(EventKind::feed_forward)) return;
  tell(EventKind::feed_forward, site,
       fmt::format("{} estimated at {}, was {}", state, pose_text(after), pose_text(before)),
       fmt::format("\"state\":{},\"before\":{},\"after\":{}", json_string(state), six(before.vector()),
                   six(after.vector())));
}

void EventTeller::feedback(const SourceRange& site, std::string_view state, const Pose& before,
                           const Pose& after) {
  if (!wanted(EventKind::feedback)) return;
  tell(EventKind::feedback, site,
       fmt::format("long-term feedback moved {} to {}, was {}", state, pose_text(after), pose_text(before)),
       fmt::format("\"state\":{},\"before\":{},\"after\":{}", json_string(state), six(before.vector()),
                   six(after.vector())));
}

}  // namespace slp
