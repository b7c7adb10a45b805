#include "language/interpreter.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <exception>
#include <istream>
#include <ostream>
#include <thread>

#include "grammar/parse.hpp"
#include "language/device_tap.hpp"
#include "language/diagnostic_output.hpp"
#include "language/evaluation_error.hpp"
#include "language/expression_eval.hpp"
#include "language/file_io.hpp"
#include "language/json.hpp"
#include "language/name_check.hpp"
#include "language/program_check.hpp"
#include "language/reading_scope.hpp"
#include "language/run_trace.hpp"
#include "runtime/digital_io.hpp"
#include "runtime/learned_model.hpp"
#include "runtime/simulated_cell.hpp"

namespace slp {

namespace {

// How deep PERFORM may nest (a task that performs itself would otherwise exhaust the stack).
constexpr int max_perform_depth = 100;
// How many blocks may be running one inside the other, across PERFORMs: each is a frame of stack
// (about 0.1 KiB, 0.6 KiB under AddressSanitizer), and 100 PERFORMs through the 100 blocks the
// parser allows would take 7 MiB of the usual 8 MiB under AddressSanitizer (language.md, tasks).
constexpr int max_running_blocks = 1000;

// What RETRY throws to the TRY whose handler runs it (not an exception of the program: a TRY lets
// it pass its own body on to the handler around).
// A cell on the bus that could not be reached at its first use (reported): the chunk ends.
struct CellUnreachable {};

struct RetrySignal {
  long long limit = 0;
};

// The kind of a fault a TRY can catch (language.md, *TRY*): the faults of the cell, not the
// program's own errors, ABORT or a stop.
std::optional<FaultKind> catchable_kind(const std::exception_ptr& fault) {
  try {
    std::rethrow_exception(fault);
  } catch (const StopError&) {
    return std::nullopt;
  } catch (const ServoError& e) {
    switch (e.kind()) {
      case ServoError::Kind::not_converged:
        return FaultKind::servo;
      case ServoError::Kind::conflicting_conditions:
        return FaultKind::conflict;
      case ServoError::Kind::guard_not_met:
        return FaultKind::guard;
      case ServoError::Kind::safety_level:
        return FaultKind::safety;
      case ServoError::Kind::search_not_found:
        return FaultKind::search;
      default:
        return std::nullopt;
    }
  } catch (const DeviceError& e) {
    return e.fault().kind == DeviceFault::Kind::range ? FaultKind::reading : FaultKind::device;
  } catch (const IoTimeoutError&) {
    return FaultKind::timeout;
  } catch (...) {
    return std::nullopt;
  }
}

// A fault being handled by an ON handler.
struct Handling {
  std::exception_ptr fault;
  FaultKind kind = FaultKind::any;
  std::string message;
  SourceRange site;  // where it happened
};

std::string message_of(const std::exception_ptr& fault) {
  try {
    std::rethrow_exception(fault);
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return {};
  }
}

// language.md, PRINT: the shortest form that reads back exactly (`42`, `0.5`, `-1e-06`), positional
// for the magnitudes people write (`100000`, not `1e+05`); minus zero prints as `0`.
std::string print_number(double value, int digits) {
  if (value == 0.0) value = 0.0;  // no `-0`
  return digits > 0 ? fmt::format("{:.{}g}", value, digits) : fmt::format("{}", value);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Executing statements

class Interpreter::Evaluator final : public ExpressionContext {
 public:
  Evaluator(Interpreter& interpreter, int cycle)
      : in_(interpreter),
        cycle_(cycle),
        readings_(interpreter.cell_.task ? interpreter.cell_.task->sensors().size() : 0) {}

  void block(const Block& statements) {
    spend(1);  // a loop round or a branch, an empty one too
    ++running_blocks_;
    for (const Statement& s : statements) statement(s);
    --running_blocks_;
  }

  double variable(const Name& name) override {
    const Binding& binding = name.binding;
    if (binding.kind == Binding::Kind::builtin) {
      // `cycle`, and the levels of an input or output (language.md, *Digital I/O*)
      return binding.index == 0 ? static_cast<double>(cycle_) : binding.index == 1 ? 1.0 : 0.0;
    }
    if (in_.variable_assigned_[binding.index]) return in_.variable_values_[binding.index];
    throw EvaluationError(name.range, fmt::format("variable `{}` has no value yet", name.spelling));
  }

  double of(const OfExpression& of, const SourceRange& range) override {
    switch (of.object.binding.kind) {
      case Binding::Kind::sensor:
        if (const Sensor* s = bound_sensor(of.object)) return read_attribute(*s, of.attribute, range);
        break;
      case Binding::Kind::state:
        if (bound_state(of.object)) return state_component(state(of.object), of.attribute, range);
        break;
      case Binding::Kind::actuator:
        if (bound(of.object, Binding::Kind::actuator)) {
          return actuator_component(actuator(of.object), of.attribute, range);
        }
        break;
      default:
        if (bound(of.attribute, Binding::Kind::io_channel))
          return channel_level(io_channel(of.attribute), range);
        break;
    }
    // Not bound (no task or state file when checked, or a REPL task checked against an earlier
    // cell): looked up by name.
    if (const IoChannel* channel = task().io_channels().find(of.object.key, of.attribute.key)) {
      return channel_level(*channel, range);
    }
    if (const Sensor* s = task().find_sensor(of.object.key)) return read_attribute(*s, of.attribute, range);
    if (!states().find(of.object.key)) {
      if (const Actuator* a = task().find_actuator(of.object.key))
        return actuator_component(*a, of.attribute, range);
    }
    return state_component(state(of.object), of.attribute, range);
  }

 private:
  const InstalledTask& task() const { return in_.cell_.task ? *in_.cell_.task : in_.empty_task_; }
  StateTable& states() { return in_.cell_.states ? *in_.cell_.states : in_.empty_states_; }
  Engine& engine() {
    if (!in_.ensure_cell()) throw CellUnreachable{};
    return *in_.engine_;
  }

  // `component OF act`: where the actuator is (language.md, *Guarded motion*).
  double actuator_component(const Actuator& a, const Name& component, const SourceRange& range) {
    const int i = component_of(component);
    if (i < 0) {
      throw EvaluationError(range, fmt::format("an actuator's pose has the components x, y, z, o, a and t, "
                                               "not `{}`",
                                               component.spelling));
    }
    try {
      return engine().current_pose(a).vector()[i];
    } catch (const StopError&) {
      throw;
    } catch (const std::exception&) {
      failed_reading_ = range;
      throw;
    }
  }
  double state_component(const State& st, const Name& component, const SourceRange& range) {
    const int i = component_of(component);
    if (i < 0) {
      throw EvaluationError(
          range, fmt::format("a state has the components x, y, z, o, a and t, not `{}`", component.spelling));
    }
    return st.current().vector()[i];
  }
  static int component_of(const Name& component) {
    if (component.binding.kind == Binding::Kind::component) return static_cast<int>(component.binding.index);
    return component_index(component.key);
  }
  double channel_level(const IoChannel& channel, const SourceRange& range) {
    try {
      return io_level(channel) ? 1.0 : 0.0;
    } catch (const DeviceError&) {
      failed_reading_ = range;  // reported at the read, as a sensor's
      throw;
    }
  }

  // `attribute OF s`: the statement's reading of the sensor (language.md, *Expressions*).
  double read_attribute(const Sensor& s, const Name& attribute_name, const SourceRange& range) {
    const std::size_t attribute = attribute_of(s, attribute_name);
    try {
      // language.md, *Expressions*: one reading of the sensor for the whole statement.
      const SensorReply& reply = readings_.reading(s, [&](SensorReply& fresh) { engine().read(s, fresh); });
      // A safety level compares the value as reported, in range or not (language.md, *SAFETY WHEN*).
      return safety_test_ ? engine().reported_value(s, reply, attribute)
                          : engine().attribute_value(s, reply, attribute);
    } catch (const StopError&) {
      throw;  // a signal: reported at the statement it stopped
    } catch (const std::exception&) {
      failed_reading_ = range;  // a fault of the sensor: reported at the reading, not the statement
      throw;
    }
  }

  // A name the checks resolved in the task that runs (grammar/ast.hpp Binding): by its index, not
  // looked up; null when it is not bound so (no task file when it was checked, or a REPL task
  // checked against the cell before a later USE).
  bool bound(const Name& name, Binding::Kind kind) const {
    return name.binding.kind == kind && name.binding.table == task().stamp();
  }
  const Sensor* bound_sensor(const Name& name) const {
    return bound(name, Binding::Kind::sensor) ? &task().sensors().at(name.binding.index) : nullptr;
  }

  // A checked program's names are bound; a name the checks could not bind (no task file, or a REPL
  // task checked against an earlier cell) is looked up, and fails only if it slipped past them.
  const Actuator& actuator(const Name& name) {
    if (bound(name, Binding::Kind::actuator)) return task().actuators().at(name.binding.index);
    if (const Actuator* a = task().find_actuator(name.key)) return *a;
    throw EvaluationError(name.range, fmt::format("unknown actuator `{}`", name.spelling));
  }
  const Sensor& sensor(const Name& name) {
    if (const Sensor* s = bound_sensor(name)) return *s;
    if (const Sensor* s = task().find_sensor(name.key)) return *s;
    throw EvaluationError(name.range, fmt::format("unknown sensor `{}`", name.spelling));
  }
  // Whether the checks bound the name to a slot of the state table in force (grammar/ast.hpp
  // Binding); not when the table is not the one checked against (a REPL line before a USE).
  bool bound_state(const Name& name) {
    return name.binding.kind == Binding::Kind::state && name.binding.table == states().stamp() &&
           name.binding.index < states().slot_count();
  }
  State& state(const Name& name) {
    if (bound_state(name)) {
      // Empty: a state the program teaches, not taught yet when this runs.
      if (State* s = states().at_slot(name.binding.index)) return *s;
    } else if (State* s = states().find(name.key)) {
      return *s;
    }
    throw EvaluationError(name.range,
                          fmt::format("unknown state `{}`: it is not in the state file and nothing has "
                                      "taught it yet",
                                      name.spelling));
  }
  // The target of a motion must have a position (language.md, MOVE): a state the positions file
  // does not give, never taught by the program before, would be moved to the origin.
  State& positioned(State& target, const Statement& motion) {
    if (target.has_position()) return target;
    throw EvaluationError(motion.range, fmt::format("state `{}` has no taught position: {}, and nothing has "
                                                    "taught it (TEACH or DEFINE) before this motion",
                                                    target.name(), missing_position_reason(in_.cell_)));
  }
  // TEACH and DEFINE: a state the state file lacks is created by the first one that runs, with
  // no departure, no system noise and no tolerance (docs/language.md), named as spelled there.
  State& state_to_teach(const Name& name) {
    if (bound_state(name)) {
      if (State* s = states().at_slot(name.binding.index)) return *s;
    } else if (State* s = states().find(name.key)) {
      return *s;
    }
    // Takes the slot reserved for it (StateTable::add).
    return states().add(State(name.spelling, Correction(), Vector6::Zero(), Vector6::Zero()));
  }
  // `name` is bound when the sensor's name beside it is (the checks bind both, in one task).
  std::size_t attribute_of(const Sensor& s, const Name& name) {
    if (bound(name, Binding::Kind::attribute) && name.binding.index < s.attributes().size()) {
      return name.binding.index;
    }
    if (const auto i = s.attribute_index(name.key)) return *i;
    throw EvaluationError(name.range,
                          fmt::format("sensor `{}` has no attribute `{}`", s.name(), name.spelling));
  }

  Vector6 vector(const Expression& e) { return evaluate_vector(e, *this); }
  double number(const Expression& e) { return evaluate_number(e, *this); }

  // RunOptions::work_limit.
  void spend(std::uint64_t units) {
    const std::uint64_t limit = in_.options_.work_limit;
    if (limit == 0) return;
    work_ += units;
    if (work_ > limit) {
      throw EvaluationError(current_ ? *current_ : SourceRange{},
                            fmt::format("more than {} statements, loop rounds and steps executed "
                                        "(the work limit)",
                                        limit));
    }
  }

  double percent(const Expression& e, std::string_view what) {
    const double value = number(e);
    if (value < 0 || value > 100) {
      throw EvaluationError(e.range, fmt::format("{} is a percentage from 0 to 100, not {}", what, value));
    }
    return value;
  }

  // A count: a whole number from `minimum` (0 or 1) to `maximum` (language.md's limits).
  long long whole(const Expression& e, std::string_view what, int minimum, double maximum) {
    const double value = number(e);
    if (value != std::floor(value) || value < minimum) {
      throw EvaluationError(e.range, fmt::format("{} must be a {} whole number, not {}", what,
                                                 minimum > 0 ? "positive" : "non-negative", value));
    }
    if (value > maximum) {
      throw EvaluationError(e.range, fmt::format("{} must be at most {}, not {}", what, maximum, value));
    }
    return static_cast<long long>(value);
  }

  std::vector<ServoCondition> conditions(const std::vector<Condition>& conditions) {
    std::vector<ServoCondition> result;
    result.reserve(conditions.size());
    for (const Condition& c : conditions) {
      const Sensor& s = sensor(c.sensor);
      result.push_back({&s, attribute_of(s, c.attribute), number(c.value)});
    }
    return result;
  }

  void statement(const Statement& s) {
    current_ = &s.range;
    readings_.clear();  // a statement's own readings (language.md, *Expressions*)
    if (!std::holds_alternative<UseStatement>(s.node)) in_.check_stop();  // a USE line does not run
    spend(1);
    std::visit([&](const auto& node) { run(node, s); }, s.node);
    if (in_.after_statement_) in_.after_statement_(s);
  }

  void run(const UseStatement&, const Statement&) {}  // read before anything runs
  void run(const TeachStatement& n, const Statement&) {
    const Pose X(vector(n.coordinates));
    engine().teach(state_to_teach(n.state), X);
  }
  void run(const DefineStatement& n, const Statement&) {
    engine().define_state(state_to_teach(n.state), actuator(n.actuator));
  }
  // The source text of an expression, for messages (`zerror OF ircc > 5`).
  std::string source_text(const Expression& e) const {
    const SourceFile* file = e.range.file ? in_.sources_.find(*e.range.file) : nullptr;
    if (file && e.range.begin.line == e.range.end.line && e.range.end.column > e.range.begin.column) {
      const std::string_view line = file->line(e.range.begin.line);
      const auto begin = static_cast<std::size_t>(e.range.begin.column - 1);
      const auto length = static_cast<std::size_t>(e.range.end.column - e.range.begin.column);
      if (begin + length <= line.size()) return std::string(line.substr(begin, length));
    }
    return dump(e);
  }

  // The guard of a motion: its UNTIL test and the SAFETY WHEN tests around it (language.md), none
  // when it has neither.
  std::optional<MotionGuard> guard_for(const MoveStatement& n, int increments) {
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
  bool safety_holds(const Expression& test) {
    safety_test_ = true;
    const struct Reset {
      bool& flag;
      ~Reset() { flag = false; }
    } reset{safety_test_};
    return evaluate_test(test, *this);
  }

  // SEARCH (language.md, *SEARCH*): the bounds and the attributes, the safety levels around it
  // after every move, the UNTIL test at a point where the attributes read in range.
  void run(const SearchStatement& n, const Statement& s) {
    const Actuator& a = actuator(n.actuator);
    State& around = positioned(state(n.state), s);
    const double bound = number(n.bound);
    const double step = number(n.step);
    if (const auto problem = search_bounds_problem(bound, step)) {
      throw EvaluationError(bound > 0.0 && std::isfinite(bound) ? n.step->range : n.bound->range, *problem);
    }
    spend(static_cast<std::uint64_t>(search_point_count(bound, step)));
    std::vector<SearchReading> searched;
    std::vector<std::string> looked_for;
    for (const SearchedAttribute& written : n.attributes) {
      const Sensor& sensor_searched = sensor(written.sensor);
      searched.push_back({&sensor_searched, attribute_of(sensor_searched, written.attribute)});
      looked_for.push_back(fmt::format("`{} OF {}`", written.attribute.spelling, written.sensor.spelling));
    }
    SearchRequest request;
    request.pattern = n.pattern == SearchPatternName::raster ? SearchPattern::raster : SearchPattern::spiral;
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
    engine().search(a, around, request);
  }
  // The SAFETY WHEN levels around a statement as a guard with no UNTIL test, or none.
  std::optional<MotionGuard> safety_guard() {
    if (safeties_.empty()) return std::nullopt;
    MoveStatement no_until;
    return guard_for(no_until, 0);
  }

  void run(const MoveStatement& n, const Statement& s) {
    const Actuator& a = actuator(n.actuator);
    if (n.by) {
      const Correction by(vector(*n.by));
      const std::optional<MotionGuard> guard = guard_for(n, 0);
      engine().move_by(a, by, guard ? &*guard : nullptr);
      return;
    }
    const std::vector<ServoCondition> conds = conditions(n.conditions);
    if (!n.target) {
      const std::optional<MotionGuard> guard = guard_for(n, 0);
      engine().servo(a, conds, guard ? &*guard : nullptr);
    } else if (n.straight) {
      const int steps =
          n.steps ? static_cast<int>(whole(*n.steps, "the number of steps", 1, max_straight_steps)) : 1;
      spend(static_cast<std::uint64_t>(steps));
      const std::optional<MotionGuard> guard = guard_for(n, n.steps ? steps : 0);
      engine().move_straight(a, positioned(state(*n.target), s), steps, conds, guard ? &*guard : nullptr);
    } else {
      const std::optional<MotionGuard> guard = guard_for(n, 0);
      engine().move_to(a, positioned(state(*n.target), s), conds,
                       n.indexed_by ? &state(*n.indexed_by) : nullptr, guard ? &*guard : nullptr);
    }
  }
  void run(const EndIndexingStatement& n, const Statement&) { engine().end_indexing(state(n.state)); }
  void run(const FeedForwardStatement& n, const Statement&) {
    // The checks have made every component's sensor the first one's, each attribute once.
    feed_forward_.clear();
    for (const FeedForwardComponent& c : n.components) {
      const Sensor& s = sensor(c.sensor);
      feed_forward_.push_back({&s, attribute_of(s, c.attribute), number(c.setpoint)});
    }
    engine().feed_forward(feed_forward_, state(n.state));
  }
  void run(const ShiftStatement& n, const Statement&) {
    engine().shift(state(n.state), Correction(vector(n.by)));
  }
  void run(const IndexStatement& n, const Statement&) { engine().index(state(n.state), state(n.index)); }
  void run(const SetSpeedStatement& n, const Statement&) {
    engine().set_speed(actuator(n.actuator), percent(n.value, "a speed"));
  }
  void run(const SetAccelerationStatement& n, const Statement&) {
    engine().set_acceleration(actuator(n.actuator), percent(n.value, "an acceleration"));
  }
  void run(const InitializeStatement& n, const Statement&) { engine().initialise(actuator(n.actuator)); }
  void run(const HaltStatement& n, const Statement&) { engine().halt(actuator(n.actuator)); }
  void run(const EmergencyStopStatement& n, const Statement&) {
    engine().emergency_stop(actuator(n.actuator));
  }
  void assign(const Name& variable, double value) {
    in_.variable_values_[variable.binding.index] = value;
    in_.variable_assigned_[variable.binding.index] = 1;
  }
  void run(const LetStatement& n, const Statement&) {
    const double value = number(n.value);  // `LOCAL x = x + 1` reads the x it is about to hide
    // language.md, *TASK*: a LOCAL's variable is the running PERFORM's own; what it held before
    // comes back when the PERFORM ends (saved once per PERFORM, however often the LOCAL runs).
    if (n.local && frame_ != nullptr && n.variable.binding.kind == Binding::Kind::variable) {
      const std::uint32_t slot = n.variable.binding.index;
      const bool saved =
          std::any_of(frame_->begin(), frame_->end(), [&](const SavedVariable& v) { return v.slot == slot; });
      if (!saved) frame_->push_back({slot, in_.variable_values_[slot], in_.variable_assigned_[slot]});
    }
    assign(n.variable, value);
  }
  void run(const PrintStatement& n, const Statement&) {
    std::string line;
    for (const PrintItem& item : n.items) {
      if (const auto* text = std::get_if<StringLiteral>(&item)) {
        line += text->value;
      } else if (const auto* formatted = std::get_if<FormattedNumber>(&item)) {
        double value = number(formatted->value);
        const long long width =
            formatted->width ? whole(*formatted->width, "a width", 0, max_print_width) : 0;
        std::string text;
        if (formatted->decimals) {
          const long long decimals =
              whole(*formatted->decimals, "the number of decimals", 0, max_print_decimals);
          text = fmt::format("{:.{}f}", value, decimals);
          if (text.find_first_not_of("-0.") == std::string::npos && text.front() == '-') text.erase(0, 1);
        } else {
          text = print_number(value, in_.options_.print_digits);
        }
        if (static_cast<long long>(text.size()) < width)
          text.insert(0, static_cast<std::size_t>(width) - text.size(), ' ');
        line += text;
      } else if (const auto* fault = std::get_if<FaultPrintItem>(&item)) {
        if (handling_.empty()) throw EvaluationError(fault->range, "no fault is being handled here");
        line += fault->item == FaultItem::message ? handling_.back().message
                                                  : std::string(fault_kind_spelling(handling_.back().kind));
      } else {
        line += print_number(number(std::get<Expression>(item)), in_.options_.print_digits);
      }
    }
    in_.program_out() << line << '\n';
  }
  void run(const IfStatement& n, const Statement&) {
    for (const IfBranch& b : n.branches) {
      if (evaluate_test(b.test, *this)) {
        block(b.body);
        return;
      }
    }
    if (n.else_body) block(*n.else_body);
  }
  void run(const RepeatStatement& n, const Statement&) {
    const long long count = whole(n.count, "a loop count", 0, max_loop_count);
    for (long long i = 0; i < count; ++i) block(n.body);
  }
  void run(const ForStatement& n, const Statement&) {
    const double from = number(n.from);
    const double to = number(n.to);
    const double step = n.step ? number(*n.step) : 1.0;
    if (step == 0.0) throw EvaluationError(n.step->range, "`STEP 0` never reaches the end of the loop");
    const double rounds = for_rounds(from, to, step);
    if (!(rounds <= max_loop_count)) {
      throw EvaluationError(
          span_of(n.from, n.step ? *n.step : *n.to),
          fmt::format("a `FOR` loop goes round at most {} times; this one would go round {} "
                      "times (from {} to {} in steps of {})",
                      max_loop_count, rounds_text(rounds), from, to, step));
    }
    const auto count = static_cast<long long>(rounds);
    for (long long i = 0; i < count; ++i) {
      assign(n.variable, from + static_cast<double>(i) * step);
      block(n.body);
    }
  }
  void run(const WhileStatement& n, const Statement& s) {
    // language.md: guarded by the run's iteration limit.
    long long rounds = 0;
    for (;;) {
      readings_.clear();  // each evaluation of the test reads anew
      if (!evaluate_test(n.test, *this)) break;
      if (++rounds > in_.options_.iteration_limit) {
        throw EvaluationError(s.range,
                              fmt::format("`WHILE` went round more than {} times (the iteration limit, "
                                          "--iteration-limit)",
                                          in_.options_.iteration_limit));
      }
      block(n.body);
    }
  }
  void run(const TaskStatement&, const Statement&) {}  // defined before anything runs
  void run(const PerformStatement& n, const Statement& s) {
    const TaskStatement* const performed = in_.task_nodes_[n.task.binding.index];
    if (!performed) throw EvaluationError(n.task.range, fmt::format("unknown task `{}`", n.task.spelling));
    if (perform_depth_ >= max_perform_depth) {
      throw EvaluationError(s.range,
                            fmt::format("`PERFORM {}` nested more than {} deep (does the task perform "
                                        "itself?)",
                                        n.task.spelling, max_perform_depth));
    }
    if (running_blocks_ >= max_running_blocks) {
      throw EvaluationError(s.range,
                            fmt::format("`PERFORM {}` runs inside more than {} blocks, counting those "
                                        "of the tasks that perform it (does the task perform itself?)",
                                        n.task.spelling, max_running_blocks));
    }
    // language.md, *TASK*: the parameters are the task's own variables while it runs; what the
    // names held before comes back after (a recursion's caller keeps its values).
    const TaskStatement& task = *performed;
    if (n.arguments.size() != task.parameters.size()) {
      throw EvaluationError(
          n.task.range,
          fmt::format("task `{}` takes {} argument{}, not {}", task.name.spelling, task.parameters.size(),
                      task.parameters.size() == 1 ? "" : "s", n.arguments.size()));
    }
    std::vector<double> values;
    values.reserve(n.arguments.size());
    for (const Expression& a : n.arguments) values.push_back(number(a));
    // The frame of this PERFORM: what the parameters' slots, and those of the LOCALs it runs,
    // held before (language.md, *TASK*).
    std::vector<SavedVariable> saved;
    saved.reserve(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
      const std::uint32_t slot = task.parameters[i].binding.index;
      saved.push_back({slot, in_.variable_values_[slot], in_.variable_assigned_[slot]});
      assign(task.parameters[i], values[i]);
    }
    struct Restore {
      Interpreter& in;
      std::vector<SavedVariable>& saved;
      std::vector<SavedVariable>*& frame;
      std::vector<SavedVariable>* outer;
      ~Restore() {
        for (auto s = saved.rbegin(); s != saved.rend(); ++s) {
          in.variable_values_[s->slot] = s->value;
          in.variable_assigned_[s->slot] = s->assigned;
        }
        frame = outer;
      }
    } restore{in_, saved, frame_, frame_};
    frame_ = &saved;
    ++perform_depth_;
    block(task.body);
    --perform_depth_;
  }
  void run(const AbortStatement& n, const Statement& s) {
    throw EvaluationError(s.range, fmt::format("ABORT: {}", n.message.value));
  }
  void run(const WaitStatement& n, const Statement&) {
    const double seconds = number(n.seconds);
    if (seconds < 0) throw EvaluationError(n.seconds.range, fmt::format("cannot wait {} seconds", seconds));
    pause(seconds);
  }
  // Time passes: the simulated clock advances, a real cell waits in real time (a stop request heard
  // every 50 ms), a dry run does not wait.
  void pause(double seconds) {
    if (SimulationControl* sim = simulation()) {
      sim->wait(seconds);
    } else if (in_.real_bus_cell() && !in_.options_.dry_run) {
      using Clock = std::chrono::steady_clock;
      const Clock::time_point until =
          Clock::now() +
          std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(std::min(seconds, 1e9)));
      for (Clock::time_point now = Clock::now(); now < until; now = Clock::now()) {
        in_.check_stop();
        std::this_thread::sleep_for(std::min<Clock::duration>(until - now, std::chrono::milliseconds(50)));
      }
    }
  }
  void run(const SimulateMeasurementNoiseStatement& n, const Statement& s) {
    const Vector6 v = vector(n.variance);
    if (SimulationControl* sim = simulation(s, "SIMULATE MEASUREMENT NOISE"))
      sim->simulate_measurement_noise(sensor(n.sensor).name(), v);
  }
  void run(const SimulateSystemNoiseStatement& n, const Statement& s) {
    const Vector6 v = vector(n.variance);
    const Vector6 mean = n.mean ? vector(*n.mean) : Vector6::Zero();
    if (SimulationControl* sim = simulation(s, "SIMULATE SYSTEM NOISE"))
      sim->simulate_system_noise(state(n.state).name(), v, mean);
  }
  void run(const SimulateActuatorNoiseStatement& n, const Statement& s) {
    const Vector6 v = vector(n.variance);
    if (SimulationControl* sim = simulation(s, "SIMULATE ACTUATOR NOISE"))
      sim->simulate_actuator_noise(actuator(n.actuator).name(), v);
  }
  void run(const SimulateOffsetStatement& n, const Statement& s) {
    const Vector6 v = vector(n.offset);
    if (SimulationControl* sim = simulation(s, "SIMULATE OFFSET"))
      sim->simulate_offset(state(n.state).name(), v);
  }
  void run(const SimulateContactStatement& n, const Statement& statement) {
    const Sensor& s = sensor(n.sensor);
    const std::size_t attribute = attribute_of(s, n.attribute);
    State& st = state(n.state);
    if (SimulationControl* sim = simulation(statement, "SIMULATE CONTACT"))
      sim->simulate_contact(s.name(), s.attribute(attribute).name, st.name());
  }

  // --- Digital I/O (language.md, *Digital I/O*)

  // A channel the checks bound (grammar/ast.hpp Binding), else looked up by name.
  const IoChannel& io_channel(const Name& channel) {
    return task().io_channels().all()[channel.binding.index];
  }
  const IoChannel& io_channel(const Name& channel, const Name& device) {
    if (bound(channel, Binding::Kind::io_channel)) return io_channel(channel);
    if (const IoChannel* c = task().io_channels().find(device.key, channel.key)) return *c;
    throw EvaluationError(channel.range,
                          fmt::format("`{}` has no input or output `{}`", device.spelling, channel.spelling));
  }
  // A fault of an I/O device's slave halts every actuator before it goes on, as the engine's do.
  template <class Call>
  auto io_call(Call&& call) {
    try {
      engine();  // reaches a cell on the bus at its first use
      return call(*in_.tap_);
    } catch (const DeviceError&) {
      engine().halt_all(false);
      throw;
    }
  }
  bool io_level(const IoChannel& channel) {
    return io_call([&](Devices& devices) { return read_level(devices, channel); });
  }
  void run(const SetOutputStatement& n, const Statement&) {
    const IoChannel& channel = io_channel(n.channel, n.device);
    io_call([&](Devices& devices) { set_output(devices, channel, n.on); });
  }
  void run(const WaitForInputStatement& n, const Statement&) {
    const IoChannel& channel = io_channel(n.channel, n.device);
    const double limit = number(n.limit);
    if (limit < 0 || limit > io_wait_limit_seconds) {
      throw EvaluationError(n.limit.range,
                            fmt::format("the time limit of `WAIT FOR` is 0 to {} seconds, not {}",
                                        io_wait_limit_seconds, limit));
    }
    // The input is read at once and then every io_poll_seconds of simulated time, the last time at
    // the limit. A dry run walks a perfect cell: the input is there when it is waited for.
    double waited = 0.0;
    for (;;) {
      if (io_level(channel) == n.on || in_.options_.dry_run) return;
      if (waited >= limit) break;
      const double step = std::min(io_poll_seconds, limit - waited);
      pause(step);  // simulated time, or real time on a real cell
      waited = limit - waited - step < 1e-9 ? limit : waited + step;
      spend(1);
      in_.check_stop();
    }
    engine().halt_all(false);
    throw IoTimeoutError(fmt::format("`WAIT FOR` timed out: {} did not read {} within {} second{}",
                                     channel.description(), level_word(n.on), limit,
                                     limit == 1.0 ? "" : "s"));
  }
  void run(const SimulateInputStatement& n, const Statement& s) {
    const IoChannel& channel = io_channel(n.channel, n.device);
    const double after = n.after ? number(*n.after) : 0.0;
    if (after < 0)
      throw EvaluationError(n.after->range, fmt::format("the delay cannot be negative ({} seconds)", after));
    if (SimulationControl* sim = simulation(s, "SIMULATE INPUT"))
      sim->simulate_input(channel.device, channel.name, n.on, after);
  }

  // --- Error recovery (language.md, *TRY*) and safety levels (*SAFETY*)

  const FaultHandler* handler_for(const TryStatement& n, FaultKind kind) const {
    for (const FaultHandler& h : n.handlers) {
      for (const FaultKind k : h.kinds) {
        if (k == kind || k == FaultKind::any) return &h;
      }
    }
    return nullptr;
  }

  void run(const TryStatement& n, const Statement&) {
    long long retries = 0;
    for (;;) {
      const int perform_depth = perform_depth_;
      const int running_blocks = running_blocks_;
      std::exception_ptr fault;
      try {
        block(n.body);
        return;
      } catch (const StopError&) {
        throw;
      } catch (const EvaluationError&) {
        throw;  // the program's own error, not a fault of the cell
      } catch (const RetrySignal&) {
        throw;  // the RETRY of a handler around
      } catch (...) {
        fault = std::current_exception();
      }
      const std::optional<FaultKind> kind = catchable_kind(fault);
      const FaultHandler* handler = kind ? handler_for(n, *kind) : nullptr;
      if (!handler) std::rethrow_exception(fault);
      // The engine has halted every actuator before the fault left it (engine.hpp).
      perform_depth_ = perform_depth;
      running_blocks_ = running_blocks;
      const SourceRange site = fault_site_       ? *fault_site_
                               : failed_reading_ ? *failed_reading_
                               : current_        ? *current_
                                                 : SourceRange{};
      fault_site_.reset();
      failed_reading_.reset();
      handling_.push_back(Handling{fault, *kind, message_of(fault), site});
      struct Pop {
        std::vector<Handling>& handling;
        ~Pop() { handling.pop_back(); }
      } pop{handling_};
      try {
        block(handler->body);
      } catch (const RetrySignal& retry) {
        perform_depth_ = perform_depth;
        running_blocks_ = running_blocks;
        if (retries < retry.limit) {
          ++retries;
          continue;
        }
        raise_again(handling_.back());  // retried as often as allowed: the fault goes on
      }
      return;
    }
  }
  [[noreturn]] void raise_again(const Handling& h) {
    engine().halt_all(false);  // a handler may have moved: halted again before the fault goes on
    fault_site_ = h.site;
    std::rethrow_exception(h.fault);
  }
  void run(const RetryStatement& n, const Statement& s) {
    const long long limit = whole(n.limit, "a number of retries", 0, max_loop_count);
    if (handling_.empty()) throw EvaluationError(s.range, "`RETRY` runs only in an `ON` handler");
    throw RetrySignal{limit};
  }
  void run(const RaiseStatement&, const Statement& s) {
    if (handling_.empty()) throw EvaluationError(s.range, "`RAISE` runs only in an `ON` handler");
    raise_again(handling_.back());
  }
  void run(const SafetyStatement& n, const Statement&) {
    safeties_.push_back(&n);
    struct Pop {
      std::vector<const SafetyStatement*>& safeties;
      ~Pop() { safeties.pop_back(); }
    } pop{safeties_};
    block(n.body);
  }

  void run(const SimulateFailureStatement& n, const Statement& s) {
    if (SimulationControl* sim = simulation(s, "SIMULATE FAILURE"))
      sim->simulate_failure(failing_device(n.sensor), true);
  }
  void run(const SimulateRecoveryStatement& n, const Statement& s) {
    if (SimulationControl* sim = simulation(s, "SIMULATE RECOVERY"))
      sim->simulate_failure(failing_device(n.sensor), false);
  }
  // A sensor, or an I/O device whose slave fails as a whole (language.md, *Digital I/O*).
  std::string failing_device(const Name& name) {
    if (const Sensor* s = bound_sensor(name)) return s->name();
    if (bound(name, Binding::Kind::io_device)) return name.spelling;
    if (!task().find_sensor(name.key) && task().io_channels().has_device(name.key)) return name.spelling;
    return sensor(name).name();
  }

  // The simulation statements set up the truth of the simulated cell; a dry run walks a perfect one.
  SimulationControl* simulation() {
    if (in_.options_.dry_run) return nullptr;
    engine();  // reaches a cell on the bus at its first use
    return in_.control_;
  }
  // The same for a SIMULATE statement: on a real cell on the bus, a runtime error at the statement.
  SimulationControl* simulation(const Statement& statement, std::string_view what) {
    engine();  // a cell on the bus is reached first: whether it is a real one
    if (!in_.options_.dry_run && in_.real_bus_cell()) {
      throw EvaluationError(
          statement.range,
          fmt::format("{} needs a simulated cell, and the cell on the bus ({}) is a real one: its slaves "
                      "announce no simulated cell",
                      what, in_.options_.remote->where));
    }
    return simulation();
  }

 public:
  const SourceRange* current() const { return current_; }
  // The `attribute OF sensor` whose reading failed, if one did.
  const std::optional<SourceRange>& failed_reading() const { return failed_reading_; }
  // Where a fault that RAISE (or a RETRY past its limit) sent on happened, if one did.
  const std::optional<SourceRange>& fault_site() const { return fault_site_; }

 private:
  Interpreter& in_;
  int cycle_;
  int perform_depth_ = 0;
  int running_blocks_ = 0;  // block() calls under way; an error leaves it, as the evaluator ends
  const SourceRange* current_ = nullptr;
  std::optional<SourceRange> failed_reading_;
  std::optional<SourceRange> fault_site_;
  std::vector<Handling> handling_;                // the faults being handled, innermost last
  std::vector<const SafetyStatement*> safeties_;  // the SAFETY blocks running, innermost last
  std::uint64_t work_ = 0;                        // RunOptions::work_limit
  ReadingScope readings_;                         // the readings of the statement (or check) running
  bool safety_test_ = false;                      // a SAFETY WHEN test is being evaluated
  // What a variable's slot held before the running PERFORM made it its own (a parameter, a LOCAL).
  struct SavedVariable {
    std::uint32_t slot;
    double value;
    char assigned;
  };
  std::vector<SavedVariable>* frame_ = nullptr;  // the innermost running PERFORM's, none outside
  std::vector<ServoCondition> feed_forward_;     // a FEED-FORWARD's components (capacity kept)
};

// ---------------------------------------------------------------------------------------------
// The interpreter

std::string RunOptions::describe_weighting() const {
  std::string text(to_string(weighting));
  if (weighting == Weighting::adaptive && estimator != Estimator::filter) {
    text += fmt::format(" ({} estimator)", to_string(estimator));
  }
  return text;
}

Interpreter::Interpreter(RunOptions options, std::ostream& out, std::ostream& err, std::istream& in)
    : options_(std::move(options)), out_(out), err_(err), in_(in), definition_paths_(options_.definitions) {}

Interpreter::~Interpreter() = default;

void Interpreter::start_cell() {
  engine_.reset();
  tap_.reset();
  simulation_.reset();
  remote_cell_.reset();
  devices_ = nullptr;
  control_ = nullptr;
  const InstalledTask& task = cell_.task ? *cell_.task : empty_task_;
  StateTable& states = cell_.states ? *cell_.states : empty_states_;
  if (options_.remote) {
    remote_cell_ = options_.remote->connect(task, options_.seed);
    devices_ = &remote_cell_->devices();
    control_ = remote_cell_->simulation();  // a real cell has no side channel
  } else {
    simulation_ = std::make_unique<SimulatedCell>(task, states, options_.seed);
    devices_ = simulation_.get();
    control_ = simulation_.get();
  }
  tap_ = std::make_unique<DeviceTap>(
      *devices_, task, TapOptions{options_.verbose, options_.step, options_.dry_run, options_.stop},
      program_out(), err_, in_);
  EngineOptions engine_options;
  engine_options.weighting = options_.weighting;
  engine_options.feedback = options_.effective_feedback();
  engine_options.estimator = options_.effective_estimator();
  engine_options.iteration_limit = options_.iteration_limit;
  engine_options.confidence = options_.confidence;
  if (options_.learned) engine_options.learned_model = *options_.learned;
  engine_options.resume = options_.resume;
  engine_options.stop = options_.stop;
  engine_ = std::make_unique<Engine>(task, states, *tap_, control_, engine_options);
  if (!trace_writer_) {
    if (external_trace_) {
      trace_writer_ = std::make_unique<TraceWriter>(external_trace_, options_.seed, err_);
    } else if (options_.trace && !trace_file_) {
      trace_file_ = std::make_unique<OutputFile>();
      if (const std::string error = trace_file_->open(*options_.trace); !error.empty())
        throw std::runtime_error(fmt::format("cannot write the trace file `{}`: {}", *options_.trace, error));
      trace_file_->stream() << TraceWriter::header() << '\n';
    }
    if (!trace_writer_) {
      trace_writer_ =
          std::make_unique<TraceWriter>(trace_file_ ? &trace_file_->stream() : nullptr, options_.seed, err_);
    }
  }
  engine_->set_observer(trace_writer_.get());
}

void Interpreter::check_stop() {
  const StopRequest* stop = options_.stop;
  if (!stop || stop->requested() == 0) return;
  if (engine_) engine_->halt_all(stop->emergency());
  throw StopError(stop->reason(), stop->requested(), stop->emergency());
}

namespace {

// A stop's error at `where`; an emergency one says what it did.
Diagnostic stop_diagnostic(const SourceRange& where, const StopError& e) {
  Diagnostic d = make_error(where, e.what());
  if (e.emergency()) {
    // A second signal (docs/repl.md): say what it did and what undoes it.
    d.notes.push_back(make_note(where,
                                "a second signal: an emergency stop (command 13) was sent to every "
                                "actuator; each moves again only after `INITIALIZE` (language.md)"));
  }
  return d;
}

// A motion refused with code 6 (stopped by an emergency stop) gets the way out as a note.
void add_emergency_stop_hint(const std::exception& e, Diagnostic& d) {
  const auto* device = dynamic_cast<const DeviceError*>(&e);
  if (!device || device->fault().kind != DeviceFault::Kind::actuator_code ||
      device->fault().code != device_code::stopped) {
    return;
  }
  d.notes.push_back(
      make_note(d.range, fmt::format("an emergency stop holds `{0}`: `INITIALIZE {0}` lets it move again",
                                     device->fault().device)));
}

}  // namespace

void Interpreter::report_runtime_error(const SourceRange& where, const std::string& message) {
  if (engine_) engine_->halt_all(false);
  print_diagnostics({make_error(where, message)}, sources_, err_);
}

bool Interpreter::execute_block(const Block& block, int cycle) {
  Evaluator evaluator(*this, cycle);
  const auto where = [&evaluator]() { return evaluator.current() ? *evaluator.current() : SourceRange{}; };
  try {
    evaluator.block(block);
    return true;
  } catch (const CellUnreachable&) {
    // Reported by ensure_cell.
  } catch (const StopError& e) {
    // A signal, or `q` at the --step prompt: every actuator is halted already (by the engine, or
    // by check_stop between statements). Reported at the statement it stopped.
    stop_status_ = e.request() != 0 ? 128 + e.request() : 1;
    stop_emergency_ = e.emergency();
    print_diagnostics({stop_diagnostic(where(), e)}, sources_, err_);
  } catch (const EvaluationError& e) {
    // An error of the program itself: the range is the expression's; halt, then report. One that
    // points into a definition file (a size function) also names the statement being executed.
    const SourceRange statement = where();
    if (statement.file && e.range().file && *statement.file != *e.range().file) {
      if (engine_) engine_->halt_all(false);
      Diagnostic d = make_error(e.range(), e.what());
      d.notes.push_back(make_note(statement, "while executing this statement"));
      print_diagnostics({d}, sources_, err_);
    } else {
      report_runtime_error(e.range(), e.what());
    }
  } catch (const std::exception& e) {
    // A fault of the cell (DeviceError, ServoError, LearnedModelError): the engine has halted every
    // actuator already; point at the reading that failed in an expression (`PRINT angle OF force`),
    // else at the statement being executed.
    Diagnostic d = make_error(evaluator.fault_site()       ? *evaluator.fault_site()
                              : evaluator.failed_reading() ? *evaluator.failed_reading()
                                                           : where(),
                              e.what());
    add_emergency_stop_hint(e, d);
    if (engine_) engine_->halt_all(false);
    print_diagnostics({d}, sources_, err_);
  }
  return false;
}

int Interpreter::run_file(const std::string& path, const FileText* read) {
  const auto started = std::chrono::steady_clock::now();
  // `slp run -` reads standard input, named `<stdin>` in messages as `slp check -` names it.
  const std::string name = path == "-" ? "<stdin>" : path;
  const FileText file = read ? *read : read_file_text(path);
  if (!file.text) {
    err_ << fmt::format("{}: error: cannot read: {}\n", name, file.error);
    return 2;
  }
  const SourceFile& source = sources_.add(name, *file.text);
  const std::filesystem::path folder =
      path == "-" ? std::filesystem::current_path() : std::filesystem::path(path).parent_path();
  CheckedProgram checked = check_program_file(source, folder, definition_paths_, sources_);
  print_diagnostics(checked.diagnostics, sources_, err_);
  if (checked.unreadable_definition_file) return 2;
  if (has_errors(checked.diagnostics)) return 1;
  if (checked.statement_count == 0) {
    err_ << fmt::format("{}: warning: the program has no statements: nothing runs\n", name);
  }
  if (const int status = prepare_outputs(path, checked); status != 0) return status;
  cell_ = std::move(checked.cell);
  variable_slots_ = std::move(checked.variable_slots);
  task_slots_ = std::move(checked.task_slots);
  size_slots();
  auto program = std::make_unique<Program>(std::move(checked.program));
  define_tasks(*program);
  try {
    start_cell();
  } catch (const EvaluationError& e) {
    // A size function the simulated cell cannot invert: reported where it is defined.
    print_diagnostics({make_error(e.range(), e.what())}, sources_, err_);
    return 1;
  } catch (const RemoteCellFileError& e) {
    err_ << e.what();  // rendered diagnostics of the devices file
    return 1;
  } catch (const std::exception& e) {
    err_ << fmt::format("slp run: {}\n", e.what());
    return 1;
  }
  bool ok = true;
  int cycles_run = 0;
  for (int cycle = 1; cycle <= options_.cycles && ok; ++cycle) {
    if (cycle > 1 && options_.stop && options_.stop->requested() != 0) {
      // A signal between two cycles (while the learned model was written, say): no statement ran,
      // so no line is the place; said of the file.
      const StopRequest& stop = *options_.stop;
      engine_->halt_all(stop.emergency());
      stop_status_ = 128 + stop.requested();
      stop_emergency_ = stop.emergency();
      err_ << fmt::format("{}: error: {} between cycles {} and {}: no statement was running\n", name,
                          stop.reason(), cycle - 1, cycle);
      ok = false;
      break;
    }
    engine_->begin_program_cycle(cycle);
    ok = execute_block(program->statements, cycle);
    if (ok) {
      try {
        engine_->end_program_cycle();
      } catch (const std::exception& e) {
        engine_->halt_all(false);
        err_ << fmt::format("slp run: {}\n", e.what());
        ok = false;
      }
    }
    ++cycles_run;
    if (ok) cycles_completed_ = cycles_run;
    if (!ok && stop_status_ == 0) {
      // A runtime error: where in the run it happened, so that it can be run again up to there.
      const std::string covered = cycles_completed_ == 0
                                      ? "no cycle was completed before it"
                                      : fmt::format("the report covers the {} cycle{} before it",
                                                    cycles_completed_, cycles_completed_ == 1 ? "" : "s");
      err_ << fmt::format("{}: the run stopped in cycle {} of {} (seed {}); {}\n", name, cycle,
                          options_.cycles, options_.seed, covered);
    }
  }
  kept_programs_.push_back(std::move(program));
  const int output_status = finish_outputs();

  RunDescription run;
  run.program = name;
  run.cycles = ok ? cycles_run : cycles_completed_;  // stopped: the cycles completed
  run.first_seed = run.last_seed = options_.seed;
  run.weighting = std::string(to_string(options_.weighting));
  run.weighting_description = options_.describe_weighting();
  run.estimator = std::string(to_string(options_.effective_estimator()));
  run.feedback = std::string(to_string(options_.effective_feedback()));
  run.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  // A stop or a runtime error prints the report so far; an emergency stop prints nothing more
  // (docs/commands.md).
  const bool reported = !stop_emergency_;
  if (reported && options_.reporter && (options_.summary_json || options_.report)) {
    options_.reporter(out_, run, *engine_, options_.summary_json);
  }
  if (stop_status_ != 0) return stop_status_;
  return !ok ? 1 : output_status;
}

std::optional<std::string> run_output_clash(const std::string& program,
                                            const std::vector<std::string>& definition_files,
                                            const RunOptions& options) {
  std::vector<RunFile> inputs{{"the program", program}};
  for (const std::string& file : definition_files) inputs.push_back({"a definition file", file});
  if (options.learned && options.resume) inputs.push_back({"the learned model", *options.learned});
  std::vector<RunFile> outputs;
  if (options.learned) outputs.push_back({"--learned", *options.learned});
  if (options.trace) outputs.push_back({"--trace", *options.trace});
  // Standard output redirected to a file (`> p.slp` has emptied it already; `>> p.slp` has not).
  struct stat out {};
  if (::fstat(STDOUT_FILENO, &out) == 0 && S_ISREG(out.st_mode)) {
    outputs.push_back({"the standard output", "/dev/stdout"});
  }
  return output_clash(inputs, outputs, {{"--learned", "the learned model"}});
}

int Interpreter::prepare_outputs(const std::string& program, const CheckedProgram& checked) {
  if (const auto clash = run_output_clash(program, checked.records.files, options_)) {
    err_ << *clash << '\n';
    return 2;
  }
  if (options_.learned) {
    try {
      learned_lock_ = std::make_unique<LearnedModelLock>(*options_.learned);
    } catch (const LearnedModelError& e) {
      err_ << fmt::format("{}: error: --learned: {}\n", *options_.learned, e.what());
      return 2;
    }
  }
  if (options_.learned && options_.resume) {
    // The model to start from is read before anything moves (once the lock has refused what is no
    // regular file): one that cannot be read is a file like the program, exit status 2.
    if (const FileText model = read_file_text(*options_.learned); !model.text) {
      err_ << fmt::format("{}: error: --resume: cannot read the learned model: {}\n", *options_.learned,
                          model.error);
      return 2;
    }
  }
  if (options_.trace && !external_trace_) {
    trace_file_ = std::make_unique<OutputFile>();
    if (const std::string error = trace_file_->open(*options_.trace); !error.empty()) {
      err_ << fmt::format("{}: error: --trace: cannot write: {}\n", *options_.trace, error);
      return 2;
    }
    trace_file_->stream() << TraceWriter::header() << '\n';
  }
  return 0;
}

int Interpreter::finish_outputs() {
  if (!trace_file_) return 0;
  const std::string error = trace_file_->close();
  if (error.empty()) return 0;
  err_ << fmt::format("{}: error: --trace: cannot write: {}\n", *options_.trace, error);
  return 2;
}

bool Interpreter::execute(const std::string& text, const std::string& name,
                          const std::filesystem::path& folder, std::optional<int> cycle) {
  stop_status_ = 0;
  stop_emergency_ = false;
  const SourceFile& source = sources_.add(name, text);
  ParseResult parsed = parse(source);
  std::vector<Diagnostic> diagnostics = std::move(parsed.diagnostics);
  auto program = std::make_unique<Program>(std::move(parsed.program));

  // USE in a session replaces that kind of definition file and starts a new cell; a USE of the
  // file in force already changes nothing, so that `:run N` keeps what the cell learned.
  bool uses = false;
  for (const UseStatement* use : use_statements(*program, diagnostics)) {
    std::optional<std::string>& slot = use->kind == UseKind::task     ? definition_paths_.task
                                       : use->kind == UseKind::states ? definition_paths_.states
                                                                      : definition_paths_.positions;
    const std::filesystem::path path(use->path.value);
    std::string file =
        folder.empty() || path.is_absolute() ? use->path.value : (folder / path).lexically_normal().string();
    if (slot == file) continue;
    slot = std::move(file);
    uses = true;
  }
  if (uses ||
      (!engine_ && (definition_paths_.task || definition_paths_.states || definition_paths_.positions))) {
    engine_.reset();  // before the definitions it refers to are replaced
    tap_.reset();
    simulation_.reset();
    remote_cell_.reset();
    devices_ = nullptr;
    control_ = nullptr;
    cycles_completed_ = 0;  // a new cell
    DefinitionLoad load = load_definition_files(Program{}, {}, definition_paths_, sources_);
    for (Diagnostic& d : load.diagnostics) diagnostics.push_back(std::move(d));
    if (!has_errors(diagnostics)) cell_ = build_cell(load.records, diagnostics);
  }
  CheckContext context;
  for (std::size_t slot = 0; slot < variable_assigned_.size(); ++slot) {
    if (variable_assigned_[slot]) context.variables.push_back(variable_slots_.keys()[slot]);
  }
  for (std::size_t slot = 0; slot < task_nodes_.size(); ++slot) {
    if (task_nodes_[slot]) context.tasks.push_back(task_slots_.keys()[slot]);
  }
  context.sources = &sources_;
  context.variable_slots = &variable_slots_;
  context.task_slots = &task_slots_;
  std::vector<std::string> reserved_states;
  context.reserved_states = &reserved_states;
  check_names(*program, cell_, diagnostics, context);
  size_slots();  // the names the line adds have slots, with no value
  print_diagnostics(diagnostics, sources_, err_);
  if (has_errors(diagnostics)) return false;
  // The slots the checks bound the states the line teaches to (CheckContext::reserved_states).
  if (cell_.states) {
    for (const std::string& state_name : reserved_states) cell_.states->reserve(state_name);
  }
  // A cell on the bus is reached at the first statement that needs it (Evaluator::engine).
  if (!options_.remote && !ensure_cell()) return false;
  define_tasks(*program);
  const int this_cycle = cycle ? *cycle : cycles_completed_ + 1;
  if (cycle && engine_) engine_->begin_program_cycle(this_cycle);
  bool ok = execute_block(program->statements, this_cycle);
  if (ok && cycle) {
    try {
      if (engine_) engine_->end_program_cycle();
      cycles_completed_ = this_cycle;
      if (engine_) engine_->begin_program_cycle(this_cycle + 1);  // the cycle the next chunk runs in
    } catch (const std::exception& e) {
      engine_->halt_all(false);
      err_ << fmt::format("slp repl: {}\n", e.what());
      ok = false;
    }
  }
  kept_programs_.push_back(std::move(program));
  return ok;
}

bool Interpreter::ensure_cell() {
  if (engine_) return true;
  try {
    start_cell();
    engine_->begin_program_cycle(cycles_completed_ + 1);
    return true;
  } catch (const EvaluationError& e) {
    print_diagnostics({make_error(e.range(), e.what())}, sources_, err_);
  } catch (const RemoteCellFileError& e) {
    err_ << e.what();
  } catch (const std::exception& e) {
    err_ << fmt::format("slp repl: {}\n", e.what());
  }
  engine_.reset();
  cell_unreachable_ = options_.remote.has_value();
  return false;
}

void Interpreter::reset() {
  cycles_completed_ = 0;
  variable_slots_.clear();
  variable_values_.clear();
  variable_assigned_.clear();
  task_slots_.clear();
  task_nodes_.clear();
  kept_programs_.clear();
  engine_.reset();
  tap_.reset();
  simulation_.reset();
  remote_cell_.reset();
  devices_ = nullptr;
  control_ = nullptr;
  DefinitionLoad load = load_definition_files(Program{}, {}, definition_paths_, sources_);
  std::vector<Diagnostic> diagnostics = std::move(load.diagnostics);
  cell_ = {};
  if (!has_errors(diagnostics)) cell_ = build_cell(load.records, diagnostics);
  print_diagnostics(diagnostics, sources_, err_);
}

std::vector<std::string> Interpreter::variable_names() const {
  std::vector<std::string> names;
  for (std::size_t slot = 0; slot < variable_assigned_.size(); ++slot) {
    if (variable_assigned_[slot]) names.push_back(variable_slots_.keys()[slot]);
  }
  return names;
}

std::vector<std::string> Interpreter::task_names() const {
  std::vector<std::string> names;
  for (const TaskStatement* task : task_nodes_) {
    if (task) names.push_back(task->name.spelling);
  }
  return names;
}

std::size_t Interpreter::name_lookups() const {
  const InstalledTask& task = cell_.task ? *cell_.task : empty_task_;
  const StateTable& states = cell_.states ? *cell_.states : empty_states_;
  return task.actuators().lookups() + task.sensors().lookups() + task.io_channels().lookups() +
         states.lookups() + variable_slots_.lookups() + task_slots_.lookups();
}

void Interpreter::size_slots() {
  variable_values_.resize(variable_slots_.size(), 0.0);
  variable_assigned_.resize(variable_slots_.size(), 0);
  task_nodes_.resize(task_slots_.size(), nullptr);
}

void Interpreter::define_tasks(const Program& program) {
  for (const Statement& s : program.statements) {
    if (const auto* t = std::get_if<TaskStatement>(&s.node)) task_nodes_[t->name.binding.index] = t;
  }
}

}  // namespace slp
