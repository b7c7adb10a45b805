#pragma once
// Evaluating expressions and tests (language.md, *Expressions*).

#include <optional>
#include <string>

#include "grammar/ast.hpp"
#include "runtime/vector6.hpp"

namespace slp {

// What an expression can reach outside itself: variables and the cell.
class ExpressionContext {
 public:
  virtual ~ExpressionContext() = default;
  // The value of a LET/FOR variable or `cycle`; throws EvaluationError when it has none yet.
  virtual double variable(const Name& name) = 0;
  // `attribute OF sensor` (a fresh reading) or `component OF state` (the current estimate).
  virtual double of(const OfExpression& of, const SourceRange& range) = 0;
};

// The number an arithmetic expression yields. Throws EvaluationError for a test or a vector where
// a number is wanted, a division by zero, the square root of a negative number, or a result that
// is not finite.
double evaluate_number(const Expression& expression, ExpressionContext& context);

// The truth of a test (comparisons joined by AND, OR, NOT). Throws EvaluationError for a number
// where a test is wanted.
bool evaluate_test(const Expression& expression, ExpressionContext& context);

// Whether the expression is a test (a comparison, AND, OR or NOT at its top).
bool is_test(const Expression& expression);

// The six numbers of a vector expression; throws EvaluationError unless it has six components.
Vector6 evaluate_vector(const Expression& expression, ExpressionContext& context);

// The largest counts (language.md, *REPEAT*, *FOR*, *MOVE ... STRAIGHT*): a `REPEAT` count and the
// rounds of a `FOR`, and the steps of a straight move.
inline constexpr double max_loop_count = 1'000'000'000;
inline constexpr double max_straight_steps = 1'000'000;
// PRINT's `WITH n DECIMALS` and `WIDTH w` (language.md, *PRINT*).
inline constexpr double max_print_decimals = 17;
inline constexpr double max_print_width = 100;

// language.md, *PRINT*: a number as PRINT writes it. `digits` 0: the shortest form that reads back
// exactly (`42`, `0.5`, `-1e-06`), positional for the magnitudes people write (`100000`, not
// `1e+05`); else that many significant digits (the REPL's 6). Minus zero prints as `0`.
std::string print_number(double value, int digits);
// `value WITH decimals DECIMALS WIDTH width`: fixed-point with `decimals` (none: print_number's
// form), padded with blanks on the left to `width` characters; no `-0.00`.
std::string print_formatted(double value, std::optional<long long> decimals, long long width, int digits);

// language.md, *FOR*: the number of rounds, max(0, floor((to − from) / step + 1e-9) + 1), as a
// double: beyond max_loop_count (or infinite) when the loop would go round too often to count.
double for_rounds(double from, double to, double step);
// A number of rounds for a message: exact below 1e15, else to six digits (`1e+300`, not
// `9.999999999999999e+299`); `infinitely many`.
std::string rounds_text(double rounds);

// The range from the start of `first` to the end of `last` (a FOR's bounds and step).
SourceRange span_of(const Expression& first, const Expression& last);

// The value of an expression that needs no variable and no reading (`2 * 15`), if it is one and
// evaluates without error.
std::optional<double> constant_number(const Expression& expression);

}  // namespace slp
