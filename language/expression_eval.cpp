#include "language/expression_eval.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "language/evaluation_error.hpp"

namespace slp {

namespace {

double arithmetic(const BinaryExpression& b, double left, double right, const SourceRange& range) {
  switch (b.op) {
    case BinaryOperator::add:
      return left + right;
    case BinaryOperator::subtract:
      return left - right;
    case BinaryOperator::multiply:
      return left * right;
    case BinaryOperator::divide:
      if (right == 0.0) throw EvaluationError(b.operator_range, "division by zero");
      return left / right;
    default:
      break;
  }
  throw EvaluationError(range, fmt::format("`{}` makes a test, not a number", operator_spelling(b.op)));
}

double call(const CallExpression& c, const SourceRange& range, ExpressionContext& context) {
  const std::size_t want = (c.function == Function::min || c.function == Function::max) ? 2 : 1;
  const bool variadic = want == 2;
  if (c.arguments.size() < want || (!variadic && c.arguments.size() != want)) {
    throw EvaluationError(
        range, fmt::format("`{}` takes {}{} argument{}, not {}", function_name(c.function),
                           variadic ? "at least " : "", want, want == 1 ? "" : "s", c.arguments.size()));
  }
  const double first = evaluate_number(c.arguments[0], context);
  switch (c.function) {
    case Function::abs:
      return std::abs(first);
    case Function::sqrt:
      if (first < 0)
        throw EvaluationError(range, fmt::format("square root of the negative number {}", first));
      return std::sqrt(first);
    case Function::floor:
      return std::floor(first);
    case Function::round:
      return std::round(first);
    case Function::min:
    case Function::max: {
      double result = first;
      for (std::size_t i = 1; i < c.arguments.size(); ++i) {
        const double v = evaluate_number(c.arguments[i], context);
        result = c.function == Function::min ? std::min(result, v) : std::max(result, v);
      }
      return result;
    }
  }
  return first;
}

class ConstantContext final : public ExpressionContext {
 public:
  struct NotConstant {};
  double variable(const Name&) override { throw NotConstant{}; }
  double of(const OfExpression&, const SourceRange&) override { throw NotConstant{}; }
};

}  // namespace

bool is_test(const Expression& expression) {
  if (const auto* u = std::get_if<UnaryExpression>(&expression.node))
    return u->op == UnaryOperator::logical_not;
  if (const auto* b = std::get_if<BinaryExpression>(&expression.node)) {
    return b->op != BinaryOperator::add && b->op != BinaryOperator::subtract &&
           b->op != BinaryOperator::multiply && b->op != BinaryOperator::divide;
  }
  return false;
}

double evaluate_number(const Expression& expression, ExpressionContext& context) {
  const double value = std::visit(
      [&](const auto& node) -> double {
        using Node = std::decay_t<decltype(node)>;
        if constexpr (std::is_same_v<Node, NumberLiteral>) {
          return node.value;
        } else if constexpr (std::is_same_v<Node, VariableExpression>) {
          return context.variable(node.name);
        } else if constexpr (std::is_same_v<Node, UnaryExpression>) {
          if (node.op == UnaryOperator::logical_not) {
            throw EvaluationError(expression.range, "`NOT` makes a test, not a number");
          }
          const double operand = evaluate_number(*node.operand, context);
          return node.op == UnaryOperator::negate ? -operand : operand;
        } else if constexpr (std::is_same_v<Node, BinaryExpression>) {
          if (is_test(expression)) arithmetic(node, 0, 0, expression.range);  // throws the message
          const double left = evaluate_number(*node.left, context);
          return arithmetic(node, left, evaluate_number(*node.right, context), expression.range);
        } else if constexpr (std::is_same_v<Node, CallExpression>) {
          return call(node, expression.range, context);
        } else if constexpr (std::is_same_v<Node, OfExpression>) {
          return context.of(node, expression.range);
        } else {
          throw EvaluationError(expression.range, "a vector is not a number; a number is wanted here");
        }
      },
      expression.node);
  if (!std::isfinite(value)) throw EvaluationError(expression.range, "the result is not a finite number");
  return value;
}

bool evaluate_test(const Expression& expression, ExpressionContext& context) {
  if (const auto* u = std::get_if<UnaryExpression>(&expression.node)) {
    if (u->op == UnaryOperator::logical_not) return !evaluate_test(*u->operand, context);
  }
  const auto* b = std::get_if<BinaryExpression>(&expression.node);
  if (!b || !is_test(expression)) {
    throw EvaluationError(expression.range, "a number is not a test; compare it (`=`, `<>`, `<`, `>`, ...)");
  }
  switch (b->op) {
    case BinaryOperator::logical_and:
      return evaluate_test(*b->left, context) && evaluate_test(*b->right, context);
    case BinaryOperator::logical_or:
      return evaluate_test(*b->left, context) || evaluate_test(*b->right, context);
    default:
      break;
  }
  const double left = evaluate_number(*b->left, context);
  const double right = evaluate_number(*b->right, context);
  switch (b->op) {
    case BinaryOperator::equal:
      return left == right;
    case BinaryOperator::not_equal:
      return left != right;
    case BinaryOperator::less:
      return left < right;
    case BinaryOperator::less_equal:
      return left <= right;
    case BinaryOperator::greater:
      return left > right;
    case BinaryOperator::greater_equal:
      return left >= right;
    default:
      return false;
  }
}

Vector6 evaluate_vector(const Expression& expression, ExpressionContext& context) {
  const auto* v = std::get_if<VectorExpression>(&expression.node);
  if (!v) throw EvaluationError(expression.range, "expected a vector of six numbers `(x, y, z, o, a, t)`");
  if (v->components.size() != 6) {
    throw EvaluationError(
        expression.range,
        fmt::format("a vector has six components (x, y, z, o, a, t); this one has {}", v->components.size()));
  }
  Vector6 result;
  for (std::size_t i = 0; i < 6; ++i)
    result[static_cast<Eigen::Index>(i)] = evaluate_number(v->components[i], context);
  return result;
}

double for_rounds(double from, double to, double step) {
  // The 1e-9 makes `FOR i FROM 0 TO 0.3 STEP 0.1` run 4 times (0.3 / 0.1 is 2.9999999999999996).
  // A quotient that overflows is +inf (too many rounds) or -inf (none).
  const double n = std::floor((to - from) / step + 1e-9);
  return n < 0 ? 0.0 : n + 1;
}

std::string rounds_text(double rounds) {
  if (std::isinf(rounds)) return "infinitely many";
  return rounds < 1e15 ? fmt::format("{}", rounds) : fmt::format("{:.6g}", rounds);
}

SourceRange span_of(const Expression& first, const Expression& last) {
  return {first.range.file, first.range.begin, last.range.end};
}

std::optional<double> constant_number(const Expression& expression) {
  ConstantContext context;
  try {
    return evaluate_number(expression, context);
  } catch (const ConstantContext::NotConstant&) {
    return std::nullopt;
  } catch (const EvaluationError&) {
    return std::nullopt;
  }
}

std::string print_number(double value, int digits) {
  if (value == 0.0) value = 0.0;  // no `-0`
  return digits > 0 ? fmt::format("{:.{}g}", value, digits) : fmt::format("{}", value);
}

std::string print_formatted(double value, std::optional<long long> decimals, long long width, int digits) {
  std::string text;
  if (decimals) {
    text = fmt::format("{:.{}f}", value, *decimals);
    if (text.find_first_not_of("-0.") == std::string::npos && text.front() == '-') text.erase(0, 1);
  } else {
    text = print_number(value, digits);
  }
  if (static_cast<long long>(text.size()) < width)
    text.insert(0, static_cast<std::size_t>(width) - text.size(), ' ');
  return text;
}

}  // namespace slp
