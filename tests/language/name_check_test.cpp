// The checks' bindings (name_check.hpp, language/resolution.hpp Bindings): what each name of a
// checked program is bound to, in a table of its own, for the evaluator to take it by index.
#include "language/name_check.hpp"

#include <catch2/catch.hpp>

#include <string>
#include <variant>
#include <vector>

#include "../runtime/layup_cell.hpp"
#include "grammar/parse.hpp"

namespace slp {
namespace {

// `text` parsed and checked against the lay-up cell; no errors.
struct Checked {
  Program program;
  CellDefinitions cell;
  NameSlots variables, tasks;
  std::vector<std::string> reserved;
  Bindings bindings;

  explicit Checked(const std::string& text) {
    ParseResult parsed = parse(text, "p.slp");
    REQUIRE(parsed.diagnostics.empty());
    program = std::move(parsed.program);
    cell.task = test::layup_task();
    cell.states = test::layup_states();
    std::vector<Diagnostic> diagnostics;
    CheckResult result = check_names(program, cell, diagnostics);
    variables = std::move(result.variable_slots);
    tasks = std::move(result.task_slots);
    reserved = std::move(result.reserved_states);
    bindings = std::move(result.bindings);
    REQUIRE(diagnostics.empty());
  }
  template <class Node>
  const Node& statement(std::size_t i) const {
    return std::get<Node>(program.statements.at(i).node);
  }
};

bool is(const Binding& binding, Binding::Kind kind, std::uint32_t index) {
  return binding.kind == kind && binding.index == index;
}

}  // namespace

TEST_CASE("NameSlots gives each key one slot, the next for a new one", "[names]") {
  NameSlots slots;
  CHECK(slots.slot("a") == 0);
  CHECK(slots.slot("b") == 1);
  CHECK(slots.slot("a") == 0);
  CHECK(slots.keys() == std::vector<std::string>{"a", "b"});
  CHECK(slots.lookups() == 3);
  slots.clear();
  CHECK(slots.size() == 0);
}

TEST_CASE("the checks bind states, variables, tasks and components, and reserve the taught states' slots",
          "[names]") {
  const Checked c(
      "TEACH above AS (450, 0, 300, 0, 0, 0)\n"  // 0: a state the program makes
      "LET n = 1\n"                              // 1
      "MOVE puma TO above\n"                     // 2
      "PERFORM show(n)\n"                        // 3
      "INDEX start BY stack\n"                   // 4
      "TASK show(k)\n"                           // 5
      "  PRINT x OF end + z OF puma + k + cycle\n"
      "END TASK\n");
  // The file's four states have the slots 0 to 3; `above` gets the next, reserved before the run.
  CHECK(c.reserved == std::vector<std::string>{"above"});
  const Name& taught = c.statement<TeachStatement>(0).state;
  CHECK(is(c.bindings[taught], Binding::Kind::state, 4));
  CHECK(c.bindings[taught].table == c.cell.states->stamp());
  CHECK(is(c.bindings[*c.statement<MoveStatement>(2).target], Binding::Kind::state, 4));
  CHECK(is(c.bindings[c.statement<IndexStatement>(4).state], Binding::Kind::state, 2));  // START
  CHECK(is(c.bindings[c.statement<IndexStatement>(4).index], Binding::Kind::state, 0));  // STACK
  // Variables in the order met: n, then the task's parameter k.
  CHECK(is(c.bindings[c.statement<LetStatement>(1).variable], Binding::Kind::variable, 0));
  const TaskStatement& task = c.statement<TaskStatement>(5);
  CHECK(is(c.bindings[task.parameters.at(0)], Binding::Kind::variable, 1));
  CHECK(c.variables.keys() == std::vector<std::string>{"n", "k"});
  CHECK(is(c.bindings[c.statement<PerformStatement>(3).task], Binding::Kind::task, 0));
  CHECK(is(c.bindings[task.name], Binding::Kind::task, 0));
  // `x OF end + z OF puma + k + cycle`: a state's component, an actuator's, a parameter, a builtin.
  const auto& print = std::get<PrintStatement>(task.body.at(0).node);
  const auto* sum = std::get_if<BinaryExpression>(&std::get<Expression>(print.items.at(0)).node);
  REQUIRE(sum);
  const auto& cycle = std::get<VariableExpression>(sum->right->node);
  CHECK(is(c.bindings[cycle.name], Binding::Kind::builtin, 0));
  const auto* left = std::get_if<BinaryExpression>(&sum->left->node);
  REQUIRE(left);
  CHECK(is(c.bindings[std::get<VariableExpression>(left->right->node).name], Binding::Kind::variable, 1));
  const auto* reads = std::get_if<BinaryExpression>(&left->left->node);
  REQUIRE(reads);
  const auto& of_state = std::get<OfExpression>(reads->left->node);
  CHECK(is(c.bindings[of_state.object], Binding::Kind::state, 3));  // END
  CHECK(is(c.bindings[of_state.attribute], Binding::Kind::component, 0));
  const auto& of_actuator = std::get<OfExpression>(reads->right->node);
  CHECK(is(c.bindings[of_actuator.object], Binding::Kind::actuator, 0));  // puma
  CHECK(is(c.bindings[of_actuator.attribute], Binding::Kind::component, 2));
}

}  // namespace slp

namespace slp {

TEST_CASE("a REPL's chunks number their names on from the last one's, and one table holds both", "[names]") {
  ParseResult first = parse(SourceFile("<1>", "LET a = 1\nTASK show\n  PRINT a\nEND TASK\n"), 0);
  REQUIRE(first.diagnostics.empty());
  CHECK(first.program.first_name_id == 0);
  CHECK(first.program.end_name_id == 3);  // a, show, a
  ParseResult second = parse(SourceFile("<2>", "LET b = 2\nPERFORM show\n"), first.program.end_name_id);
  REQUIRE(second.diagnostics.empty());
  CHECK(second.program.first_name_id == 3);
  CHECK(std::get<LetStatement>(second.program.statements.at(0).node).variable.id == 3);

  std::vector<Diagnostic> diagnostics;
  CheckResult checked_first = check_names(first.program, CellDefinitions{}, diagnostics);
  CheckContext context;
  context.variables = {"a"};
  context.tasks = {"show"};
  context.variable_slots = std::move(checked_first.variable_slots);
  context.task_slots = std::move(checked_first.task_slots);
  CheckResult checked_second =
      check_names(second.program, CellDefinitions{}, diagnostics, std::move(context));
  REQUIRE(diagnostics.empty());
  Bindings session;
  session.add(checked_first.bindings);
  session.add(checked_second.bindings);
  const auto& task = std::get<TaskStatement>(first.program.statements.at(1).node);
  const auto& print = std::get<PrintStatement>(task.body.at(0).node);
  const auto& read = std::get<VariableExpression>(std::get<Expression>(print.items.at(0)).node);
  CHECK(is(session[read.name], Binding::Kind::variable, 0));  // the first chunk's `a`
  CHECK(is(session[std::get<LetStatement>(second.program.statements.at(0).node).variable],
           Binding::Kind::variable,
           1));  // the second's `b`
  CHECK(is(session[std::get<PerformStatement>(second.program.statements.at(1).node).task],
           Binding::Kind::task, 0));
  // A name of neither table reads as none.
  Name stranger;
  stranger.id = 99;
  CHECK(session[stranger].kind == Binding::Kind::none);
}

}  // namespace slp
