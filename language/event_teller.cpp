#include "language/event_teller.hpp"

#include <fmt/format.h>

#include <iterator>

#include "language/json.hpp"
#include "language/number_text.hpp"

namespace slp {

namespace {

// Appends to `out` piece by piece, each event's words and fields formatted straight into its
// strings (no temporary string a number or a name).
void put(std::string& out, std::string_view text) { out.append(text); }
void put_count(std::string& out, long long n, std::string_view noun) {
  append_integer(out, n);
  out += ' ';
  out.append(noun);
  if (n != 1) out += 's';
}

// `[x,y,z,o,a,t]`, every digit.
void put_six(std::string& out, const Vector6& v) {
  out += '[';
  for (int i = 0; i < 6; ++i) {
    if (i > 0) out += ',';
    append_json_number(out, v[i]);
  }
  out += ']';
}

// `(x, y, z, o, a, t)` for people: six significant digits.
void put_pose(std::string& out, const Pose& p) {
  const Vector6& v = p.vector();
  out += '(';
  for (int i = 0; i < 6; ++i) {
    if (i > 0) out += ", ";
    append_general(out, v[i], 6);
  }
  out += ')';
}

// `"name":` then the JSON string.
void put_member(std::string& out, std::string_view name, std::string_view text) {
  out += '"';
  out.append(name);
  out += "\":";
  append_json_string(out, text);
}

// A state's estimate before and after (a feed-forward's, long-term feedback's) as JSON members.
void put_state_move(std::string& out, std::string_view state, const Pose& before, const Pose& after) {
  put_member(out, "state", state);
  put(out, ",\"before\":");
  put_six(out, before.vector());
  put(out, ",\"after\":");
  put_six(out, after.vector());
}

}  // namespace

void EventTeller::tell(const SourceRange& site) {
  RunEvent& e = event_;
  e.cycle = cycle_;
  e.time_s = engine_ ? std::optional<double>(engine_->simulated_time_s()) : std::nullopt;
  e.site.clear();
  if (site.file) {
    e.site.append(site.file_name());
    e.site += ':';
    append_integer(e.site, site.begin.line);
    e.site += ':';
    append_integer(e.site, site.begin.column);
  }
  sink_->event(e);
}

void EventTeller::servo_begin(const SourceRange& site, std::string_view actuator, std::string_view state,
                              std::size_t conditions) {
  if (!wanted(EventKind::servo_begin)) return;
  // A feed-forward names no actuator: it reads `conditions` components and moves nothing.
  std::string& what = event_.what;
  const auto n = static_cast<long long>(conditions);
  if (actuator.empty()) {
    put(what, "feed-forward at ");
    put(what, state);
    put(what, " (");
    put_count(what, n, "component");
  } else {
    put(what, "servo of ");
    put(what, actuator);
    if (!state.empty()) {
      put(what, " at ");
      put(what, state);
    }
    put(what, " (");
    put_count(what, n, "condition");
  }
  what += ')';
  if (fields()) {
    std::string& f = event_.fields;
    put_member(f, "actuator", actuator);
    put(f, ",\"state\":");
    if (state.empty()) {
      put(f, "null");
    } else {
      append_json_string(f, state);
    }
    put(f, ",\"conditions\":");
    append_integer(f, n);
  }
  tell(site);
}

void EventTeller::guard_stop(const SourceRange& site, std::string_view actuator, std::string_view test,
                             int increments) {
  if (!wanted(EventKind::guard_stop)) return;
  std::string& what = event_.what;
  put(what, actuator);
  put(what, " stopped: `");
  put(what, test);
  put(what, "` held after ");
  put_count(what, increments, "increment");
  if (fields()) {
    std::string& f = event_.fields;
    put_member(f, "actuator", actuator);
    f += ',';
    put_member(f, "test", test);
    put(f, ",\"increments\":");
    append_integer(f, increments);
  }
  tell(site);
}

void EventTeller::fault(const SourceRange& site, std::string_view kind, std::string_view message,
                        bool handled) {
  if (!wanted(EventKind::fault)) return;
  std::string& what = event_.what;
  put(what, kind);
  put(what, " fault: ");
  put(what, message);
  if (fields()) {
    std::string& f = event_.fields;
    put_member(f, "fault", kind);
    f += ',';
    put_member(f, "message", message);
    put(f, handled ? ",\"handled\":true" : ",\"handled\":false");
  }
  tell(site);
}

void EventTeller::handler(const SourceRange& handler, std::string_view kind) {
  if (!wanted(EventKind::handler)) return;
  std::string& what = event_.what;
  put(what, "the ON handler here runs for the ");
  put(what, kind);
  put(what, " fault");
  if (fields()) put_member(event_.fields, "fault", kind);
  tell(handler);
}

void EventTeller::retry(const SourceRange& site, long long attempt, long long limit) {
  if (!wanted(EventKind::retry)) return;
  std::string& what = event_.what;
  if (attempt <= limit) {
    put(what, "retry ");
    append_integer(what, attempt);
    put(what, " of at most ");
    append_integer(what, limit);
  } else {
    put(what, "retried ");
    put_count(what, limit, "time");
    put(what, " already: the fault goes on");
  }
  if (fields()) {
    std::string& f = event_.fields;
    put(f, "\"count\":");
    append_integer(f, attempt);
    put(f, ",\"limit\":");
    append_integer(f, limit);
    put(f, attempt <= limit ? ",\"retried\":true" : ",\"retried\":false");
  }
  tell(site);
}

void EventTeller::raise(const SourceRange& site, std::string_view kind, std::string_view message) {
  if (!wanted(EventKind::raise)) return;
  std::string& what = event_.what;
  put(what, "RAISE: the ");
  put(what, kind);
  put(what, " fault goes on: ");
  put(what, message);
  if (fields()) {
    std::string& f = event_.fields;
    put_member(f, "fault", kind);
    f += ',';
    put_member(f, "message", message);
  }
  tell(site);
}

void EventTeller::search(const SourceRange& site, std::string_view state, int points,
                         const std::optional<Correction>& offset) {
  if (!wanted(EventKind::search)) return;
  std::string& what = event_.what;
  put(what, "search around ");
  put(what, state);
  if (offset) {
    const Eigen::Vector3d& t = offset->translation;
    put(what, ": found after ");
    put_count(what, points, "point");
    put(what, ", (");
    append_general(what, t.x(), 6);
    put(what, ", ");
    append_general(what, t.y(), 6);
    put(what, ", ");
    append_general(what, t.z(), 6);
    put(what, ") mm from its estimate");
  } else {
    put(what, ": not found at any of ");
    put_count(what, points, "point");
  }
  if (fields()) {
    std::string& f = event_.fields;
    put_member(f, "state", state);
    put(f, ",\"points\":");
    append_integer(f, points);
    if (offset) {
      const Eigen::Vector3d& t = offset->translation;
      put(f, ",\"found\":true,\"offset_mm\":[");
      append_json_number(f, t.x());
      f += ',';
      append_json_number(f, t.y());
      f += ',';
      append_json_number(f, t.z());
      f += ']';
    } else {
      put(f, ",\"found\":false,\"offset_mm\":null");
    }
  }
  tell(site);
}

void EventTeller::io_set(const SourceRange& site, std::string_view channel, bool on) {
  if (!wanted(EventKind::io_set)) return;
  std::string& what = event_.what;
  put(what, channel);
  put(what, on ? " set ON" : " set OFF");
  if (fields()) {
    std::string& f = event_.fields;
    put_member(f, "channel", channel);
    put(f, on ? ",\"level\":\"ON\"" : ",\"level\":\"OFF\"");
  }
  tell(site);
}

void EventTeller::io_wait(const SourceRange& site, std::string_view channel, bool on, double waited_s,
                          double limit_s, bool met) {
  if (!wanted(EventKind::io_wait)) return;
  std::string& what = event_.what;
  put(what, channel);
  put(what, met ? " read " : " did not read ");
  put(what, on ? "ON" : "OFF");
  put(what, met ? " after " : " within ");
  append_general(what, met ? waited_s : limit_s, 6);
  put(what, " s");
  if (fields()) {
    std::string& f = event_.fields;
    put(f, "\"for\":\"input\",");
    put_member(f, "channel", channel);
    put(f, on ? ",\"level\":\"ON\",\"waited_s\":" : ",\"level\":\"OFF\",\"waited_s\":");
    append_json_number(f, waited_s);
    put(f, ",\"limit_s\":");
    append_json_number(f, limit_s);
    put(f, met ? ",\"met\":true" : ",\"met\":false");
  }
  tell(site);
}

void EventTeller::wait(const SourceRange& site, double seconds) {
  if (!wanted(EventKind::io_wait)) return;
  std::string& what = event_.what;
  put(what, "waited ");
  append_general(what, seconds, 6);
  put(what, " s");
  if (fields()) {
    put(event_.fields, "\"for\":\"time\",\"waited_s\":");
    append_json_number(event_.fields, seconds);
  }
  tell(site);
}

void EventTeller::feed_forward(const SourceRange& site, std::string_view state, const Pose& before,
                               const Pose& after) {
  if (!wanted(EventKind::feed_forward)) return;
  std::string& what = event_.what;
  put(what, state);
  put(what, " estimated at ");
  put_pose(what, after);
  put(what, ", was ");
  put_pose(what, before);
  if (fields()) put_state_move(event_.fields, state, before, after);
  tell(site);
}

void EventTeller::feedback(const SourceRange& site, std::string_view state, const Pose& before,
                           const Pose& after) {
  if (!wanted(EventKind::feedback)) return;
  std::string& what = event_.what;
  put(what, "long-term feedback moved ");
  put(what, state);
  put(what, " to ");
  put_pose(what, after);
  put(what, ", was ");
  put_pose(what, before);
  if (fields()) put_state_move(event_.fields, state, before, after);
  tell(site);
}

}  // namespace slp
