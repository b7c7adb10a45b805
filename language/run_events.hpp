#pragma once
// What happened in a run, one event at a time (docs/commands.md, *Events*): the seam between the
// evaluator and the engine, which tell, and the run's outputs, which keep (`--events FILE.jsonl`,
// the report page). One interface with one function, called at a few points.

#include <optional>
#include <string>
#include <string_view>

namespace slp {

enum class EventKind {
  servo_begin,   // a servo of MOVE ... ACHIEVING or of a guarded motion starts: its pairs
  servo_end,     // it ended: readings, moves, the confidence reached
  guard_stop,    // a motion's UNTIL condition stopped it: where, the test
  fault,         // a fault was raised: kind, message
  handler,       // an ON handler caught a fault
  retry,         // RETRY: the attempt
  raise,         // RAISE
  search,        // a SEARCH: points visited, found where or not
  io_set,        // an output set (SET ... ON/OFF)
  io_wait,       // a WAIT for an input, or for a time: how long
  alarm,         // a noise or confidence alarm (model.md §11)
  feed_forward,  // a FEED-FORWARD: the estimate it gave
  feedback,      // long-term feedback at the end of a program cycle: the estimate before and after
};
inline constexpr int event_kind_count = 13;

// "servo_begin", "guard_stop", ...: the event's `kind` in the file.
std::string_view to_string(EventKind kind);

struct RunEvent {
  EventKind kind = EventKind::fault;
  int cycle = 0;                 // the program cycle
  std::optional<double> time_s;  // simulated time (s); none on devices
  std::string site;              // the statement, `p.slp:12:3`; empty when none (an alarm, feedback)
  std::string what;              // one line for people
  // More members of the event's JSON object, as JSON text without braces (`"readings": 3, ...`);
  // empty when none.
  std::string fields;
};

class EventSink {
 public:
  virtual ~EventSink() = default;
  virtual void event(const RunEvent& event) = 0;
  // A sink that only counts (no --events, no --report: the summary's counts) is told the kind
  // alone, and no event's words are formatted for it: false.
  virtual bool keeps_events() const { return true; }
  // A sink that keeps no event's fields (the report page's history alone) is told events whose
  // `fields` are empty: false.
  virtual bool keeps_fields() const { return true; }
  virtual void count(EventKind /*kind*/) {}
};

// The event as one JSON object on one line, no newline: {"kind", "cycle", "time_s", "site",
// "what", then its fields}.
std::string event_json(const RunEvent& event);
// The same members without the braces, appended to `out` (the events' writer reuses one buffer).
void append_event_members(std::string& out, const RunEvent& event);

}  // namespace slp
