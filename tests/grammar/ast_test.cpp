#include "grammar/ast.hpp"

#include <catch2/catch.hpp>

namespace slp {

namespace {

Name name(std::string key) { return Name{key, key, {}, {}}; }

Expression number(double value) { return Expression{{}, NumberLiteral{value}}; }

Expression variable(std::string key) { return Expression{{}, VariableExpression{name(std::move(key))}}; }

Expression binary(BinaryOperator op, Expression left, Expression right) {
  return Expression{{},
                    BinaryExpression{op,
                                     std::make_unique<Expression>(std::move(left)),
                                     std::make_unique<Expression>(std::move(right)),
                                     {}}};
}

}  // namespace

TEST_CASE("function names round-trip through their keys", "[ast]") {
  for (const Function f :
       {Function::abs, Function::sqrt, Function::min, Function::max, Function::floor, Function::round}) {
    CHECK(function_from_key(function_name(f)) == f);
  }
  CHECK_FALSE(function_from_key("ABS").has_value());  // keys are lower case
  CHECK_FALSE(function_from_key("log").has_value());
}

TEST_CASE("operators are spelled as in a program", "[ast]") {
  CHECK(operator_spelling(BinaryOperator::not_equal) == "<>");
  CHECK(operator_spelling(BinaryOperator::less_equal) == "<=");
  CHECK(operator_spelling(BinaryOperator::logical_and) == "AND");
}

TEST_CASE("an expression dumps as a prefix form with keys and shortest numbers", "[ast]") {
  Expression sum = binary(
      BinaryOperator::add, variable("a"),
      binary(BinaryOperator::multiply, number(0.5), Expression{{}, OfExpression{name("x"), name("start")}}));
  CHECK(dump(sum) == "(+ a (* 0.5 (of x start)))");
  CHECK(dump(binary(BinaryOperator::logical_or, number(1), number(-1e-6))) == "(or 1 -1e-06)");
}

TEST_CASE("a move dumps every part that is present", "[ast]") {
  MoveStatement move;
  move.actuator = name("puma");
  move.target = name("start");
  move.conditions.push_back(Condition{number(30), name("angle"), name("force"), {}});
  Block block;
  block.push_back(Statement{{}, std::move(move)});
  block.push_back(Statement{{}, HaltStatement{name("puma")}});
  CHECK(dump(block) == "(move puma :to start :achieving (in 30 angle force))\n(halt puma)");
}

TEST_CASE("statement nodes are movable values", "[ast]") {
  IfStatement if_statement;
  if_statement.branches.push_back(IfBranch{variable("ok"), {}});
  if_statement.branches.front().body.push_back(Statement{{}, PerformStatement{name("pick"), {}}});
  Statement original{{}, std::move(if_statement)};
  const Statement moved = std::move(original);
  CHECK(dump(moved) == "(if ok ((perform pick)))");
}

}  // namespace slp
