#pragma once
// What the evaluator tells the run's events (language/run_events.hpp, docs/commands.md, *Events*):
// one call per thing that happened, at the statement running, with the cycle and the simulated
// time. The evaluator calls it at a few points; it formats the events' words and fields here, and
// does nothing when no sink listens.

#include <optional>
#include <string>
#include <string_view>

#include "grammar/ast.hpp"
#include "grammar/source.hpp"
#include "language/run_events.hpp"
#include "runtime/engine.hpp"
#include "runtime/pose.hpp"

namespace slp {

class EventTeller {
 public:
  // `sink` null: nothing is told. `engine` (may be null until the cell starts) gives the time.
  EventTeller(EventSink* sink, int cycle) : sink_(sink), cycle_(cycle) {}

  bool listening() const { return sink_ != nullptr; }
  void use_engine(const Engine* engine) { engine_ = engine; }

  // A servo (MOVE ... ACHIEVING, FEED-FORWARD) starts at `site`: the actuator, the state (empty:
  // the state the actuator last reached) and how many conditions.
  void servo_begin(const SourceRange& site, std::string_view actuator, std::string_view state,
                   std::size_t conditions);
  // A guarded motion stopped by its UNTIL test after `increments` increments.
  void guard_stop(const SourceRange& site, std::string_view actuator, std::string_view test, int increments);
  // A fault `kind` (an ON handler's word; "error" a runtime error that no TRY catches, "stop" a
  // signal's stop) with its message, where it happened; handled or not.
  void fault(const SourceRange& site, std::string_view kind, std::string_view message, bool handled);
  // The ON handler at `handler` runs for a fault of `kind`.
  void handler(const SourceRange& handler, std::string_view kind);
  // RETRY: the `attempt`-th of at most `limit` (an attempt past the limit: the fault goes on).
  void retry(const SourceRange& site, long long attempt, long long limit);
  // RAISE: the fault of `kind` goes on.
  void raise(const SourceRange& site, std::string_view kind, std::string_view message);
  // A SEARCH around `state`: found after `points` points at `offset` (mm) from its estimate, or
  // not found after `points`.
  void search(const SourceRange& site, std::string_view state, int points,
              const std::optional<Correction>& offset);
  // SET `channel` ON or OFF.
  void io_set(const SourceRange& site, std::string_view channel, bool on);
  // WAIT FOR `channel` [IS OFF]: read `on` within `limit_s` after `waited_s`, or not (timed out).
  void io_wait(const SourceRange& site, std::string_view channel, bool on, double waited_s, double limit_s,
               bool met);
  // WAIT n SECONDS.
  void wait(const SourceRange& site, double seconds);
  // FEED-FORWARD to `state`: its estimate before and after.
  void feed_forward(const SourceRange& site, std::string_view state, const Pose& before, const Pose& after);
  // Long-term feedback at `state` after a servo there: its estimate before the motion and after.
  void feedback(const SourceRange& site, std::string_view state, const Pose& before, const Pose& after);

 private:
  // Starts an event of `kind` in `event_` (its words and fields empty, their capacity kept), if
  // one is to be formatted; a sink that only counts has it counted here.
  bool wanted(EventKind kind) {
    if (!sink_) return false;
    if (!sink_->keeps_events()) {
      sink_->count(kind);
      return false;
    }
    event_.kind = kind;
    event_.what.clear();
    event_.fields.clear();
    return true;
  }
  // Whether the event's fields are to be formatted (not for a sink that keeps only the words).
  bool fields() const { return sink_->keeps_fields(); }
  // Tells the event in `event_`, at `site`.
  void tell(const SourceRange& site);

  EventSink* sink_;
  int cycle_;
  const Engine* engine_ = nullptr;
  RunEvent event_;  // the event being told, its strings' capacity kept from event to event
};

}  // namespace slp
