#include "grammar/parse.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <type_traits>

#include <fmt/format.h>
#include <tao/pegtl.hpp>

#include "grammar/program_builder.hpp"
#include "grammar/program_messages.hpp"
#include "grammar/program_rules.hpp"
#include "names/names.hpp"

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

// Most numbers in programs are short decimals (`128`, `-43.25`, `.5`): with at most 15 digits and
// no exponent, the digits as an integer m < 2^53 and 10^k are exact doubles, so m / 10^k, rounded
// once, is the correctly rounded value from_chars gives (Clinger's fast path). Others: false.
bool simple_number(std::string_view text, double& value) {
  static constexpr double powers_of_ten[] = {1e0, 1e1, 1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                             1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};
  if (text.size() > 16) return false;  // 15 digits and a point
  std::uint64_t digits = 0;
  int decimals = 0;
  bool point = false;
  for (const char c : text) {
    if (c >= '0' && c <= '9') {
      digits = digits * 10 + static_cast<std::uint64_t>(c - '0');
      decimals += point ? 1 : 0;
    } else if (c == '.' && !point) {
      point = true;
    } else {
      return false;  // an exponent
    }
  }
  if (text.size() - (point ? 1 : 0) > 15) return false;
  value = static_cast<double>(digits) / powers_of_ten[decimals];
  return true;
}

// The depth of a new operator, call or vector node whose deepest operand is `deepest` deep (ast.hpp),
// kept within max_operator_depth: deeper is an error at where(), the operator.
template <typename Where>
int node_depth(ProgramBuilder& b, int deepest, const Where& where) {
  if (deepest >= max_operator_depth) {
    b.report_at(where(), fmt::format("the expression is more than {} operators deep; compute a part of it "
                                     "first with `LET`",
                                     max_operator_depth));
    throw r::syntax_error{};
  }
  return deepest + 1;
}

int deepest(const std::vector<Expression>& operands) {
  int d = 0;
  for (const Expression& e : operands) d = std::max(d, depth(e));
  return d;
}

template <typename T>
std::vector<T> take_since(std::vector<T>& stack, std::size_t mark) {
  std::vector<T> items(std::make_move_iterator(stack.begin() + static_cast<std::ptrdiff_t>(mark)),
                       std::make_move_iterator(stack.end()));
  stack.erase(stack.begin() + static_cast<std::ptrdiff_t>(mark), stack.end());
  return items;
}

// --- Actions: build the AST bottom-up (docs/style.md: built first, evaluated afterwards) --------------

template <typename Rule>
struct action : pegtl::nothing<Rule> {};

template <>
struct action<r::name_token> {
  template <typename ActionInput>
  static void apply(const ActionInput& in, ProgramBuilder& b) {
    b.push_name(b.offset(in.begin()), b.offset(in.end()));
  }
};

template <>
struct action<r::number> {
  template <typename ActionInput>
  static void apply(const ActionInput& in, ProgramBuilder& b) {
    double value = 0.0;
    if (simple_number(in.string_view(), value)) {
      Expression& number = b.push_expression(b.range(begin_of(in, b), b.offset(in.end())));
      number.node.emplace<NumberLiteral>(NumberLiteral{value});
      return;
    }
    const auto [end, error] = std::from_chars(in.begin(), in.end(), value);
    if (error != std::errc() || end != in.end()) {
      b.report(begin_of(in, b), b.offset(in.end()),
               fmt::format("the number `{}` is out of range", in.string_view()));
      throw r::syntax_error{};
    }
    Expression& number = b.push_expression(b.range(begin_of(in, b), b.offset(in.end())));
    number.node.emplace<NumberLiteral>(NumberLiteral{value});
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
    const std::size_t at = begin_of(in, b);
    VectorExpression vector{take_since(b.expressions, mark)};
    vector.depth = node_depth(b, deepest(vector.components), [&] { return b.range(at, at + 1); });
    b.push_expression(range).node = std::move(vector);
  }
};

template <>
struct action<r::vector_literal> {
  template <typename ActionInput>
  static void apply(const ActionInput& in, ProgramBuilder& b) {
    const std::size_t mark = b.marks.back();
    b.marks.pop_back();
    const std::size_t at = begin_of(in, b);
    VectorExpression vector{take_since(b.expressions, mark)};
    vector.depth = node_depth(b, deepest(vector.components), [&] { return b.range(at, at + 1); });
    b.push_expression(b.range(at, end_of(in, b))).node = std::move(vector);
  }
};

template <>
struct action<r::call_suffix> {
  template <typename ActionInput>
  static void apply(const ActionInput& in, ProgramBuilder& b) {
    const std::size_t mark = b.marks.back();
    b.marks.pop_back();
    std::vector<Expression> arguments = take_since(b.expressions, mark);
    Name& name = b.names.back();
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
    const int call_depth = node_depth(b, deepest(arguments), [&] { return name.range; });
    Expression& e = b.push_expression({name.range.file, name.range.begin, b.position(end_of(in, b))});
    auto& call = e.node.emplace<CallExpression>();
    call.depth = call_depth;
    call.function = *function;
    call.name = std::move(name);
    call.arguments = std::move(arguments);
    b.names.pop_back();
  }
};

template <>
struct action<r::of_suffix> {
  static void apply0(ProgramBuilder& b) {
    Name& attribute = b.names[b.names.size() - 2];
    Name& object = b.names.back();
    auto& of = b.push_expression(span(attribute.range, object.range)).node.emplace<OfExpression>();
    of.attribute = std::move(attribute);
    of.object = std::move(object);
    b.names.resize(b.names.size() - 2);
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
    Name& name = b.names.back();
    b.push_expression(name.range).node.emplace<VariableExpression>().name = std::move(name);
    b.names.pop_back();
    return true;
  }
};

template <UnaryOperator Op>
struct unary_action {
  template <typename ActionInput>
  static void apply(const ActionInput& in, ProgramBuilder& b) {
    // The operand's place on the stack takes the result.
    Expression& operand = b.expressions.back();
    const SourceRange range{operand.range.file, b.position(begin_of(in, b)), operand.range.end};
    if (auto* literal = std::get_if<NumberLiteral>(&operand.node);
        literal && Op != UnaryOperator::logical_not) {
      // `-5.0` and `+4` are numbers (language.md, *Numbers*).
      if (Op == UnaryOperator::negate) literal->value = -literal->value;
      operand.range = range;
      return;
    }
    const std::size_t at = begin_of(in, b);
    const std::size_t length = Op == UnaryOperator::logical_not ? 3 : 1;
    const int unary_depth = node_depth(b, depth(operand), [&] { return b.range(at, at + length); });
    UnaryExpression unary{Op, std::make_unique<Expression>(std::move(operand))};
    unary.depth = unary_depth;
    operand.range = range;
    operand.node = std::move(unary);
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
    // The operands go from the stack straight to the heap; the left one's place takes the result.
    Expression& left = b.expressions[b.expressions.size() - 2];
    Expression& right = b.expressions.back();
    const std::size_t at = begin_of(in, b);
    const SourceRange range = span(left.range, right.range);
    const int binary_depth =
        node_depth(b, std::max(depth(left), depth(right)), [&] { return b.range(at, at + OperatorLength); });
    BinaryExpression binary{Op, std::make_unique<Expression>(std::move(left)),
                            std::make_unique<Expression>(std::move(right)), b.range(at, at + OperatorLength)};
    binary.depth = binary_depth;
    b.expressions.pop_back();
    b.expressions.back().range = range;
    b.expressions.back().node = std::move(binary);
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

// A LET or FOR variable, remembered whether or not its statement parses (ast.hpp, Program); not
// when the name runs on into a character outside ASCII (`LET länge`: the name is not `l`).
struct remember_assignment {
  template <typename ActionInput>
  static void apply(const ActionInput& in, ProgramBuilder& b) {
    const std::size_t after = b.offset(in.end());
    if (after < b.text().size() && static_cast<unsigned char>(b.text()[after]) >= 0x80) return;
    b.assigned_names.push_back(b.names.back().key);
  }
};
template <>
struct action<r::let_variable> : remember_assignment {};
template <>
struct action<r::for_variable> : remember_assignment {};

template <>
struct action<r::condition> {
  static void apply0(ProgramBuilder& b) {
    Name& attribute = b.names[b.names.size() - 2];
    Name& sensor = b.names.back();
    Expression& value = b.expressions.back();
    Condition& c = b.conditions.emplace_back();
    c.range = span(value.range, sensor.range);
    c.value = std::move(value);
    c.attribute = std::move(attribute);
    c.sensor = std::move(sensor);
    b.names.resize(b.names.size() - 2);
    b.expressions.pop_back();
  }
};

template <>
struct action<r::statement_end> {
  template <typename ActionInput>
  static void apply(const ActionInput& in, ProgramBuilder& b) {
    b.statement_end = b.trim_back(b.offset(in.begin()));
  }
};

// The block ends with its closer; what follows on the line is the reported error.
template <>
struct action<r::skip_after_closer> {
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
template <> struct action<r::until_part> : flag_action<ProgramBuilder::until> {};
template <> struct action<r::use_states_kind> : flag_action<ProgramBuilder::use_states> {};
template <> struct action<r::use_positions_kind> : flag_action<ProgramBuilder::use_positions> {};
template <> struct action<r::skip_header> : flag_action<ProgramBuilder::broken> {};
template <> struct action<r::search_raster> : flag_action<ProgramBuilder::raster> {};
template <> struct action<r::search_remembering> : flag_action<ProgramBuilder::remembering> {};
template <> struct action<r::confidence_clause> : flag_action<ProgramBuilder::confident> {};
// clang-format on

// The names, expressions, ... a statement has pushed, in order; each is moved once, into its node.
struct Pieces {
  ProgramBuilder& b;
  ProgramBuilder::Frame frame;
  std::size_t next_name;
  std::size_t next_expression;

  explicit Pieces(ProgramBuilder& builder)
      : b(builder), frame(builder.frame()), next_name(frame.names), next_expression(frame.expressions) {}
  Name&& name() { return std::move(b.names[next_name++]); }
  Expression&& expression() { return std::move(b.expressions[next_expression++]); }
  std::unique_ptr<Expression> boxed_expression() { return std::make_unique<Expression>(expression()); }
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

// Build::build(pieces, node) fills the statement's node, made in place by ProgramBuilder::finish.
template <typename Build>
struct statement_action {
  static void apply0(ProgramBuilder& b) {
    Pieces pieces(b);
    Build::build(pieces, b.finish<typename Build::Node>());
    pieces.done();
  }
};

struct build_use {
  using Node = UseStatement;
  static void build(Pieces& p, Node& s) {
    s.kind = p.has(ProgramBuilder::use_states)      ? UseKind::states
             : p.has(ProgramBuilder::use_positions) ? UseKind::positions
                                                    : UseKind::task;
    s.path = p.b.pop_string();
  }
};

struct build_teach {
  using Node = TeachStatement;
  static void build(Pieces& p, Node& s) {
    s.state = p.name();
    s.coordinates = p.expression();
  }
};

struct build_define {
  using Node = DefineStatement;
  static void build(Pieces& p, Node& s) {
    s.state = p.name();
    s.actuator = p.name();
  }
};

struct build_move {
  using Node = MoveStatement;
  static void build(Pieces& p, Node& move) {
    move.actuator = p.name();
    move.straight = p.has(ProgramBuilder::straight);
    if (p.name_count() >= 2) move.target = p.name();
    if (p.has(ProgramBuilder::indexed)) move.indexed_by = p.name();
    if (p.has(ProgramBuilder::steps)) move.steps = p.boxed_expression();
    if (p.has(ProgramBuilder::moved_by)) move.by = p.boxed_expression();
    if (p.has(ProgramBuilder::until)) move.until = p.boxed_expression();
    if (p.has(ProgramBuilder::confident)) move.confidence = p.boxed_expression();  // after the steps
    move.conditions = take_since(p.b.conditions, p.frame.conditions);
  }
};

struct build_end_indexing {
  using Node = EndIndexingStatement;
  static void build(Pieces& p, Node& s) { s.state = p.name(); }
};

struct build_feed_forward {
  using Node = FeedForwardStatement;
  static void build(Pieces& p, Node& s) {
    // The names come in order (attribute, sensor for each component, then the state), and so do
    // the set-points.
    const std::size_t count = p.expression_count() - (p.has(ProgramBuilder::confident) ? 1 : 0);
    s.components.resize(count);
    for (FeedForwardComponent& c : s.components) {
      c.attribute = p.name();
      c.sensor = p.name();
      c.setpoint = p.expression();
      c.range = span(c.attribute.range, c.setpoint.range);
    }
    s.state = p.name();
    if (p.has(ProgramBuilder::confident)) s.confidence = p.boxed_expression();
  }
};

struct build_shift {
  using Node = ShiftStatement;
  static void build(Pieces& p, Node& s) {
    s.state = p.name();
    s.by = p.expression();
  }
};

struct build_index {
  using Node = IndexStatement;
  static void build(Pieces& p, Node& s) {
    s.state = p.name();
    s.index = p.name();
  }
};

template <typename Kind>
struct build_actuator_and_value {
  using Node = Kind;
  static void build(Pieces& p, Node& s) {
    s.actuator = p.name();
    s.value = p.expression();
  }
};

template <typename Kind, Name Kind::*name>
struct build_one_name {
  using Node = Kind;
  static void build(Pieces& p, Node& s) { s.*name = p.name(); }
};

struct build_let {
  using Node = LetStatement;
  static void build(Pieces& p, Node& s) {
    s.variable = p.name();
    s.value = p.expression();
  }
};
struct build_local {
  using Node = LetStatement;
  static void build(Pieces& p, Node& s) {
    build_let::build(p, s);
    s.local = true;
  }
};

struct build_print {
  using Node = PrintStatement;
  static void build(Pieces& p, Node& s) { s.items = take_since(p.b.print_items, p.frame.print_items); }
};

struct build_abort {
  using Node = AbortStatement;
  static void build(Pieces& p, Node& s) { s.message = p.b.pop_string(); }
};

struct build_wait {
  using Node = WaitStatement;
  static void build(Pieces& p, Node& s) { s.seconds = p.expression(); }
};

template <typename Kind, Name Kind::*name, Expression Kind::*vector>
struct build_name_and_vector {
  using Node = Kind;
  static void build(Pieces& p, Node& s) {
    s.*name = p.name();
    s.*vector = p.expression();
  }
};

struct build_perform {
  using Node = PerformStatement;
  static void build(Pieces& p, Node& s) {
    s.task = p.name();
    const std::size_t count = p.expression_count();
    s.arguments.reserve(count);
    for (std::size_t i = 0; i < count; ++i) s.arguments.push_back(p.expression());
  }
};

struct build_retry {
  using Node = RetryStatement;
  static void build(Pieces& p, Node& s) { s.limit = p.expression(); }
};

struct build_raise {
  using Node = RaiseStatement;
  static void build(Pieces&, Node&) {}
};

struct build_contact {
  using Node = SimulateContactStatement;
  static void build(Pieces& p, Node& s) {
    s.attribute = p.name();
    s.sensor = p.name();
    s.state = p.name();
  }
};

struct build_search {
  using Node = SearchStatement;
  static void build(Pieces& p, Node& s) {
    s.actuator = p.name();
    s.state = p.name();
    s.pattern = p.has(ProgramBuilder::raster) ? SearchPatternName::raster : SearchPatternName::spiral;
    s.remembering = p.has(ProgramBuilder::remembering);
    s.bound = p.expression();
    s.step = p.expression();
    while (p.next_name + 1 < p.b.names.size()) {
      SearchedAttribute& a = s.attributes.emplace_back();
      a.attribute = p.name();
      a.sensor = p.name();
      a.range = span(a.attribute.range, a.sensor.range);
    }
    if (p.has(ProgramBuilder::until)) s.until = p.boxed_expression();
  }
};

// Digital I/O (language.md, *Digital I/O*): the channel and device names, the level, then the
// statement's time (WAIT FOR's limit, SIMULATE INPUT's delay), if it has one.
template <typename Kind>
struct build_channel {
  using Node = Kind;
  static void build(Pieces& p, Node& s) {
    s.channel = p.name();
    s.device = p.name();
    s.on = !p.has(ProgramBuilder::level_off);
    if constexpr (std::is_same_v<Kind, WaitForInputStatement>) s.limit = p.expression();
    if constexpr (std::is_same_v<Kind, SimulateInputStatement>) {
      if (p.has(ProgramBuilder::after)) s.after = p.boxed_expression();
    }
  }
};

struct build_sensor_switch {
  using Node = SensorSwitchStatement;
  static void build(Pieces& p, Node& s) {
    s.sensor = p.name();
    s.on = !p.has(ProgramBuilder::level_off);
  }
};

struct build_system_noise {
  using Node = SimulateSystemNoiseStatement;
  static void build(Pieces& p, Node& s) {
    s.state = p.name();
    s.variance = p.expression();
    if (p.expression_count() == 2) s.mean = p.boxed_expression();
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
template <> struct action<r::initialize_statement> : statement_action<build_one_name<InitializeStatement, &InitializeStatement::actuator>> {};
template <> struct action<r::halt_statement> : statement_action<build_one_name<HaltStatement, &HaltStatement::actuator>> {};
template <> struct action<r::emergency_statement> : statement_action<build_one_name<EmergencyStopStatement, &EmergencyStopStatement::actuator>> {};
template <> struct action<r::let_statement> : statement_action<build_let> {};
template <> struct action<r::local_statement> : statement_action<build_local> {};
template <> struct action<r::print_statement> : statement_action<build_print> {};
template <> struct action<r::perform_statement> : statement_action<build_perform> {};
template <> struct action<r::abort_statement> : statement_action<build_abort> {};
template <> struct action<r::wait_time> : statement_action<build_wait> {};
template <> struct action<r::set_output> : statement_action<build_channel<SetOutputStatement>> {};
template <> struct action<r::wait_for_input> : statement_action<build_channel<WaitForInputStatement>> {};
template <> struct action<r::simulate_input> : statement_action<build_channel<SimulateInputStatement>> {};
template <> struct action<r::sensor_switch_statement> : statement_action<build_sensor_switch> {};
template <> struct action<r::level_off> : flag_action<ProgramBuilder::level_off> {};
template <> struct action<r::simulate_after> : flag_action<ProgramBuilder::after> {};
template <> struct action<r::simulate_measurement> : statement_action<build_name_and_vector<SimulateMeasurementNoiseStatement, &SimulateMeasurementNoiseStatement::sensor, &SimulateMeasurementNoiseStatement::variance>> {};
template <> struct action<r::simulate_system> : statement_action<build_system_noise> {};
template <> struct action<r::simulate_actuator> : statement_action<build_name_and_vector<SimulateActuatorNoiseStatement, &SimulateActuatorNoiseStatement::actuator, &SimulateActuatorNoiseStatement::variance>> {};
template <> struct action<r::simulate_offset> : statement_action<build_name_and_vector<SimulateOffsetStatement, &SimulateOffsetStatement::state, &SimulateOffsetStatement::offset>> {};
template <> struct action<r::simulate_failure> : statement_action<build_one_name<SimulateFailureStatement, &SimulateFailureStatement::sensor>> {};
template <> struct action<r::retry_statement> : statement_action<build_retry> {};
template <> struct action<r::raise_statement> : statement_action<build_raise> {};
template <> struct action<r::simulate_contact> : statement_action<build_contact> {};
template <> struct action<r::search_statement> : statement_action<build_search> {};
template <> struct action<r::simulate_recovery> : statement_action<build_one_name<SimulateRecoveryStatement, &SimulateRecoveryStatement::sensor>> {};
// clang-format on

template <>
struct action<r::print_string> {
  static void apply0(ProgramBuilder& b) { b.print_items.emplace_back(b.pop_string()); }
};

template <FaultItem Item>
struct fault_item_action {
  template <typename ActionInput>
  static void apply(const ActionInput& in, ProgramBuilder& b) {
    b.print_items.emplace_back(FaultPrintItem{Item, b.range(begin_of(in, b), end_of(in, b))});
  }
};
template <>
struct action<r::fault_message_item> : fault_item_action<FaultItem::message> {};
template <>
struct action<r::fault_kind_item> : fault_item_action<FaultItem::kind> {};

template <FaultKind Kind>
struct fault_kind_action {
  template <typename ActionInput>
  static void apply(const ActionInput& in, ProgramBuilder& b) {
    b.fault_kinds.emplace_back(Kind, b.range(begin_of(in, b), end_of(in, b)));
  }
};
// clang-format off
template <> struct action<r::fault_servo> : fault_kind_action<FaultKind::servo> {};
template <> struct action<r::fault_reading> : fault_kind_action<FaultKind::reading> {};
template <> struct action<r::fault_conflict> : fault_kind_action<FaultKind::conflict> {};
template <> struct action<r::fault_device> : fault_kind_action<FaultKind::device> {};
template <> struct action<r::fault_guard> : fault_kind_action<FaultKind::guard> {};
template <> struct action<r::fault_safety> : fault_kind_action<FaultKind::safety> {};
template <> struct action<r::fault_search> : fault_kind_action<FaultKind::search> {};
template <> struct action<r::fault_timeout> : fault_kind_action<FaultKind::timeout> {};
template <> struct action<r::fault_any> : fault_kind_action<FaultKind::any> {};
// clang-format on

// An ON line: its kinds wait, with the others of the TRY, for the handlers' bodies.
template <>
struct action<r::on_head> {
  template <typename ActionInput>
  static void apply(const ActionInput& in, ProgramBuilder& b) {
    FaultHandler& handler = b.handlers.emplace_back();
    handler.range = b.range(begin_of(in, b), end_of(in, b));
    for (auto& [kind, range] : take_since(b.fault_kinds, b.frame().fault_kinds)) {
      handler.kinds.push_back(kind);
      handler.kind_ranges.push_back(std::move(range));
    }
  }
};

template <>
struct action<r::print_decimals> {
  static void apply0(ProgramBuilder& b) { b.frame().flags |= ProgramBuilder::decimals; }
};
template <>
struct action<r::print_width> {
  static void apply0(ProgramBuilder& b) { b.frame().flags |= ProgramBuilder::width; }
};

template <>
struct action<r::print_expression> {
  static void apply0(ProgramBuilder& b) {
    const unsigned format = b.frame().flags & (ProgramBuilder::decimals | ProgramBuilder::width);
    if (format == 0) {
      b.print_items.emplace_back(std::in_place_type<Expression>, std::move(b.expressions.back()));
      b.expressions.pop_back();
      return;
    }
    b.frame().flags &= ~format;  // for the next item
    FormattedNumber number;
    if (format & ProgramBuilder::width) number.width = std::make_unique<Expression>(b.pop_expression());
    if (format & ProgramBuilder::decimals) number.decimals = std::make_unique<Expression>(b.pop_expression());
    number.value = b.pop_expression();
    b.print_items.emplace_back(std::move(number));
  }
};

// Block statements: the header's pieces, then one finished body per branch.
template <typename Build>
struct block_statement_action {
  static void apply0(ProgramBuilder& b) {
    if (b.frame().flags & ProgramBuilder::broken) {
      // The header's error is reported and the control drops the statement; its bodies' statements
      // stay, in its place, so that the checks still see them (a name misspelt in the body).
      for (Block& body : take_since(b.done_blocks, b.frame().done_blocks)) {
        for (Statement& s : body) b.orphans.push_back(std::move(s));
      }
      return;
    }
    Pieces pieces(b);
    std::vector<Block> bodies = take_since(b.done_blocks, pieces.frame.done_blocks);
    Build::build(pieces, bodies, b.finish<typename Build::Node>());
    pieces.done();
  }
};

struct build_if {
  using Node = IfStatement;
  static void build(Pieces& p, std::vector<Block>& bodies, Node& s) {
    const std::size_t tests = p.expression_count();
    s.branches.reserve(tests);
    for (std::size_t i = 0; i < tests; ++i) {
      IfBranch& branch = s.branches.emplace_back();
      branch.test = p.expression();
      branch.body = std::move(bodies[i]);
    }
    if (bodies.size() > tests) s.else_body = std::move(bodies.back());
  }
};

struct build_repeat {
  using Node = RepeatStatement;
  static void build(Pieces& p, std::vector<Block>& bodies, Node& s) {
    s.count = p.expression();
    s.body = std::move(bodies.front());
  }
};

struct build_for {
  using Node = ForStatement;
  static void build(Pieces& p, std::vector<Block>& bodies, Node& s) {
    s.variable = p.name();
    s.from = p.expression();
    s.to = p.expression();
    if (p.expression_count() == 3) s.step = p.boxed_expression();
    s.body = std::move(bodies.front());
  }
};

struct build_while {
  using Node = WhileStatement;
  static void build(Pieces& p, std::vector<Block>& bodies, Node& s) {
    s.test = p.expression();
    s.body = std::move(bodies.front());
  }
};

struct build_task {
  using Node = TaskStatement;
  static void build(Pieces& p, std::vector<Block>& bodies, Node& s) {
    s.name = p.name();
    const std::size_t count = p.name_count() - 1;
    s.parameters.reserve(count);
    for (std::size_t i = 0; i < count; ++i) s.parameters.push_back(p.name());
    s.body = std::move(bodies.front());
  }
};

struct build_try {
  using Node = TryStatement;
  static void build(Pieces& p, std::vector<Block>& bodies, Node& s) {
    s.body = std::move(bodies.front());
    s.handlers = take_since(p.b.handlers, p.frame.handlers);
    // Without END TRY the missing closer is the one mistake reported; with it, no handler is one.
    if (s.handlers.empty() && !p.has(ProgramBuilder::unclosed)) {
      p.b.report(p.frame.begin, p.frame.begin + 3,
                 "a `TRY` needs an `ON` handler: `ON kind` before its `END TRY`");
    }
    for (std::size_t i = 0; i < s.handlers.size() && i + 1 < bodies.size(); ++i) {
      s.handlers[i].body = std::move(bodies[i + 1]);
    }
  }
};

struct build_safety {
  using Node = SafetyStatement;
  static void build(Pieces& p, std::vector<Block>& bodies, Node& s) {
    s.test = p.expression();
    s.body = std::move(bodies.front());
  }
};

// clang-format off
template <> struct action<r::try_statement> : block_statement_action<build_try> {};
template <> struct action<r::safety_statement> : block_statement_action<build_safety> {};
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
    b.frame().flags |= ProgramBuilder::unclosed;
    const SourceRange opener = b.range(b.frame().begin, b.frame().begin);
    const program_messages::TokenSpan found = program_messages::token_at(b.text(), b.offset(in.begin()));
    if (found.begin == b.text().size()) {
      // The text ended inside this block and every block around it: the innermost is reported,
      // the others counted in a note (parse()), not reported at the same place once each.
      if (b.blocks_open_at_end++ > 0) return;
      b.block_open_at_end_report = b.diagnostic_count();
    }
    b.report(found.begin, found.end,
             fmt::format("`{}` at {}:{} has no `END {}`", Closer::opener, opener.begin.line,
                         character_column(b.text().substr(b.frame().begin -
                                                          static_cast<std::size_t>(opener.begin.column - 1)),
                                          opener.begin.column),
                         Closer::opener));
  }
};

template <typename Closer>
struct action<r::joined_end<Closer>> {
  template <typename ActionInput>
  static void apply(const ActionInput& in, ProgramBuilder& b) {
    b.report(begin_of(in, b), end_of(in, b),
             fmt::format("`{}` is written `END {}`, two words",
                         in.string_view().substr(0, end_of(in, b) - begin_of(in, b)), Closer::opener));
  }
};

template <typename Opener>
struct stray_do_action {
  template <typename ActionInput>
  static void apply(const ActionInput& in, ProgramBuilder& b) {
    b.report(begin_of(in, b), end_of(in, b),
             fmt::format("`{}` takes no `DO`: its body begins on the next line", Opener::spelling));
  }
};
template <>
struct action<r::while_do> : stray_do_action<r::kw_while> {};
template <>
struct action<r::for_do> : stray_do_action<r::kw_for> {};

// `1 < x < 3`: the two comparisons are on the stack as `(1 < x) < 3`.
template <>
struct action<r::chained_comparison> {
  template <typename ActionInput>
  static void apply(const ActionInput& in, ProgramBuilder& b) {
    const auto& outer = std::get<BinaryExpression>(b.expressions.back().node);
    const auto& inner = std::get<BinaryExpression>(outer.left->node);
    const auto text = [&b](std::size_t begin, std::size_t end) {
      return b.text().substr(begin, end - begin);
    };
    const std::string_view first =
        text(b.offset_at(inner.left->range.begin), b.offset_at(inner.right->range.end));
    const std::string_view middle =
        text(b.offset_at(inner.right->range.begin), b.offset_at(inner.right->range.end));
    const std::string_view second = text(begin_of(in, b), end_of(in, b));
    const std::size_t at = begin_of(in, b);
    b.report(at, at + (second.size() > 1 && (second[1] == '=' || second[1] == '>') ? 2 : 1),
             fmt::format("comparisons do not chain; write `{} AND {} {}`", first, middle, second));
    throw r::syntax_error{};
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

template <>
struct action<r::stray_on> {
  template <typename ActionInput>
  static void apply(const ActionInput& in, ProgramBuilder& b) {
    b.report(begin_of(in, b), end_of(in, b), "`ON` without a matching `TRY`");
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
      for (Statement& s : b.orphans) b.statements.push_back(std::move(s));
      b.orphans.clear();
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

}  // namespace

bool is_keyword(std::string_view key) {
  // Keys are lower case, the spellings upper case: compare folded.
  const auto less = [](std::string_view a, std::string_view b) {
    return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end(),
                                        [](char x, char y) { return fold_letter(x) < fold_letter(y); });
  };
  return std::binary_search(sorted_keywords.begin(), sorted_keywords.end(), key, less);
}

ParseResult parse(const SourceFile& source, std::uint32_t first_name_id) {
  ProgramBuilder builder(source, first_name_id);
  input in(source.text().data(), source.text().size(), *source.name());
  try {
    if (!pegtl::parse<r::program, action, control>(in, builder)) {
      builder.report_expected(program_messages::expected<r::statement>, {}, builder.offset(in.current()));
    }
  } catch (const nesting_too_deep&) {
    // Reported where it was found; the rest of the file is not parsed.
  }
  if (builder.blocks_open_at_end > 1) {
    const int around = builder.blocks_open_at_end - 1;
    builder.add_note(builder.block_open_at_end_report,
                     around == 1 ? std::string("the block around it has no `END` either")
                                 : fmt::format("the {} blocks around it have no `END` either", around));
  }
  ParseResult result{Program{builder.take_program(), first_name_id, builder.next_name_id(), {}},
                     builder.take_diagnostics(), false};
  if (!result.diagnostics.empty()) {
    std::sort(builder.assigned_names.begin(), builder.assigned_names.end());
    builder.assigned_names.erase(std::unique(builder.assigned_names.begin(), builder.assigned_names.end()),
                                 builder.assigned_names.end());
    result.program.unparsed_assignments = std::move(builder.assigned_names);
  }
  const std::string_view text = source.text();
  const std::string_view last = program_messages::previous_token(text, text.size());
  const bool continued = last == "," || last == "(" || same_name(last, "and");
  const SourcePosition end = builder.position(text.size());
  result.unfinished =
      !result.diagnostics.empty() && (builder.blocks_open_at_end > 0 || continued) &&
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
