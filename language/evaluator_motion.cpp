// The statements of motion and of the states (language.md, *Guarded motion*, *SEARCH*,
// *FEED-FORWARD*): the conditions of a servo, the guard of a motion (its UNTIL test and the
// SAFETY WHEN tests around it), and the engine's operations they call.
#include "language/evaluator_impl.hpp"

#include <fmt/format.h>

#include <cmath>
#include <span>

#include "language/scope_exit.hpp"

namespace slp::evaluation {

std::vector<ServoCondition> Evaluator::conditions(const std::vector<Condition>& conditions,
                                                  const Expression* confidence) {
  std::vector<ServoCondition> result;
  result.reserve(conditions.size());
  const std::optional<double> asked =
      confidence ? std::optional(asked_confidence(*confidence)) : std::nullopt;
  for (const Condition& c : conditions) {
    const Sensor& s = names_.sensor(c.sensor);
    result.push_back({&s, names_.attribute_of(s, c.attribute), number(c.value), asked});
  }
  return result;
}

void Evaluator::run(const TeachStatement& n, const Statement&) {
  const Pose X(vector(n.coordinates));
  engine().teach(names_.state_to_teach(n.state), X);
}

void Evaluator::run(const DefineStatement& n, const Statement&) {
  engine().define_state(names_.state_to_teach(n.state), names_.actuator(n.actuator));
}

// The guard of a motion: its UNTIL test and the SAFETY WHEN tests around it (language.md), none
// when it has neither.
std::optional<MotionGuard> Evaluator::guard_for(const MoveStatement& n, int increments) {
  if (!n.until && safeties_.empty()) return std::nullopt;
  MotionGuard guard;
  if (n.until) guard.until = source_text(*n.until);
  guard.increments = increments;
  guard.stop = [this, until = n.until.get()] {
    spend(1);           // an increment
    readings_.clear();  // each check reads anew: one reading for its UNTIL and SAFETY tests
    for (const SafetyStatement* safety : safeties_) {
      if (safety_holds(safety->test)) {
        throw ServoError(ServoError::Kind::safety_level,
                         fmt::format("safety level: `{}` held during the motion, which was halted there",
                                     source_text(safety->test)));
      }
    }
    return until != nullptr && evaluate_test(*until, *this);
  };
  return guard;
}

// A SAFETY WHEN test, its attributes compared as the sensor reported them (language.md, *SAFETY
// WHEN*): read_attribute skips the range check while it runs.
bool Evaluator::safety_holds(const Expression& test) {
  safety_test_ = true;
  const ScopeExit reset([this] { safety_test_ = false; });
  return evaluate_test(test, *this);
}

// SEARCH (language.md, *SEARCH*): the bounds and the attributes, the safety levels around it
// after every move, the UNTIL test at a point where the attributes read in range.
void Evaluator::run(const SearchStatement& n, const Statement& s) {
  const Actuator& a = names_.actuator(n.actuator);
  State& around = names_.positioned(names_.state(n.state), s.range);
  const double bound = number(n.bound);
  const double step = number(n.step);
  if (const auto problem = search_bounds_problem(bound, step)) {
    throw EvaluationError(bound > 0.0 && std::isfinite(bound) ? n.step->range : n.bound->range, *problem);
  }
  spend(static_cast<std::uint64_t>(search_point_count(bound, step)));
  std::vector<SearchReading> searched;
  std::vector<std::string> looked_for;
  for (const SearchedAttribute& written : n.attributes) {
    const Sensor& sensor_searched = names_.sensor(written.sensor);
    searched.push_back({&sensor_searched, names_.attribute_of(sensor_searched, written.attribute)});
    looked_for.push_back(fmt::format("`{} OF {}`", written.attribute.spelling, written.sensor.spelling));
  }
  SearchRequest request;
  request.pattern = n.pattern == SearchPatternName::raster ? SearchPattern::raster : SearchPattern::spiral;
  request.remembering = n.remembering;
  request.radius_mm = bound;
  request.step_mm = step;
  request.attributes = searched;
  request.looked_for = fmt::format("{} in range", fmt::join(looked_for, " and "));
  if (n.until) {
    request.looked_for += fmt::format(" with `{}` holding", source_text(*n.until));
    request.until = [this, until = n.until.get()](std::span<const SearchPointReading> point) {
      // Each point reads anew (language.md, *Expressions*: one reading per check), and the FOR
      // attributes' sensors were read there already: the test uses those replies.
      readings_.clear();
      for (const SearchPointReading& r : point) readings_.seed(*r.sensor, *r.reply);
      try {
        return evaluate_test(*until, *this);
      } catch (const DeviceError& e) {
        // Out of range: the part is not here either (the search goes on), so the fault is not
        // this reading's to report.
        if (e.fault().kind == DeviceFault::Kind::range) failed_reading_.reset();
        throw;
      }
    };
  }
  const std::optional<MotionGuard> safety = safety_guard();
  request.safety = safety ? &*safety : nullptr;
  try {
    const SearchOutcome found = engine().search(a, around, request);
    tell_.search(s.range, around.name(), found.points, found.offset);
  } catch (const ServoError& e) {
    if (e.kind() == ServoError::Kind::search_not_found) {
      tell_.search(s.range, around.name(), static_cast<int>(search_point_count(bound, step)), std::nullopt);
    }
    throw;
  }
}

// The SAFETY WHEN levels around a statement as a guard with no UNTIL test, or none.
std::optional<MotionGuard> Evaluator::safety_guard() {
  if (safeties_.empty()) return std::nullopt;
  MoveStatement no_until;
  return guard_for(no_until, 0);
}

void Evaluator::run(const MoveStatement& n, const Statement& s) {
  const Actuator& a = names_.actuator(n.actuator);
  if (n.by) {
    const Correction by(vector(*n.by));
    const std::optional<MotionGuard> guard = guard_for(n, 0);
    told_guard(s, a, guard, engine().move_by(a, by, guard ? &*guard : nullptr));
    return;
  }
  const std::vector<ServoCondition> conds = conditions(n.conditions, n.confidence.get());
  if (!n.target) {
    const std::optional<MotionGuard> guard = guard_for(n, 0);
    if (!conds.empty()) tell_.servo_begin(s.range, a.name(), {}, conds.size());
    engine().servo(a, conds, guard ? &*guard : nullptr);
    return;
  }
  State& target = names_.positioned(names_.state(*n.target), s.range);
  const Pose before = target.current();  // what long-term feedback may move (the events)
  if (!conds.empty()) tell_.servo_begin(s.range, a.name(), target.name(), conds.size());
  if (n.straight) {
    const int steps =
        n.steps ? static_cast<int>(whole(*n.steps, "the number of steps", 1, max_straight_steps)) : 1;
    spend(static_cast<std::uint64_t>(steps));
    const std::optional<MotionGuard> guard = guard_for(n, n.steps ? steps : 0);
    told_guard(s, a, guard, engine().move_straight(a, target, steps, conds, guard ? &*guard : nullptr));
  } else {
    const std::optional<MotionGuard> guard = guard_for(n, 0);
    told_guard(s, a, guard,
               engine().move_to(a, target, conds, n.indexed_by ? &names_.state(*n.indexed_by) : nullptr,
                                guard ? &*guard : nullptr));
  }
  if (!conds.empty() && !(target.current() == before)) {
    tell_.feedback(s.range, target.name(), before, target.current());
  }
}

void Evaluator::told_guard(const Statement& s, const Actuator& a, const std::optional<MotionGuard>& guard,
                           const GuardOutcome& outcome) {
  if (guard && outcome.met) tell_.guard_stop(s.range, a.name(), guard->until, outcome.increments);
}

void Evaluator::run(const EndIndexingStatement& n, const Statement&) {
  engine().end_indexing(names_.state(n.state));
}

void Evaluator::run(const FeedForwardStatement& n, const Statement& statement) {
  // The checks have made every component's sensor the first one's, each attribute once.
  feed_forward_.clear();
  const std::optional<double> asked =
      n.confidence ? std::optional(asked_confidence(*n.confidence)) : std::nullopt;
  for (const FeedForwardComponent& c : n.components) {
    const Sensor& s = names_.sensor(c.sensor);
    feed_forward_.push_back({&s, names_.attribute_of(s, c.attribute), number(c.setpoint), asked});
  }
  State& state = names_.state(n.state);
  const Pose before = state.current();
  tell_.servo_begin(statement.range, {}, state.name(), feed_forward_.size());
  engine().feed_forward(feed_forward_, state);
  tell_.feed_forward(statement.range, state.name(), before, state.current());
}

void Evaluator::run(const ShiftStatement& n, const Statement&) {
  engine().shift(names_.state(n.state), Correction(vector(n.by)));
}

void Evaluator::run(const IndexStatement& n, const Statement&) {
  engine().index(names_.state(n.state), names_.state(n.index));
}

void Evaluator::run(const SetSpeedStatement& n, const Statement&) {
  engine().set_speed(names_.actuator(n.actuator), percent(n.value, "a speed"));
}

void Evaluator::run(const SetAccelerationStatement& n, const Statement&) {
  engine().set_acceleration(names_.actuator(n.actuator), percent(n.value, "an acceleration"));
}

void Evaluator::run(const InitializeStatement& n, const Statement&) {
  engine().initialise(names_.actuator(n.actuator));
}

void Evaluator::run(const HaltStatement& n, const Statement&) { engine().halt(names_.actuator(n.actuator)); }

void Evaluator::run(const EmergencyStopStatement& n, const Statement&) {
  engine().emergency_stop(names_.actuator(n.actuator));
}

}  // namespace slp::evaluation
