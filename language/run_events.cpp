#include "language/run_events.hpp"

#include "language/json.hpp"

namespace slp {

std::string_view to_string(EventKind kind) {
  switch (kind) {
    case EventKind::servo_begin:
      return "servo_begin";
    case EventKind::servo_end:
      return "servo_end";
    case EventKind::guard_stop:
      return "guard_stop";
    case EventKind::fault:
      return "fault";
    case EventKind::handler:
      return "handler";
    case EventKind::retry:
      return "retry";
    case EventKind::raise:
      return "raise";
    case EventKind::search:
      return "search";
    case EventKind::io_set:
      return "io_set";
    case EventKind::io_wait:
      return "io_wait";
    case EventKind::alarm:
      return "alarm";
    case EventKind::feed_forward:
      return "feed_forward";
    case EventKind::feedback:
      return "feedback";
  }
  return "event";
}

std::string event_json(const RunEvent& e) {
  std::string line = "{\"kind\":" + json_string(to_string(e.kind)) + ",\"cycle\":" + std::to_string(e.cycle) +
                     ",\"time_s\":" + (e.time_s ? json_number(*e.time_s) : "null") +
                     ",\"site\":" + (e.site.empty() ? "null" : json_string(e.site)) +
                     ",\"what\":" + json_string(e.what);
  if (!e.fields.empty()) line += "," + e.fields;
  return line + "}";
}

}  // namespace slp
