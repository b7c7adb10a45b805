#pragma once
// The words of the syntax errors of programs, apart from the grammar (docs/style.md). A message is
// keyed by the rule that failed inside `must<>` (program_rules.hpp). In a message, `{prev}` stands
// for the token before the error as written and `{found}` for what stands there instead
// ("`TOO`", "the end of the line"). A keyword rule without a message of its own gets
// "expected `TO` after `{prev}`, found {found}".
//
// Included only by grammar/*.cpp and the grammar tests.

#include <cstddef>
#include <string>
#include <string_view>

#include "grammar/program_rules.hpp"

namespace slp::program_messages {

namespace r = program_rules;

template <typename Rule>
inline constexpr std::string_view expected = {};

// clang-format off
// Expressions
template <> inline constexpr std::string_view expected<r::object_name> = "expected a sensor's or a state's name after `OF`, found {found}";
template <> inline constexpr std::string_view expected<r::group_first> = "expected an expression after `(`, found {found}";
template <> inline constexpr std::string_view expected<r::group_next> = "expected an expression after `,`, found {found}";
template <> inline constexpr std::string_view expected<r::group_close> = "expected `,` or `)` after `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::call_first> = "expected the function's argument after `(`, found {found}";
template <> inline constexpr std::string_view expected<r::call_next> = "expected another argument after `,`, found {found}";
template <> inline constexpr std::string_view expected<r::call_close> = "expected `,` or `)` after the argument `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::negated_operand> = "expected an expression after `-`, found {found}";
template <> inline constexpr std::string_view expected<r::affirmed_operand> = "expected an expression after `+`, found {found}";
template <> inline constexpr std::string_view expected<r::multiply_operand> = "expected an expression after `*`, found {found}";
template <> inline constexpr std::string_view expected<r::divide_operand> = "expected an expression after `/`, found {found}";
template <> inline constexpr std::string_view expected<r::add_operand> = "expected an expression after `+`, found {found}";
template <> inline constexpr std::string_view expected<r::subtract_operand> = "expected an expression after `-`, found {found}";
template <> inline constexpr std::string_view expected<r::equal_operand> = "expected an expression after `=`, found {found}";
template <> inline constexpr std::string_view expected<r::not_equal_operand> = "expected an expression after `<>`, found {found}";
template <> inline constexpr std::string_view expected<r::less_operand> = "expected an expression after `<`, found {found}";
template <> inline constexpr std::string_view expected<r::less_equal_operand> = "expected an expression after `<=`, found {found}";
template <> inline constexpr std::string_view expected<r::greater_operand> = "expected an expression after `>`, found {found}";
template <> inline constexpr std::string_view expected<r::greater_equal_operand> = "expected an expression after `>=`, found {found}";
template <> inline constexpr std::string_view expected<r::not_operand> = "expected a test after `NOT`, found {found}";
template <> inline constexpr std::string_view expected<r::and_operand> = "expected a test after `AND`, found {found}";
template <> inline constexpr std::string_view expected<r::or_operand> = "expected a test after `OR`, found {found}";
template <> inline constexpr std::string_view expected<r::expression> = "expected an expression after `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::test> = "expected a test such as `x > 0` after `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::vector_first> = "expected the vector's first component after `(`, found {found}";
template <> inline constexpr std::string_view expected<r::vector_next> = "expected another component after `,`, found {found}";
template <> inline constexpr std::string_view expected<r::vector_close> = "expected `,` or `)` after the component `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::vector> = "expected a vector such as `(0, 0, 50, 0, 0, 0)` after `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::string_escaped> = "expected `\"` or `\\` after a backslash in a string, found {found}";
template <> inline constexpr std::string_view expected<r::string_close> = "expected `\"` to close the string before {found}";
template <> inline constexpr std::string_view expected<r::expression_end> = "expected the end of the expression after `{prev}`, found {found}";

// Names
template <> inline constexpr std::string_view expected<r::actuator_name> = "expected an actuator's name after `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::state_name> = "expected a state's name after `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::sensor_name> = "expected a sensor's name after `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::attribute_name> = "expected an attribute's name after `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::index_name> = "expected the offset state's name after `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::variable_name> = "expected a variable's name after `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::let_variable> = "expected a variable's name after `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::for_variable> = "expected a variable's name after `FOR`, found {found}";
template <> inline constexpr std::string_view expected<r::task_name> = "expected a task's name after `{prev}`, found {found}";

// Statements
template <> inline constexpr std::string_view expected<r::statement> = "expected a statement, found {found}";
template <> inline constexpr std::string_view expected<r::end_of_statement> = "expected the end of the statement after `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::use_kind> = "expected `TASK`, `STATES` or `POSITIONS` after `USE`, found {found}";
template <> inline constexpr std::string_view expected<r::use_path> = "expected the file's path in quotes after `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::move_form> = "expected `TO`, `ACHIEVING`, `BY` or `STRAIGHT` after the actuator name `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::condition_in> = "expected `IN` after the condition's value `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::first_condition> = "expected a condition such as `30 IN angle OF force` after `ACHIEVING`, found {found}";
template <> inline constexpr std::string_view expected<r::next_condition> = "expected another condition after `AND`, found {found}";
template <> inline constexpr std::string_view expected<r::end_after_conditions> = "expected `AND` and another condition, or the end of the statement, after the sensor `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::end_after_target> = "expected `ACHIEVING`, `UNTIL`, `INDEXED BY` or the end of the statement after the state `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::end_after_index> = "expected `ACHIEVING`, `UNTIL` or the end of the statement after the offset state `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::end_after_straight> = "expected `IN`, `ACHIEVING`, `UNTIL` or the end of the statement after the state `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::end_after_steps> = "expected `ACHIEVING`, `UNTIL` or the end of the statement after `STEPS`, found {found}";
template <> inline constexpr std::string_view expected<r::end_after_by> = "expected `UNTIL` or the end of the statement after the vector, found {found}";
template <> inline constexpr std::string_view expected<r::confidence_value> = "expected a confidence in percent such as `99` after `WITH`, found {found}";
template <> inline constexpr std::string_view expected<r::confidence_percent> = "expected `%` after the confidence `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::confidence_word> = "expected `CONFIDENCE` after `%`, found {found}";
template <> inline constexpr std::string_view expected<r::until_test> = "expected a test such as `zerror OF ircc > 5` after `UNTIL`, found {found}";
template <> inline constexpr std::string_view expected<r::end_after_until> = "expected the end of the statement after the test, found {found}";
template <> inline constexpr std::string_view expected<r::try_line_end> = "expected the end of the line after `TRY`: its body begins on the next line, found {found}";
template <> inline constexpr std::string_view expected<r::fault_kind_first> = "expected a fault kind (`SERVO`, `READING`, `CONFLICT`, `DEVICE`, `GUARD`, `SAFETY`, `SEARCH`, `TIMEOUT` or `ANY`) after `ON`, found {found}";
template <> inline constexpr std::string_view expected<r::fault_kind_next> = "expected another fault kind after `,`, found {found}";
template <> inline constexpr std::string_view expected<r::on_line_end> = "expected `,` and another fault kind, or the end of the line, after `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::print_decimals_count> = "expected the number of decimals after `WITH`, found {found}";
template <> inline constexpr std::string_view expected<r::print_decimals_word> = "expected `DECIMALS` after the number of decimals `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::print_width_count> = "expected the width in characters after `WIDTH`, found {found}";
template <> inline constexpr std::string_view expected<r::argument_first> = "expected the task's first argument after `(`, found {found}";
template <> inline constexpr std::string_view expected<r::argument_next> = "expected another argument after `,`, found {found}";
template <> inline constexpr std::string_view expected<r::arguments_close> = "expected `,` or `)` after the argument `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::parameter_first> = "expected a parameter's name after `(`, found {found}";
template <> inline constexpr std::string_view expected<r::parameter_next> = "expected another parameter's name after `,`, found {found}";
template <> inline constexpr std::string_view expected<r::parameters_close> = "expected `,` or `)` after the parameter `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::retry_count> = "expected the number of retries after `MOST`, found {found}";
template <> inline constexpr std::string_view expected<r::indexed_by> = "expected `BY` after `INDEXED`, found {found}";
template <> inline constexpr std::string_view expected<r::straight_to> = "expected `TO` after `STRAIGHT`, found {found}";
template <> inline constexpr std::string_view expected<r::steps_keyword> = "expected `STEPS` after the number of steps `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::feed_forward_and> = "expected `AND` and the set-point after the sensor `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::feed_forward_to> = "expected `,` and another attribute, or `TO` and a state, after the set-point `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::feed_forward_next> = "expected another attribute of the sensor after `,` (`yerror OF ircc AND 0`), found {found}";
template <> inline constexpr std::string_view expected<r::set_what> = "expected `SPEED`, `ACCELERATION` or an output (`valve OF gripper`) after `SET`, found {found}";
template <> inline constexpr std::string_view expected<r::io_device_name> = "expected the name of a device after `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::channel_name> = "expected the name of an input or output after `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::output_to> = "expected `TO ON` or `TO OFF` after `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::io_level> = "expected `ON` or `OFF` after `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::wait_within> = "expected `WITHIN` and a time limit in seconds after `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::speed_to> = "expected `TO` and a percentage after the actuator name `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::let_equals> = "expected `=` after the variable `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::print_item> = "expected a string or an expression after `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::abort_message> = "expected the message in quotes after `ABORT`, found {found}";
template <> inline constexpr std::string_view expected<r::wait_seconds> = "expected `SECONDS` after the time `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::simulate_what> = "expected `MEASUREMENT NOISE`, `SYSTEM NOISE`, `ACTUATOR NOISE`, `OFFSET`, `FAILURE`, `RECOVERY`, `CONTACT` or `INPUT` after `SIMULATE`, found {found}";
template <> inline constexpr std::string_view expected<r::end_after_vector> = "expected the end of the statement after the vector, found {found}";
template <> inline constexpr std::string_view expected<r::end_after_system_noise> = "expected `WITH MEAN` or the end of the statement after the vector, found {found}";
template <> inline constexpr std::string_view expected<r::then_keyword> = "expected `THEN` after the test `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::times_keyword> = "expected `TIMES` after the count `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::for_to> = "expected `TO` after the first value `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::end_what> = "expected `INDEXING`, `IF`, `REPEAT`, `FOR`, `WHILE`, `TASK`, `TRY` or `SAFETY` after `END`, found {found}";
template <> inline constexpr std::string_view expected<r::search_around> = "expected `AROUND` and a state after the actuator name `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::search_in> = "expected `IN SPIRAL` or `IN RASTER` after the state `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::search_pattern> = "expected a search pattern, `SPIRAL` or `RASTER`, after `IN`, found {found}";
template <> inline constexpr std::string_view expected<r::search_within> = "expected `WITHIN` and the search's bound in mm (or `REMEMBERING`) after `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::search_bound> = "expected the search's bound in mm after `WITHIN`, found {found}";
template <> inline constexpr std::string_view expected<r::search_step_word> = "expected `STEP` and the distance between the search's points after `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::search_step> = "expected the distance between the search's points in mm after `STEP`, found {found}";
template <> inline constexpr std::string_view expected<r::search_for> = "expected `FOR` and the attributes that must read in range after `{prev}`, found {found}";
template <> inline constexpr std::string_view expected<r::searched_first> = "expected an attribute such as `xerror OF ircc` after `FOR`, found {found}";
template <> inline constexpr std::string_view expected<r::searched_next> = "expected another attribute such as `yerror OF ircc` after `,`, found {found}";
template <> inline constexpr std::string_view expected<r::end_after_search> = "expected `,` and another attribute, `UNTIL` or the end of the statement after `{prev}`, found {found}";
// clang-format on

// The message for a failed `must<Rule>`, with `{prev}` and `{found}` still to be filled in.
template <typename Rule>
constexpr std::string_view message_for() {
  if constexpr (!expected<Rule>.empty()) {
    return expected<Rule>;
  } else {
    static_assert(
        requires { Rule::spelling; }, "a rule inside must<> needs a message in program_messages.hpp");
    return {};
  }
}

// `message` with its placeholders filled from the text around byte `offset` of `text`.
// A keyword rule passes its spelling and an empty message.
std::string fill(std::string_view message, std::string_view keyword, std::string_view text,
                 std::size_t offset);

// Where the token at `offset` ends (past blanks first): the range a diagnostic points at.
// The end is `begin` itself at a line break or the end of the text.
struct TokenSpan {
  std::size_t begin = 0;
  std::size_t end = 0;
};
TokenSpan token_at(std::string_view text, std::size_t offset);

// "`TOO`", "a string", "the end of the line", "the end of the file": the token at `offset`.
std::string describe_found(std::string_view text, std::size_t offset);
// The token before `offset` as written, across blanks, line breaks and comments; empty at the start.
std::string_view previous_token(std::string_view text, std::size_t offset);

// What the parser says when it stops at a character outside ASCII, at byte `at` (language.md,
// *Names*): a letter in or as a name ("names are ASCII letters, ..."), a dash, a typographic quote,
// `×`, `≤`, a no-break space and the like for their ASCII spelling, any other character as not
// allowed outside strings and comments. The range is the whole word for a name, else the
// character. An empty message for a byte of no UTF-8 sequence and for a character messages show
// escaped (those keep the parser's own message, which quotes them as `\xHH`).
struct NotAscii {
  std::size_t begin = 0;
  std::size_t end = 0;
  std::string message;
};
NotAscii describe_not_ascii(std::string_view text, std::size_t at);

// The statement keyword nearest to `word` (e.g. `MOVE` for `MOVEE`), or empty when none is close.
std::string_view nearest_statement_keyword(std::string_view word);
// The keyword an `expected<Rule>` message names in front of its context that is nearest to `word`
// (`ACHIEVING` for `ACHEIVING` in "expected `ACHIEVING`, `UNTIL` ... after the state ..."), or empty
// when none is close, when `word` is one of them, or when the message names none. A keyword is a
// quoted upper-case word or two (`INDEXED BY`); what stands after " after " is the context, not
// what was expected.
std::string_view nearest_expected_keyword(std::string_view message, std::string_view word);

}  // namespace slp::program_messages
