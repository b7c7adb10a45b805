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

void append_event_members(std::string& out, const RunEvent& e) {
  out += "\"kind\":\"";
  out += to_string(e.kind);
  out += "\",\"cycle\":";
  append_json_integer(out, e.cycle);
  out += ",\"time_s\":";
  if (e.time_s) {
    append_json_number(out, *e.time_s);
  } else {
    out += "null";
  }
  out += ",\"site\":";
  if (e.site.empty()) {
    out += "null";
  } else {
    append_json_string(out, e.site);
  }
  out += ",\"what\":";
  append_json_string(out, e.what);
  if (!e.fields.empty()) {
    out += ',';
    out += e.fields;
  }
}

std::string event_json(const RunEvent& e) {
  std::string line = "{";
  append_event_members(line, e);
  return line + "}";
}

}  // namespace slp
