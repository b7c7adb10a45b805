#pragma once
// The evaluator's inside, shared by its rooms: the walk of the tree here (a block, a statement,
// inline so that each room's loops dispatch a statement as one file did: bench/variables.slp ran
// 9% slower with the walk out of line), evaluator.cpp (the values of a statement's expressions and
// their readings, the checks of the values statements take, LET and PRINT, one execution),
// evaluator_motion.cpp (the statements of motion and the states, guarded by UNTIL and SAFETY WHEN),
// evaluator_control.cpp (IF, the loops, PERFORM, and TRY's handlers with RETRY, RAISE and SAFETY)
// and evaluator_io.cpp (time, digital I/O and the SIMULATE statements). Not part of the API: the
// session sees language/evaluator.hpp only.

#include <fmt/format.h>

#include <cstdint>
#include <exception>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "grammar/ast.hpp"
#include "language/cell_names.hpp"
#include "language/evaluation_error.hpp"
#include "language/evaluator.hpp"
#include "language/event_teller.hpp"
#include "language/expression_eval.hpp"
#include "language/faults.hpp"
#include "language/reading_scope.hpp"
#include "runtime/digital_io.hpp"
#include "runtime/simulated_cell.hpp"

namespace slp::evaluation {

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
// Executes statements against the live cell: one `run` per kind of statement (a visitor of the
// tree), each defined in the room of its family.
class Evaluator final : public ExpressionContext {
 public:
  Evaluator(EvaluatorContext& context, int cycle)
      : in_(context),
        names_(context.definitions, context.task, context.states, context.bindings),
        cycle_(cycle),
        readings_(context.task.sensors().size()),
        tell_(context.events, cycle) {
    if (context.cell) tell_.use_engine(&context.cell->engine());
  }

  void block(const Block& statements) {
    spend(1);  // a loop round or a branch, an empty one too
    ++running_blocks_;
    for (const Statement& s : statements) statement(s);
    --running_blocks_;
  }

  // --- evaluator.cpp: a statement's names and readings, the checks of its values, LET, PRINT
  double variable(const Name& name) override;
  double of(const OfExpression& of, const SourceRange& range) override;

 private:
  const InstalledTask& task() const { return in_.task; }
  StateTable& states() { return in_.states; }
  Engine& engine() {
    if (!in_.cell) {
      if (!in_.start_cell()) throw CellUnreachable{};
      tell_.use_engine(&in_.cell->engine());
    }
    return in_.cell->engine();
  }
  // A real cell on the bus: its slaves serve the device topics only, no simulator's side channel.
  bool real_bus_cell() const { return in_.cell && in_.cell->real_bus_cell(); }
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
  void statement(const Statement& s) {
    current_ = &s.range;
    readings_.clear();  // a statement's own readings (language.md, *Expressions*)
    if (!std::holds_alternative<UseStatement>(s.node)) check_stop();  // a USE line does not run
    spend(1);
    std::visit([&](const auto& node) { run(node, s); }, s.node);
    if (in_.after_statement) in_.after_statement(s);
  }
  void assign(const Name& variable, double value) {
    in_.variables.values[names_.binding(variable).index] = value;
    in_.variables.assigned[names_.binding(variable).index] = 1;
  }
  double actuator_component(const Actuator& a, const Name& component, const SourceRange& range);
  double state_component(const State& st, const Name& component, const SourceRange& range);
  double channel_level(const IoChannel& channel, const SourceRange& range);
  double read_attribute(const Sensor& s, const Name& attribute_name, const SourceRange& range);
  const SensorReply& scoped_reading(const Sensor& s);
  double percent(const Expression& e, std::string_view what);
  long long whole(const Expression& e, std::string_view what, int minimum, double maximum);
  double asked_confidence(const Expression& e);
  void run(const UseStatement&, const Statement&);
  std::string source_text(const Expression& e) const;
  void run(const LetStatement& n, const Statement&);
  void run(const PrintStatement& n, const Statement&);

  // --- evaluator_motion.cpp: motion and the states (language.md, *Guarded motion*, *SEARCH*)
  std::vector<ServoCondition> conditions(const std::vector<Condition>& conditions,
                                         const Expression* confidence);
  void run(const TeachStatement& n, const Statement&);
  void run(const DefineStatement& n, const Statement&);
  std::optional<MotionGuard> guard_for(const MoveStatement& n, int increments);
  bool safety_holds(const Expression& test);
  void run(const SearchStatement& n, const Statement& s);
  std::optional<MotionGuard> safety_guard();
  void run(const MoveStatement& n, const Statement& s);
  void run(const EndIndexingStatement& n, const Statement&);
  void run(const FeedForwardStatement& n, const Statement& statement);
  // A guarded motion's end: a guard_stop event when its UNTIL test stopped it.
  void told_guard(const Statement& s, const Actuator& a, const std::optional<MotionGuard>& guard,
                  const GuardOutcome& outcome);
  void run(const ShiftStatement& n, const Statement&);
  void run(const IndexStatement& n, const Statement&);
  void run(const SetSpeedStatement& n, const Statement&);
  void run(const SetAccelerationStatement& n, const Statement&);
  void run(const InitializeStatement& n, const Statement&);
  void run(const HaltStatement& n, const Statement&);
  void run(const EmergencyStopStatement& n, const Statement&);

  // --- evaluator_control.cpp: IF, the loops, TASK and PERFORM; TRY, RETRY, RAISE, SAFETY
  void run(const IfStatement& n, const Statement&);
  void run(const RepeatStatement& n, const Statement&);
  void run(const ForStatement& n, const Statement&);
  void run(const WhileStatement& n, const Statement& s);
  void run(const TaskStatement&, const Statement&);
  void run(const PerformStatement& n, const Statement& s);
  void run(const AbortStatement& n, const Statement& s);
  const FaultHandler* handler_for(const TryStatement& n, FaultKind kind) const;
  void run(const TryStatement& n, const Statement&);
  [[noreturn]] void raise_again(const Handling& h);
  void run(const RetryStatement& n, const Statement& s);
  void run(const RaiseStatement&, const Statement& s);
  void run(const SafetyStatement& n, const Statement&);

  // --- evaluator_io.cpp: time, digital I/O (language.md, *Digital I/O*) and the simulation
  void run(const WaitStatement& n, const Statement& s);
  void pause(double seconds);
  void run(const SimulateMeasurementNoiseStatement& n, const Statement& s);
  void run(const SimulateSystemNoiseStatement& n, const Statement& s);
  void run(const SimulateActuatorNoiseStatement& n, const Statement& s);
  void run(const SimulateOffsetStatement& n, const Statement& s);
  void run(const SimulateContactStatement& n, const Statement& statement);
  template <class Call>
  auto io_call(Call&& call);
  bool io_level(const IoChannel& channel);
  void run(const SetOutputStatement& n, const Statement& s);
  void run(const SensorSwitchStatement& n, const Statement& s);
  void run(const WaitForInputStatement& n, const Statement& s);
  void run(const SimulateInputStatement& n, const Statement& s);
  void run(const SimulateFailureStatement& n, const Statement& s);
  void run(const SimulateRecoveryStatement& n, const Statement& s);
  SimulationControl* simulation();
  SimulationControl* simulation(const Statement& statement, std::string_view what);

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
  EventTeller tell_;                             // the run's events (--events, --report)
};

}  // namespace slp::evaluation
