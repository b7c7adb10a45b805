#include "grammar/parse.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <type_traits>

#include <fmt/format.h>
#include <tao/pegtl.hpp>

#include "grammar/program_builder.hpp"
#include "grammar/program_messages.hpp"
#include "grammar/program_rules.hpp"

namespace slp {

namespace {

namespace pegtl = tao::pegtl;
namespace r = program_rules;

// Thrown when blocks nest deeper than max_block_depth: the structure of the rest of the file is
// unknowable, so parsing stops there with one error.
struct nesting_too_deep {};

// --- Helpers for the actions ----------------------------------------------------------------------

template <typename ActionInput>
std::size_t begin_of(const ActionInput& in, const ProgramBuilder& b) {
  return b.offset(in.begin());
}

// Where the matched text ends, without the blanks the last token ate.
template <typename ActionInput>
std::size_t end_of(const ActionInput& in, const ProgramBuilder& b) {
  return b.trim_back(b.offset(in.end()));
}

SourceRange span(const SourceRange& first, const SourceRange& last) {
  return {first.file, first.begin, last.end};
}

Expression make_binary(BinaryOperator op, Expression left, Expression right, SourceRange operator_range) {
  SourceRange range = span(left.range, right.range);
  return Expression{std::move(range), BinaryExpression{op, std::make_unique<Expression>(std::move(left)),
                                                       std::make_unique<Expression>(std::move(right)),
                                                       std::move(operator_range)}};
}

template <typename T>
std::vector<T> take_since(std::vector<T>& stack, std::size_t mark) {
  std::vector<T> items(std::make_move_iterator(stack.begin() + static_cast<std::ptrdiff_t>(mark)),
                       std::make_move_iterator(stack.end()));
  stack.erase(stack.begin() + static_cast<std::ptrdiff_t>(mark), stack.end());
  return items;
}

// --- Actions: build the AST bottom-up (STYLE.md: built first, evaluated afterwards) --------------

template <typename Rule>
struct action : pegtl::nothing<Rule> {};

template <>
struct action<r::name_token> {
  template <typename ActionInput>
  static void apply(const ActionInput& in, ProgramBuilder& b) {
    b.names.push_back(b.make_name(b.offset(in.begin()), b.offset(in.end())));
  }
};

template <>
struct action<r::number> {
  template <typename ActionInput>
  static void apply(const ActionInput& in, ProgramBuilder& b) {
    double value = 0.0;
    const auto [end, error] = std::from_chars(in.begin(), in.end(), value);
    if (error != std::errc() || end != in.end()) {
      b.report(begin_of(in, b), b.offset(in.end()),
               fmt::format("the number `{}` is out of range", in.string_view()));
      throw r::syntax_error{};
    }
    b.expressions.push_back(Expression{b.range(begin_of(in, b), b.offset(in.end())), NumberLiteral{value}});
  }
};

template <>
struct action<r::string_literal> {
  template <typename ActionInput>
  static void apply(const ActionInput& in, ProgramBuilder& b) {
    const std::string_view quoted = in.string_view();
    StringLiteral literal{{}, b.range(begin_of(in, b), b.offset(in.end()))};
    literal.value.reserve(quoted.size() - 2);
    for (std::size_t i = 1; i + 1 < quoted.size(); ++i) {
      if (quoted[i] == '\\') ++i;  // language.md: `\"` and `\\` are the only escapes
      literal.value += quoted[i];
    }
    b.strings.push_back(std::move(literal));
  }
};

template <>
struct action<r::open_paren> {
  static void apply0(ProgramBuilder& b) { b.marks.push_back(b.expressions.size()); }
};

template <>
struct action<r::parenthesised> {
  template <typename ActionInput>
  static void apply(const ActionInput& in, ProgramBuilder& b) {
    const std::size_t mark = b.marks.back();
    b.marks.pop_back();
    SourceRange range = b.range(begin_of(in, b), end_of(in, b));
    if (b.expressions.size() - mark == 1) {
      b.expressions.back().range = std::move(range);  // `(e)` groups; the range keeps the parentheses
      return;
    }
    VectorExpression vector{take_since(b.expressions, mark)};
    b.expressions.push_back(Expression{std::move(range), std::move(vector)});
  }
};

template <>
struct action<r::vector_literal> {
  template <typename ActionInput>
  static void apply(const ActionInput& in, ProgramBuilder& b) {
    const std::size_t mark = b.marks.back();
    b.marks.pop_back();
    VectorExpression vector{take_since(b.expressions, mark)};
    b.expressions.push_back(Expression{b.range(begin_of(in, b), end_of(in, b)), std::move(vector)});
  }
};

template <>
struct action<r::call_suffix> {
  template <typename ActionInput>
  static void apply(const ActionInput& in, ProgramBuilder& b) {
    const std::size_t mark = b.marks.back();
    b.marks.pop_back();
    std::vector<Expression> arguments = take_since(b.expressions, mark);
    Name name = b.pop_name();
    const std::optional<Function> function = function_from_key(name.key);
    if (!function) {
      b.report_at(
          name.range,
          fmt::format("`{}` is not a function; the functions are `abs`, `sqrt`, `min`, `max`, `floor` and "
                      "`round`",
                      name.spelling));
      throw r::syntax_error{};
    }
    const bool takes_several = *function == Function::min || *function == Function::max;
    if (takes_several ? arguments.size() < 2 : arguments.size() != 1) {
      b.report_at(name.range,
                  fmt::format("`{}` takes {}, not {}", name.spelling,
                              takes_several ? "two or more arguments" : "one argument", arguments.size()));
      throw r::syntax_error{};
    }
    SourceRange range{name.range.file, name.range.begin, b.position(end_of(in, b))};
    b.expressions.push_back(
        Expression{std::move(range), CallExpression{*function, std::move(name), std::move(arguments)}});
  }
};

template <>
struct action<r::of_suffix> {
  static void apply0(ProgramBuilder& b) {
    Name object = b.pop_name();
    Name attribute = b.pop_name();
    SourceRange range = span(attribute.range, object.range);
    b.expressions.push_back(
        Expression{std::move(range), OfExpression{std::move(attribute), std::move(object)}});
  }
};

template <>
struct action<r::variable_suffix> {
  // A keyword is not a variable (language.md), so `IF THEN` reads as a missing test.
  static bool apply0(ProgramBuilder& b) {
    if (is_keyword(b.names.back().key)) {
      b.names.pop_back();
      return false;
    }
    Name name = b.pop_name();
    SourceRange range = name.range;
    b.expressions.push_back(Expression{std::move(range), VariableExpression{std::move(name)}});
    return true;
  }
};

template <UnaryOperator Op>
struct unary_action {
  template <typename ActionInput>
  static void apply(const ActionInput& in, ProgramBuilder& b) {
    Expression operand = b.pop_expression();
    SourceRange range{operand.range.file, b.position(begin_of(in, b)), operand.range.end};
    if (auto* literal = std::get_if<NumberLiteral>(&operand.node);
        literal && Op != UnaryOperator::logical_not) {
      // `-5.0` and `+4` are numbers (language.md, *Numbers*).
      if (Op == UnaryOperator::negate) literal->value = -literal->value;
      operand.range = std::move(range);
      b.expressions.push_back(std::move(operand));
      return;
    }
    b.expressions.push_back(
        Expression{std::move(range), UnaryExpression{Op, std::make_unique<Expression>(std::move(operand))}});
  }
};

template <>
struct action<r::negation> : unary_action<UnaryOperator::negate> {};
template <>
struct action<r::affirmation> : unary_action<UnaryOperator::plus> {};
template <>
struct action<r::negated_test> : unary_action<UnaryOperator::logical_not> {};

template <BinaryOperator Op, std::size_t OperatorLength>
struct binary_action {
  template <typename ActionInput>
  static void apply(const ActionInput& in, ProgramBuilder& b) {
    Expression right = b.pop_expression();
    Expression left = b.pop_expression();
    const std::size_t at = begin_of(in, b);
    b.expressions.push_back(
        make_binary(Op, std::move(left), std::move(right), b.range(at, at + OperatorLength)));
  }
};

// clang-format off
template <> struct action<r::multiply_tail> : binary_action<BinaryOperator::multiply, 1> {};
template <> struct action<r::divide_tail> : binary_action<BinaryOperator::divide, 1> {};
template <> struct action<r::add_tail> : binary_action<BinaryOperator::add, 1> {};
template <> struct action<r::subtract_tail> : binary_action<BinaryOperator::subtract, 1> {};
template <> struct action<r::equal_tail> : binary_action<BinaryOperator::equal, 1> {};
template <> struct action<r::not_equal_tail> : binary_action<BinaryOperator::not_equal, 2> {};
template <> struct action<r::less_tail> : binary_action<BinaryOperator::less, 1> {};
template <> struct action<r::less_equal_tail> : binary_action<BinaryOperator::less_equal, 2> {};
template <> struct action<r::greater_tail> : binary_action<BinaryOperator::greater, 1> {};
template <> struct action<r::greater_equal_tail> : binary_action<BinaryOperator::greater_equal, 2> {};
template <> struct action<r::and_tail> : binary_action<BinaryOperator::logical_and, 3> {};
template <> struct action<r::or_tail> : binary_action<BinaryOperator::logical_or, 2> {};
// clang-format on

template <typename Rule>
struct keyword_name_check {
  static void apply0(ProgramBuilder& b) {
    const Name& name = b.names.back();
    if (!is_keyword(name.key)) return;
    b.report_at(name.range, fmt::format("`{}` is a keyword and cannot name {}", name.spelling, Rule::what));
    throw r::syntax_error{};
  }
};

struct variable_check {
  static constexpr std::string_view what = "a variable";
};
struct task_check {
  static constexpr std::string_view what = "a task";
};

template <>
struct action<r::variable_is_not_keyword> : keyword_name_check<variable_check> {};
template <>
struct action<r::task_is_not_keyword> : keyword_name_check<task_check> {};

template <>
struct action<r::condition> {
  static void apply0(ProgramBuilder& b) {
    Name sensor = b.pop_name();
    Name attribute = b.pop_name();
    Expression value = b.pop_expression();
    SourceRange range = span(value.range, sensor.range);
    b.conditions.push_back(
        Condition{std::move(value), std::move(attribute), std::move(sensor), std::move(range)});
  }
};

template <>
struct action<r::statement_end> {
  template <typename ActionInput>
  static void apply(const ActionInput& in, ProgramBuilder& b) {
    b.statement_end = b.trim_back(b.offset(in.begin()));
  }
};

template <ProgramBuilder::Flag F>
struct flag_action {
  static void apply0(ProgramBuilder& b) { b.frame().flags |= F; }
};

// clang-format off
template <> struct action<r::indexed> : flag_action<ProgramBuilder::indexed> {};
template <> struct action<r::steps> : flag_action<ProgramBuilder::steps> {};
template <> struct action<r::move_straight> : flag_action<ProgramBuilder::straight> {};
template <> struct action<r::move_by> : flag_action<ProgramBuilder::moved_by> {};
template <> struct action<r::use_states_kind> : flag_action<ProgramBuilder::use_states> {};
template <> struct action<r::use_positions_kind> : flag_action<ProgramBuilder::use_positions> {};
template <> struct action<r::skip_header> : flag_action<ProgramBuilder::broken> {};
// clang-format on

// The names, expressions, ... a statement has pushed, in order.
struct Pieces {
  ProgramBuilder& b;
  ProgramBuilder::Frame frame;
  std::size_t next_name;
  std::size_t next_expression;

  explicit Pieces(ProgramBuilder& builder)
      : b(builder), frame(builder.frame()), next_name(frame.names), next_expression(frame.expressions) {}
  Name name() { return std::move(b.names[next_name++]); }
  Expression expression() { return std::move(b.expressions[next_expression++]); }
  std::size_t expression_count() const { return b.expressions.size() - frame.expressions; }
  std::size_t name_count() const { return b.names.size() - frame.names; }
  bool has(unsigned flag) const { return (frame.flags & flag) != 0; }
  // Drops what was taken; the statement's frame is then closed by the control.
  void done() {
    b.names.erase(b.names.begin() + static_cast<std::ptrdiff_t>(frame.names), b.names.end());
    b.expressions.erase(b.expressions.begin() + static_cast<std::ptrdiff_t>(frame.expressions),
                        b.expressions.end());
  }
};

template <typename Build>
struct statement_action {
  static void apply0(ProgramBuilder& b) {
    Pieces pieces(b);
    auto node = Build::build(pieces);
    pieces.done();
    b.finish(std::move(node));
  }
};

struct build_use {
  static UseStatement build(Pieces& p) {
    const UseKind kind = p.has(ProgramBuilder::use_states)      ? UseKind::states
                         : p.has(ProgramBuilder::use_positions) ? UseKind::positions
                                                                : UseKind::task;
    return {kind, p.b.pop_string()};
  }
};

struct build_teach {
  static TeachStatement build(Pieces& p) {
    Name state = p.name();
    return {std::move(state), p.expression()};
  }
};

struct build_define {
  static DefineStatement build(Pieces& p) {
    Name state = p.name();
    return {std::move(state), p.name()};
  }
};

struct build_move {
  static MoveStatement build(Pieces& p) {
    MoveStatement move;
    move.actuator = p.name();
    move.straight = p.has(ProgramBuilder::straight);
    if (p.name_count() >= 2) move.target = p.name();
    if (p.has(ProgramBuilder::indexed)) move.indexed_by = p.name();
    if (p.has(ProgramBuilder::steps)) move.steps = std::make_unique<Expression>(p.expression());
    if (p.has(ProgramBuilder::moved_by)) move.by = std::make_unique<Expression>(p.expression());
    move.conditions = take_since(p.b.conditions, p.frame.conditions);
    return move;
  }
};

struct build_end_indexing {
  static EndIndexingStatement build(Pieces& p) { return {p.name()}; }
};

struct build_feed_forward {
  static FeedForwardStatement build(Pieces& p) {
    Name attribute = p.name();
    Name sensor = p.name();
    Name state = p.name();
    return {std::move(attribute), std::move(sensor), p.expression(), std::move(state)};
  }
};

struct build_shift {
  static ShiftStatement build(Pieces& p) {
    Name state = p.name();
    return {std::move(state), p.expression()};
  }
};

struct build_index {
  static IndexStatement build(Pieces& p) {
    Name state = p.name();
    return {std::move(state), p.name()};
  }
};

template <typename Node>
struct build_actuator_and_value {
  static Node build(Pieces& p) {
    Name actuator = p.name();
    return {std::move(actuator), p.expression()};
  }
};

template <typename Node>
struct build_one_name {
  static Node build(Pieces& p) { return {p.name()}; }
};

struct build_let {
  static LetStatement build(Pieces& p) {
    Name variable = p.name();
    return {std::move(variable), p.expression()};
  }
};

struct build_print {
  static PrintStatement build(Pieces& p) { return {take_since(p.b.print_items, p.frame.print_items)}; }
};

struct build_abort {
  static AbortStatement build(Pieces& p) { return {p.b.pop_string()}; }
};

struct build_wait {
  static WaitStatement build(Pieces& p) { return {p.expression()}; }
};

template <typename Node>
struct build_name_and_vector {
  static Node build(Pieces& p) {
    Name name = p.name();
    return {std::move(name), p.expression()};
  }
};

struct build_system_noise {
  static SimulateSystemNoiseStatement build(Pieces& p) {
    SimulateSystemNoiseStatement s{p.name(), p.expression(), nullptr};
    if (p.expression_count() == 2) s.mean = std::make_unique<Expression>(p.expression());
    return s;
  }
};

// clang-format off
template <> struct action<r::use_statement> : statement_action<build_use> {};
template <> struct action<r::teach_statement> : statement_action<build_teach> {};
template <> struct action<r::define_statement> : statement_action<build_define> {};
template <> struct action<r::move_statement> : statement_action<build_move> {};
template <> struct action<r::end_indexing_statement> : statement_action<build_end_indexing> {};
template <> struct action<r::feed_forward_statement> : statement_action<build_feed_forward> {};
template <> struct action<r::shift_statement> : statement_action<build_shift> {};
template <> struct action<r::index_statement> : statement_action<build_index> {};
template <> struct action<r::set_speed> : statement_action<build_actuator_and_value<SetSpeedStatement>> {};
template <> struct action<r::set_acceleration> : statement_action<build_actuator_and_value<SetAccelerationStatement>> {};
template <> struct action<r::initialize_statement> : statement_action<build_one_name<InitializeStatement>> {};
template <> struct action<r::halt_statement> : statement_action<build_one_name<HaltStatement>> {};
template <> struct action<r::emergency_statement> : statement_action<build_one_name<EmergencyStopStatement>> {};
template <> struct action<r::let_statement> : statement_action<build_let> {};
template <> struct action<r::print_statement> : statement_action<build_print> {};
template <> struct action<r::perform_statement> : statement_action<build_one_name<PerformStatement>> {};
template <> struct action<r::abort_statement> : statement_action<build_abort> {};
template <> struct action<r::wait_statement> : statement_action<build_wait> {};
template <> struct action<r::simulate_measurement> : statement_action<build_name_and_vector<SimulateMeasurementNoiseStatement>> {};
template <> struct action<r::simulate_system> : statement_action<build_system_noise> {};
template <> struct action<r::simulate_actuator> : statement_action<build_name_and_vector<SimulateActuatorNoiseStatement>> {};
template <> struct action<r::simulate_offset> : statement_action<build_name_and_vector<SimulateOffsetStatement>> {};
template <> struct action<r::simulate_failure> : statement_action<build_one_name<SimulateFailureStatement>> {};
template <> struct action<r::simulate_recovery> : statement_action<build_one_name<SimulateRecoveryStatement>> {};
// clang-format on

template <>
struct action<r::print_string> {
  static void apply0(ProgramBuilder& b) { b.print_items.emplace_back(b.pop_string()); }
};

template <>
struct action<r::print_expression> {
  static void apply0(ProgramBuilder& b) { b.print_items.emplace_back(b.pop_expression()); }
};

// Block statements: the header's pieces, then one finished body per branch.
template <typename Build>
struct block_statement_action {
  static void apply0(ProgramBuilder& b) {
    if (b.frame().flags & ProgramBuilder::broken)
      return;  // the header's error is reported; the control drops the rest
    Pieces pieces(b);
    std::vector<Block> bodies = take_since(b.done_blocks, pieces.frame.done_blocks);
    auto node = Build::build(pieces, bodies);
    pieces.done();
    b.finish(std::move(node));
  }
};

struct build_if {
  static IfStatement build(Pieces& p, std::vector<Block>& bodies) {
    IfStatement s;
    const std::size_t tests = p.expression_count();
    for (std::size_t i = 0; i < tests; ++i)
      s.branches.push_back(IfBranch{p.expression(), std::move(bodies[i])});
    if (bodies.size() > tests) s.else_body = std::move(bodies.back());
    return s;
  }
};

struct build_repeat {
  static RepeatStatement build(Pieces& p, std::vector<Block>& bodies) {
    return {p.expression(), std::move(bodies.front())};
  }
};

struct build_for {
  static ForStatement build(Pieces& p, std::vector<Block>& bodies) {
    ForStatement s;
    s.variable = p.name();
    s.from = p.expression();
    s.to = p.expression();
    if (p.expression_count() == 3) s.step = std::make_unique<Expression>(p.expression());
    s.body = std::move(bodies.front());
    return s;
  }
};

struct build_while {
  static WhileStatement build(Pieces& p, std::vector<Block>& bodies) {
    return {p.expression(), std::move(bodies.front())};
  }
};

struct build_task {
  static TaskStatement build(Pieces& p, std::vector<Block>& bodies) {
    return {p.name(), std::move(bodies.front())};
  }
};

// clang-format off
template <> struct action<r::if_statement> : block_statement_action<build_if> {};
template <> struct action<r::repeat_statement> : block_statement_action<build_repeat> {};
template <> struct action<r::for_statement> : block_statement_action<build_for> {};
template <> struct action<r::while_statement> : block_statement_action<build_while> {};
// clang-format on

template <>
struct action<r::task_statement> {
  template <typename ActionInput>
  static void apply(const ActionInput& in, ProgramBuilder& b) {
    if (b.inside_block()) {
      const std::size_t at = begin_of(in, b);
      b.report(at, at + 4, "a `TASK` can only be defined at the top level of a program, not inside a block");
    }
    block_statement_action<build_task>::apply0(b);
  }
};

template <typename Closer>
struct action<r::missing<Closer>> {
  template <typename ActionInput>
  static void apply(const ActionInput& in, ProgramBuilder& b) {
    const SourceRange opener = b.range(b.frame().begin, b.frame().begin);
    const program_messages::TokenSpan found = program_messages::token_at(b.text(), b.offset(in.begin()));
    if (found.begin == b.text().size()) b.block_open_at_end = true;
    b.report(found.begin, found.end,
             fmt::format("`{}` at {}:{} has no `END {}`", Closer::opener, opener.begin.line,
                         opener.begin.column, Closer::opener));
  }
};

template <typename Keyword>
struct action<r::stray_end<Keyword>> {
  template <typename ActionInput>
  static void apply(const ActionInput& in, ProgramBuilder& b) {
    b.report(b.frame().begin, end_of(in, b),
             fmt::format("`END {}` without a matching `{}`", Keyword::spelling, Keyword::spelling));
    throw r::syntax_error{};
  }
};

template <>
struct action<r::stray_else> {
  template <typename ActionInput>
  static void apply(const ActionInput& in, ProgramBuilder& b) {
    b.report(begin_of(in, b), end_of(in, b), "`ELSE` without a matching `IF`");
    throw r::syntax_error{};
  }
};

// --- Control: messages, statement frames, nesting limits ------------------------------------------

// The rules entered right after `(`, `,` in parentheses, unary `-` `+` and NOT: each is one level of
// nesting (counting the operators themselves would count every attempt to read one).
template <typename Rule>
inline constexpr bool nests_expressions =
    std::is_same_v<Rule, r::group_first> || std::is_same_v<Rule, r::group_next> ||
    std::is_same_v<Rule, r::call_first> || std::is_same_v<Rule, r::call_next> ||
    std::is_same_v<Rule, r::negated_operand> || std::is_same_v<Rule, r::affirmed_operand> ||
    std::is_same_v<Rule, r::not_operand>;

struct depth_guard {
  int& depth;
  ~depth_guard() { --depth; }
};

template <typename Rule>
struct control : pegtl::normal<Rule> {
  template <typename ParseInput>
  [[noreturn]] static void raise(const ParseInput& in, ProgramBuilder& b) {
    std::string_view keyword;
    std::string_view word;
    if constexpr (requires { Rule::spelling; }) keyword = word = Rule::spelling;
    if constexpr (requires { Rule::word; }) word = Rule::word;
    b.report_expected(program_messages::message_for<Rule>(), keyword, b.offset(in.current()), word);
    throw r::syntax_error{};
  }

  template <pegtl::apply_mode A, pegtl::rewind_mode M, template <typename...> class Action,
            template <typename...> class Control, typename ParseInput>
  [[nodiscard]] static bool match(ParseInput& in, ProgramBuilder& b) {
    if constexpr (nests_expressions<Rule>) {
      // Counted, not left to the stack: 100,000 nested parentheses are one error (parse.hpp).
      if (b.expression_depth >= max_expression_depth) {
        // Points at the `(`, `-` or NOT that opened the level too many.
        const std::string_view opener = program_messages::previous_token(b.text(), b.offset(in.current()));
        const std::size_t at = b.offset(opener.data());
        b.report(at, at + opener.size(),
                 fmt::format("expressions nested deeper than {} levels", max_expression_depth));
        throw r::syntax_error{};
      }
      ++b.expression_depth;
      const depth_guard guard{b.expression_depth};
      return match_rewinding<A, M, Action, Control>(in, b);
    } else if constexpr (std::is_same_v<Rule, r::body>) {
      if (b.block_depth >= max_block_depth) {
        const program_messages::TokenSpan at = program_messages::token_at(b.text(), b.frame().begin);
        b.report(at.begin, at.end, fmt::format("blocks nested deeper than {} levels", max_block_depth));
        throw nesting_too_deep{};
      }
      ++b.block_depth;
      const depth_guard guard{b.block_depth};
      b.open_body();
      const bool matched = pegtl::normal<Rule>::template match<A, M, Action, Control>(in, b);
      b.close_body();
      return matched;
    } else {
      return match_rewinding<A, M, Action, Control>(in, b);
    }
  }

 private:
  template <pegtl::apply_mode A, pegtl::rewind_mode M, template <typename...> class Action,
            template <typename...> class Control, typename ParseInput>
  [[nodiscard]] static bool match_rewinding(ParseInput& in, ProgramBuilder& b) {
    if constexpr (!program_messages::expected<Rule>.empty() || requires { Rule::spelling; }) {
      // `must<>` does not rewind a rule that failed half-way (`THEN` read as a name in `IF x > THEN`);
      // rewinding here makes the error point at the start of what was expected.
      auto marker = in.template mark<pegtl::rewind_mode::required>();
      return marker(
          pegtl::normal<Rule>::template match<A, pegtl::rewind_mode::active, Action, Control>(in, b));
    } else {
      return pegtl::normal<Rule>::template match<A, M, Action, Control>(in, b);
    }
  }
};

// Every statement opens a frame; a statement that fails or throws takes back what it pushed.
template <>
struct control<r::statement> : pegtl::normal<r::statement> {
  template <typename ParseInput>
  static void start(const ParseInput& in, ProgramBuilder& b) {
    b.open_frame(b.offset(in.current()));
  }
  template <typename ParseInput>
  static void success(const ParseInput& /*in*/, ProgramBuilder& b) {
    if (b.frame().flags & ProgramBuilder::broken) {
      b.restore_frame();
    } else {
      b.close_frame();
    }
  }
  template <typename ParseInput>
  static void failure(const ParseInput& /*in*/, ProgramBuilder& b) {
    b.restore_frame();
  }
  template <typename ParseInput>
  static void unwind(const ParseInput& /*in*/, ProgramBuilder& b) {
    b.restore_frame();
  }
  template <typename ParseInput>
  [[noreturn]] static void raise(const ParseInput& in, ProgramBuilder& b) {
    b.report_not_a_statement(b.offset(in.current()));
    throw r::syntax_error{};
  }
};

using input = pegtl::memory_input<pegtl::tracking_mode::lazy, pegtl::eol::lf_crlf>;

// language.md, *Lexical rules*: the reserved keywords and the functions, sorted for a binary search.
constexpr auto sorted_keywords = []<typename... Keywords>(pegtl::type_list<Keywords...>) {
  std::array<std::string_view, sizeof...(Keywords) + 6> words{
      Keywords::spelling..., "ABS", "SQRT", "MIN", "MAX", "FLOOR", "ROUND"};
  std::sort(words.begin(), words.end());
  return words;
}(r::reserved_keywords{});

std::string lower_case(std::string_view text) {
  std::string lower(text);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lower;
}

}  // namespace

bool is_keyword(std::string_view key) {
  // Keys are lower case, the spellings upper case: compare as upper case.
  const auto less = [](std::string_view a, std::string_view b) {
    return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end(), [](char x, char y) {
      const auto up = [](char c) { return c >= 'a' && c <= 'z' ? static_cast<char>(c - 'a' + 'A') : c; };
      return up(x) < up(y);
    });
  };
  return std::binary_search(sorted_keywords.begin(), sorted_keywords.end(), key, less);
}

ParseResult parse(const SourceFile& source) {
  ProgramBuilder builder(source);
  input in(source.text().data(), source.text().size(), *source.name());
  try {
    if (!pegtl::parse<r::program, action, control>(in, builder)) {
      builder.report_expected(program_messages::expected<r::statement>, {}, builder.offset(in.current()));
    }
  } catch (const nesting_too_deep&) {
    // Reported where it was found; the rest of the file is not parsed.
  }
  ParseResult result{Program{builder.take_program()}, builder.take_diagnostics(), false};
  const std::string_view text = source.text();
  const std::string_view last = program_messages::previous_token(text, text.size());
  const bool continued = last == "," || last == "(" || lower_case(last) == "and";
  const SourcePosition end = source.position(text.size());
  result.unfinished =
      !result.diagnostics.empty() && (builder.block_open_at_end || continued) &&
      std::all_of(result.diagnostics.begin(), result.diagnostics.end(), [&](const Diagnostic& d) {
        return d.range.begin.line == end.line && d.range.begin.column == end.column;
      });
  return result;
}

ParseResult parse(std::string_view text, std::string filename) {
  const SourceFile source(std::move(filename), std::string(text));
  return parse(source);
}

ExpressionResult parse_expression(const SourceFile& source) {
  ProgramBuilder builder(source);
  input in(source.text().data(), source.text().size(), *source.name());
  ExpressionResult result;
  try {
    pegtl::parse<r::lone_expression, action, control>(in, builder);
    result.expression = builder.pop_expression();
  } catch (const r::syntax_error&) {
    // Reported by the rule that failed.
  }
  result.diagnostics = builder.take_diagnostics();
  return result;
}

}  // namespace slp
