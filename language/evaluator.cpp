#include "language/evaluator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <ostream>
#include <thread>

#include "language/cell_names.hpp"
#include "language/device_tap.hpp"
#include "language/diagnostic_output.hpp"
#include "language/evaluation_error.hpp"
#include "language/expression_eval.hpp"
#include "language/faults.hpp"
#include "language/reading_scope.hpp"
#include "language/scope_exit.hpp"
#include "runtime/confidence.hpp"
#include "runtime/digital_io.hpp"
#include "runtime/simulated_cell.hpp"

namespace slp {

namespace {

// How deep PERFORM may nest (a task that performs itself would otherwise exhaust the stack).
constexpr int max_perform_depth = 100;
// How many blocks may be running one inside the other, across PERFORMs: each is a frame of stack
// (about 0.1 KiB, 0.6 KiB under AddressSanitizer), and 100 PERFORMs through the 100 blocks the
// parser allows would take 7 MiB of the usual 8 MiB under AddressSanitizer (language.md, tasks).
constexpr int max_running_blocks = 1000;

// A cell on the bus that could not be reached at its first use (reported): the chunk ends.
struct CellUnreachable {};

// What RETRY throws to the TRY whose handler runs it (not an exception of the program: a TRY lets
// it pass its own body on to the handler around).
struct RetrySignal {
  long long limit = 0;
};

// A fault being handled by an ON handler.
struct Handling {
  std::exception_ptr fault;
  FaultKind kind = FaultKind::any;
  std::string message;
  SourceRange site;  // where it happened
};

// ---------------------------------------------------------------------------------------------
// Executing statements

class Evaluator final : public ExpressionContext {
 public:
  Evaluator(EvaluatorContext& context, int cycle)
      : in_(context),
        names_(context.definitions, context.task, context.states),
        cycle_(cycle),
        readings_(context.task.sensors().size()) {}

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
    if (in_.variables.assigned[binding.index]) return in_.variables.values[binding.index];
    throw EvaluationError(name.range, fmt::format("variable `{}` has no value yet", name.spelling));
  }

  double of(const OfExpression& of, const SourceRange& range) override {
    switch (of.object.binding.kind) {
      case Binding::Kind::sensor:
        if (const Sensor* s = names_.bound_sensor(of.object)) return read_attribute(*s, of.attribute, range);
        break;
      case Binding::Kind::state:
        if (names_.bound_state(of.object))
          return state_component(names_.state(of.object), of.attribute, range);
        break;
      case Binding::Kind::actuator:
        if (names_.bound(of.object, Binding::Kind::actuator)) {
          return actuator_component(names_.actuator(of.object), of.attribute, range);
        }
        break;
      default:
        if (names_.bound(of.attribute, Binding::Kind::io_channel))
          return channel_level(names_.io_channel(of.attribute), range);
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
    return state_component(names_.state(of.object), of.attribute, range);
  }

 private:
  const InstalledTask& task() const { return in_.task; }
  StateTable& states() { return in_.states; }
  Engine& engine() {
    if (!in_.cell && !in_.start_cell()) throw CellUnreachable{};
    return in_.cell->engine();
  }
  // A real cell on the bus: its slaves serve the device topics only, no simulator's side channel.
  bool real_bus_cell() const { return in_.cell && in_.cell->real_bus_cell(); }

  // `component OF act`: where the actuator is (language.md, *Guarded motion*).
  double actuator_component(const Actuator& a, const Name& component, const SourceRange& range) {
    const int i = names_.component_of(component);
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
    const int i = names_.component_of(component);
    if (i < 0) {
      throw EvaluationError(
          range, fmt::format("a state has the components x, y, z, o, a and t, not `{}`", component.spelling));
    }
    return st.current().vector()[i];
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
    const std::size_t attribute = names_.attribute_of(s, attribute_name);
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

  Vector6 vector(const Expression& e) { return evaluate_vector(e, *this); }
  double number(const Expression& e) { return evaluate_number(e, *this); }

  // RunOptions::work_limit.
  void spend(std::uint64_t units) {
    const std::uint64_t limit = in_.options.work_limit;
    if (limit == 0) return;
    work_ += units;
    if (work_ > limit) {
      throw EvaluationError(current_ ? *current_ : SourceRange{},
                            fmt::format("more than {} statements, loop rounds and steps executed "
                                        "(the work limit)",
                                        limit));
    }
  }

  // Between statements: when options.stop asks, halts every actuator and throws StopError.
  void check_stop() {
    const StopRequest* stop = in_.options.stop;
    if (!stop || stop->requested() == 0) return;
    if (in_.cell) in_.cell->engine().halt_all(stop->emergency());
    throw StopError(stop->reason(), stop->requested(), stop->emergency());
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

  std::vector<ServoCondition> conditions(const std::vector<Condition>& conditions,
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

  // `WITH c % CONFIDENCE`: more than 0 and less than 100 percent, as `--confidence` (no servo can
  // be certain); the engine's fraction.
  double asked_confidence(const Expression& e) {
    const double value = number(e);
    if (!askable_confidence_percent(value)) {
      throw EvaluationError(
          e.range, fmt::format("a confidence is a percentage more than 0 and less than 100, not {}", value));
    }
    return value / 100.0;
  }

  void statement(const Statement& s) {
    current_ = &s.range;
    readings_.clear();  // a statement's own readings (language.md, *Expressions*)
    if (!std::holds_alternative<UseStatement>(s.node)) check_stop();  // a USE line does not run
    spend(1);
    std::visit([&](const auto& node) { run(node, s); }, s.node);
    if (in_.after_statement) in_.after_statement(s);
  }

  void run(const UseStatement&, const Statement&) {}  // read before anything runs
  void run(const TeachStatement& n, const Statement&) {
    const Pose X(vector(n.coordinates));
    engine().teach(names_.state_to_teach(n.state), X);
  }
  void run(const DefineStatement& n, const Statement&) {
    engine().define_state(names_.state_to_teach(n.state), names_.actuator(n.actuator));
  }
  // The source text of an expression, for messages (`zerror OF ircc > 5`).
  std::string source_text(const Expression& e) const {
    const SourceFile* file = e.range.file ? in_.sources.find(*e.range.file) : nullptr;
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
    const ScopeExit reset([this] { safety_test_ = false; });
    return evaluate_test(test, *this);
  }

  // SEARCH (language.md, *SEARCH*): the bounds and the attributes, the safety levels around it
  // after every move, the UNTIL test at a point where the attributes read in range.
  void run(const SearchStatement& n, const Statement& s) {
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
    const Actuator& a = names_.actuator(n.actuator);
    if (n.by) {
      const Correction by(vector(*n.by));
      const std::optional<MotionGuard> guard = guard_for(n, 0);
      engine().move_by(a, by, guard ? &*guard : nullptr);
      return;
    }
    const std::vector<ServoCondition> conds = conditions(n.conditions, n.confidence.get());
    if (!n.target) {
      const std::optional<MotionGuard> guard = guard_for(n, 0);
      engine().servo(a, conds, guard ? &*guard : nullptr);
    } else if (n.straight) {
      const int steps =
          n.steps ? static_cast<int>(whole(*n.steps, "the number of steps", 1, max_straight_steps)) : 1;
      spend(static_cast<std::uint64_t>(steps));
      const std::optional<MotionGuard> guard = guard_for(n, n.steps ? steps : 0);
      engine().move_straight(a, names_.positioned(names_.state(*n.target), s.range), steps, conds,
                             guard ? &*guard : nullptr);
    } else {
      const std::optional<MotionGuard> guard = guard_for(n, 0);
      engine().move_to(a, names_.positioned(names_.state(*n.target), s.range), conds,
                       n.indexed_by ? &names_.state(*n.indexed_by) : nullptr, guard ? &*guard : nullptr);
    }
  }
  void run(const EndIndexingStatement& n, const Statement&) { engine().end_indexing(names_.state(n.state)); }
  void run(const FeedForwardStatement& n, const Statement&) {
    // The checks have made every component's sensor the first one's, each attribute once.
    feed_forward_.clear();
    const std::optional<double> asked =
        n.confidence ? std::optional(asked_confidence(*n.confidence)) : std::nullopt;
    for (const FeedForwardComponent& c : n.components) {
      const Sensor& s = names_.sensor(c.sensor);
      feed_forward_.push_back({&s, names_.attribute_of(s, c.attribute), number(c.setpoint), asked});
    }
    engine().feed_forward(feed_forward_, names_.state(n.state));
  }
  void run(const ShiftStatement& n, const Statement&) {
    engine().shift(names_.state(n.state), Correction(vector(n.by)));
  }
  void run(const IndexStatement& n, const Statement&) {
    engine().index(names_.state(n.state), names_.state(n.index));
  }
  void run(const SetSpeedStatement& n, const Statement&) {
    engine().set_speed(names_.actuator(n.actuator), percent(n.value, "a speed"));
  }
  void run(const SetAccelerationStatement& n, const Statement&) {
    engine().set_acceleration(names_.actuator(n.actuator), percent(n.value, "an acceleration"));
  }
  void run(const InitializeStatement& n, const Statement&) {
    engine().initialise(names_.actuator(n.actuator));
  }
  void run(const HaltStatement& n, const Statement&) { engine().halt(names_.actuator(n.actuator)); }
  void run(const EmergencyStopStatement& n, const Statement&) {
    engine().emergency_stop(names_.actuator(n.actuator));
  }
  void assign(const Name& variable, double value) {
    in_.variables.values[variable.binding.index] = value;
    in_.variables.assigned[variable.binding.index] = 1;
  }
  void run(const LetStatement& n, const Statement&) {
    const double value = number(n.value);  // `LOCAL x = x + 1` reads the x it is about to hide
    // language.md, *TASK*: a LOCAL's variable is the running PERFORM's own; what it held before
    // comes back when the PERFORM ends (saved once per PERFORM, however often the LOCAL runs).
    if (n.local && frame_ != nullptr && n.variable.binding.kind == Binding::Kind::variable) {
      const std::uint32_t slot = n.variable.binding.index;
      const bool saved =
          std::any_of(frame_->begin(), frame_->end(), [&](const SavedVariable& v) { return v.slot == slot; });
      if (!saved) frame_->push_back({slot, in_.variables.values[slot], in_.variables.assigned[slot]});
    }
    assign(n.variable, value);
  }
  void run(const PrintStatement& n, const Statement&) {
    std::string line;
    for (const PrintItem& item : n.items) {
      if (const auto* text = std::get_if<StringLiteral>(&item)) {
        line += text->value;
      } else if (const auto* formatted = std::get_if<FormattedNumber>(&item)) {
        const double value = number(formatted->value);
        const long long width =
            formatted->width ? whole(*formatted->width, "a width", 0, max_print_width) : 0;
        std::optional<long long> decimals;
        if (formatted->decimals)
          decimals = whole(*formatted->decimals, "the number of decimals", 0, max_print_decimals);
        line += print_formatted(value, decimals, width, in_.options.print_digits);
      } else if (const auto* fault = std::get_if<FaultPrintItem>(&item)) {
        if (handling_.empty()) throw EvaluationError(fault->range, "no fault is being handled here");
        line += fault->item == FaultItem::message ? handling_.back().message
                                                  : std::string(fault_kind_spelling(handling_.back().kind));
      } else {
        line += print_number(number(std::get<Expression>(item)), in_.options.print_digits);
      }
    }
    in_.out << line << '\n';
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
      if (++rounds > in_.options.iteration_limit) {
        throw EvaluationError(s.range,
                              fmt::format("`WHILE` went round more than {} times (the iteration limit, "
                                          "--iteration-limit)",
                                          in_.options.iteration_limit));
      }
      block(n.body);
    }
  }
  void run(const TaskStatement&, const Statement&) {}  // defined before anything runs
  void run(const PerformStatement& n, const Statement& s) {
    const TaskStatement* const performed = in_.tasks.nodes[n.task.binding.index];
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
      saved.push_back({slot, in_.variables.values[slot], in_.variables.assigned[slot]});
      assign(task.parameters[i], values[i]);
    }
    const ScopeExit restore([this, &saved, outer = frame_] {
      for (auto s = saved.rbegin(); s != saved.rend(); ++s) {
        in_.variables.values[s->slot] = s->value;
        in_.variables.assigned[s->slot] = s->assigned;
      }
      frame_ = outer;
    });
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
    } else if (real_bus_cell() && !in_.options.dry_run) {
      using Clock = std::chrono::steady_clock;
      const Clock::time_point until =
          Clock::now() +
          std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(std::min(seconds, 1e9)));
      for (Clock::time_point now = Clock::now(); now < until; now = Clock::now()) {
        check_stop();
        std::this_thread::sleep_for(std::min<Clock::duration>(until - now, std::chrono::milliseconds(50)));
      }
    }
  }
  void run(const SimulateMeasurementNoiseStatement& n, const Statement& s) {
    const Vector6 v = vector(n.variance);
    if (SimulationControl* sim = simulation(s, "SIMULATE MEASUREMENT NOISE"))
      sim->simulate_measurement_noise(names_.sensor(n.sensor).name(), v);
  }
  void run(const SimulateSystemNoiseStatement& n, const Statement& s) {
    const Vector6 v = vector(n.variance);
    const Vector6 mean = n.mean ? vector(*n.mean) : Vector6::Zero();
    if (SimulationControl* sim = simulation(s, "SIMULATE SYSTEM NOISE"))
      sim->simulate_system_noise(names_.state(n.state).name(), v, mean);
  }
  void run(const SimulateActuatorNoiseStatement& n, const Statement& s) {
    const Vector6 v = vector(n.variance);
    if (SimulationControl* sim = simulation(s, "SIMULATE ACTUATOR NOISE"))
      sim->simulate_actuator_noise(names_.actuator(n.actuator).name(), v);
  }
  void run(const SimulateOffsetStatement& n, const Statement& s) {
    const Vector6 v = vector(n.offset);
    if (SimulationControl* sim = simulation(s, "SIMULATE OFFSET"))
      sim->simulate_offset(names_.state(n.state).name(), v);
  }
  void run(const SimulateContactStatement& n, const Statement& statement) {
    const Sensor& s = names_.sensor(n.sensor);
    const std::size_t attribute = names_.attribute_of(s, n.attribute);
    State& st = names_.state(n.state);
    if (SimulationControl* sim = simulation(statement, "SIMULATE CONTACT"))
      sim->simulate_contact(s.name(), s.attribute(attribute).name, st.name());
  }

  // --- Digital I/O (language.md, *Digital I/O*)

  template <class Call>
  auto io_call(Call&& call) {
    try {
      engine();  // reaches a cell on the bus at its first use
      return call(in_.cell->devices());
    } catch (const DeviceError&) {
      engine().halt_all(false);
      throw;
    }
  }
  bool io_level(const IoChannel& channel) {
    return io_call([&](Devices& devices) { return read_level(devices, channel); });
  }
  void run(const SetOutputStatement& n, const Statement&) {
    const IoChannel& channel = names_.io_channel(n.channel, n.device);
    io_call([&](Devices& devices) { set_output(devices, channel, n.on); });
  }
  void run(const WaitForInputStatement& n, const Statement&) {
    const IoChannel& channel = names_.io_channel(n.channel, n.device);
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
      if (io_level(channel) == n.on || in_.options.dry_run) return;
      if (waited >= limit) break;
      const double step = std::min(io_poll_seconds, limit - waited);
      pause(step);  // simulated time, or real time on a real cell
      waited = limit - waited - step < 1e-9 ? limit : waited + step;
      spend(1);
      check_stop();
    }
    engine().halt_all(false);
    throw IoTimeoutError(fmt::format("`WAIT FOR` timed out: {} did not read {} within {} second{}",
                                     channel.description(), level_word(n.on), limit,
                                     limit == 1.0 ? "" : "s"));
  }
  void run(const SimulateInputStatement& n, const Statement& s) {
    const IoChannel& channel = names_.io_channel(n.channel, n.device);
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
      const ScopeExit pop([this] { handling_.pop_back(); });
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
    const ScopeExit pop([this] { safeties_.pop_back(); });
    block(n.body);
  }

  void run(const SimulateFailureStatement& n, const Statement& s) {
    if (SimulationControl* sim = simulation(s, "SIMULATE FAILURE"))
      sim->simulate_failure(names_.failing_device(n.sensor), true);
  }
  void run(const SimulateRecoveryStatement& n, const Statement& s) {
    if (SimulationControl* sim = simulation(s, "SIMULATE RECOVERY"))
      sim->simulate_failure(names_.failing_device(n.sensor), false);
  }

  // The simulation statements set up the truth of the simulated cell; a dry run walks a perfect one.
  SimulationControl* simulation() {
    if (in_.options.dry_run) return nullptr;
    engine();  // reaches a cell on the bus at its first use
    return in_.cell->control();
  }
  // The same for a SIMULATE statement: on a real cell on the bus, a runtime error at the statement.
  SimulationControl* simulation(const Statement& statement, std::string_view what) {
    engine();  // a cell on the bus is reached first: whether it is a real one
    if (!in_.options.dry_run && real_bus_cell()) {
      throw EvaluationError(
          statement.range,
          fmt::format("{} needs a simulated cell, and the cell on the bus ({}) is a real one: its slaves "
                      "announce no simulated cell",
                      what, in_.options.remote->where));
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
  EvaluatorContext& in_;
  const CellNames names_;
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

}  // namespace

// ---------------------------------------------------------------------------------------------
// One execution

ExecutionOutcome execute_block(const Block& block, int cycle, EvaluatorContext& context) {
  ExecutionOutcome outcome;
  Evaluator evaluator(context, cycle);
  const auto where = [&evaluator]() { return evaluator.current() ? *evaluator.current() : SourceRange{}; };
  const auto halt = [&context] {
    if (context.cell) context.cell->engine().halt_all(false);
  };
  try {
    evaluator.block(block);
    return outcome;
  } catch (const CellUnreachable&) {
    // Reported by start_cell.
  } catch (const StopError& e) {
    // A signal, or `q` at the --step prompt: every actuator is halted already (by the engine, or
    // by check_stop between statements). Reported at the statement it stopped.
    outcome.stop_status = e.request() != 0 ? 128 + e.request() : 1;
    outcome.stop_emergency = e.emergency();
    print_diagnostics({stop_diagnostic(where(), e)}, context.sources, context.err);
  } catch (const EvaluationError& e) {
    // An error of the program itself: the range is the expression's; halt, then report. One that
    // points into a definition file (a size function) also names the statement being executed.
    const SourceRange statement = where();
    halt();
    Diagnostic d = make_error(e.range(), e.what());
    if (statement.file && e.range().file && *statement.file != *e.range().file) {
      d.notes.push_back(make_note(statement, "while executing this statement"));
    }
    print_diagnostics({d}, context.sources, context.err);
  } catch (const std::exception& e) {
    // A fault of the cell (DeviceError, ServoError, LearnedModelError): the engine has halted every
    // actuator already; point at the reading that failed in an expression (`PRINT angle OF force`),
    // else at the statement being executed.
    Diagnostic d = make_error(evaluator.fault_site()       ? *evaluator.fault_site()
                              : evaluator.failed_reading() ? *evaluator.failed_reading()
                                                           : where(),
                              e.what());
    add_emergency_stop_hint(e, d);
    halt();
    print_diagnostics({d}, context.sources, context.err);
  }
  outcome.ok = false;
  return outcome;
}

}  // namespace slp
