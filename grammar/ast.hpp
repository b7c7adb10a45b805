#pragma once
// The syntax tree of a `.slp` program (language.md). Plain movable values: parse() builds them, the
// interpreter checks and evaluates them. Every node carries the SourceRange it was read from.
// Whether a name is a sensor, a state or an actuator is not decided here but by the checker.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "grammar/source.hpp"

namespace slp {

// A name as written and its lower-case key (language.md, *Case*: names are case-insensitive).
struct Name {
  std::string spelling;  // as written, for messages
  std::string key;       // lower case, for lookup
  SourceRange range;
  // Given by the parser, one more for each name it reads from the first id it is given (parse.hpp): the
  // key of what the checks found the name to be in their table of bindings (language/resolution.hpp),
  // which the evaluator and the language server read. The tree itself is never written after the
  // parse.
  std::uint32_t id = 0;
};

struct Expression;

// A value a node holds out of line, because held inline it would make every node of its kind as
// large as the largest (FOR's bounds in a Statement, the element of every block; the names of an OF
// and of a call in an Expression, the element of every vector and argument list). Reads as the
// value it holds.
template <typename T>
class OutOfLineValue {
 public:
  OutOfLineValue() : value_(std::make_unique<T>()) {}
  OutOfLineValue(T&& value) : value_(std::make_unique<T>(std::move(value))) {}  // implicit, as T
  OutOfLineValue& operator=(T&& value) {
    *value_ = std::move(value);
    return *this;
  }
  operator const T&() const { return *value_; }  // implicit: a field that reads as its value
  const T& operator*() const { return *value_; }
  const T* operator->() const { return value_.get(); }

 private:
  std::unique_ptr<T> value_;  // never null but when moved from
};

// A number as written: `30`, `.2`, `1e-3`; a sign written right before it is folded in (`-5.0`).
struct NumberLiteral {
  double value = 0.0;
};

// A LET or FOR variable, or the built-in `cycle`.
struct VariableExpression {
  Name name;
};

enum class UnaryOperator { negate, plus, logical_not };

struct UnaryExpression {
  UnaryOperator op = UnaryOperator::negate;
  std::unique_ptr<Expression> operand;
  int depth = 1;  // see depth() below
};

enum class BinaryOperator {
  add,
  subtract,
  multiply,
  divide,
  equal,
  not_equal,
  less,
  less_equal,
  greater,
  greater_equal,
  logical_and,
  logical_or,
};

struct BinaryExpression {
  BinaryOperator op = BinaryOperator::add;
  std::unique_ptr<Expression> left;
  std::unique_ptr<Expression> right;
  SourceRange operator_range;  // the operator token, for messages such as division by zero
  int depth = 1;               // see depth() below
};

// The built-in functions of language.md, *Expressions*.
enum class Function { abs, sqrt, min, max, floor, round };

// `min(a, b)`: the parser has checked that the name is one of the functions and the number of
// arguments (one; two or more for min and max).
struct CallExpression {
  Function function = Function::abs;
  OutOfLineValue<Name> name;  // out of line, as an OF's names
  std::vector<Expression> arguments;
  int depth = 1;  // see depth() below
};

// `attribute OF name`: a sensor variable or, with attribute one of x y z o a t, a component of a
// state's estimate. Which of the two is decided by the checker from what `object` is defined as.
// The names are held out of line, as a call's: inline they made every Expression 224 bytes, not 128.
struct OfExpression {
  OutOfLineValue<Name> attribute;
  OutOfLineValue<Name> object;
};

// `(e1, ..., en)`. In an expression n >= 2 (`(e)` is grouping); where the grammar wants a vector
// (`BY`, `AS`, `WITH MEAN`) every parenthesised list is a vector, n >= 1. The checker reports n != 6.
struct VectorExpression {
  std::vector<Expression> components;
  int depth = 1;  // see depth() below
};

struct Expression {
  SourceRange range;
  std::variant<NumberLiteral, VariableExpression, UnaryExpression, BinaryExpression, CallExpression,
               OfExpression, VectorExpression>
      node;
};

// How deep the tree of `e` is: 0 for a number, a variable and `a OF b`; for an operator, a call or
// a vector one more than its deepest operand, as the parser stores it in the node's `depth`
// (`1 + 2 + 3` is 2 deep, `-(1 + 2)` 2). The parser keeps it within max_operator_depth (parse.hpp),
// so that every walk over an expression (checks, evaluation, destruction, printing) may recurse.
int depth(const Expression& e);

// An expression a statement holds out of line, because the statement holds several (FOR's bounds,
// PRINT's formatted numbers): held inline they would make every Statement, the
// element of every block, as large as the largest. Reads as the expression it holds.
using OutOfLine = OutOfLineValue<Expression>;

// `"text"` with its escapes resolved.
struct StringLiteral {
  std::string value;
  SourceRange range;
};

// --- Statements (language.md, *Statements*) --------------------------------------------------------

struct Statement;
using Block = std::vector<Statement>;

enum class UseKind { task, states, positions };

// `USE TASK "path"`, `USE STATES "path"`, `USE POSITIONS "path"`.
struct UseStatement {
  UseKind kind = UseKind::task;
  StringLiteral path;
};

// `TEACH state AS vector`: coordinates are (x, y, z, o, a, t), mm and degrees, ZYZ Euler.
struct TeachStatement {
  Name state;
  Expression coordinates;
};

// `DEFINE state AS POSITION OF actuator`.
struct DefineStatement {
  Name state;
  Name actuator;
};

// `value IN attribute OF sensor`, one of the conditions after ACHIEVING.
struct Condition {
  Expression value;
  Name attribute;
  Name sensor;
  SourceRange range;
};

// Every MOVE form:
//   MOVE act TO state [INDEXED BY index] [ACHIEVING conds]
//   MOVE act ACHIEVING conds
//   MOVE act STRAIGHT TO state [IN n STEPS] [ACHIEVING conds]
//   MOVE act BY vector [UNTIL test]
// and UNTIL test in place of ACHIEVING after TO state [INDEXED BY index] and STRAIGHT TO state
// [IN n STEPS] (a guarded motion, language.md).
//
// The optional expressions of statements are held by pointer (null when absent): an Expression is
// large, and a statement holding several inline would make every statement as large.
struct MoveStatement {
  Name actuator;
  std::optional<Name> target;         // the state after TO
  bool straight = false;              // STRAIGHT TO
  std::unique_ptr<Expression> steps;  // IN n STEPS, or null
  std::optional<Name> indexed_by;     // INDEXED BY index
  std::unique_ptr<Expression> by;     // BY vector (a VectorExpression), mm and degrees, world frame; or null
  std::vector<Condition> conditions;
  std::unique_ptr<Expression> until;       // UNTIL test (a guarded motion), or null
  std::unique_ptr<Expression> confidence;  // WITH c % CONFIDENCE after the conditions (percent), or null
};

// `END INDEXING state`.
struct EndIndexingStatement {
  Name state;
};

// One `attribute OF sensor AND setpoint` of a FEED-FORWARD.
struct FeedForwardComponent {
  Name attribute;
  Name sensor;
  Expression setpoint;
  SourceRange range;  // from the attribute to the end of the set-point, for messages
};

// `FEED-FORWARD ERROR BETWEEN attribute OF sensor AND setpoint {, attribute OF sensor AND setpoint}
// TO state`: the attributes (of one sensor, the checks say) are one reading and one cycle.
struct FeedForwardStatement {
  std::vector<FeedForwardComponent> components;  // at least one
  Name state;
  std::unique_ptr<Expression> confidence;  // WITH c % CONFIDENCE (percent), or null
};

// `SHIFT state BY vector`.
struct ShiftStatement {
  Name state;
  Expression by;
};

// `INDEX state BY index`.
struct IndexStatement {
  Name state;
  Name index;
};

// `SET SPEED OF act TO value`, percent of the actuator's maximum.
struct SetSpeedStatement {
  Name actuator;
  Expression value;
};

// `SET ACCELERATION OF act TO value`, percent of the actuator's maximum.
struct SetAccelerationStatement {
  Name actuator;
  Expression value;
};

struct InitializeStatement {
  Name actuator;
};

struct HaltStatement {
  Name actuator;
};

struct EmergencyStopStatement {
  Name actuator;
};

// `LET variable = value`, or `LOCAL variable = value` (local: the variable is the running task's
// own from here to the end of its PERFORM, language.md *TASK*).
struct LetStatement {
  Name variable;
  Expression value;
  bool local = false;
};

// `FAULT MESSAGE` and `FAULT KIND` in a PRINT inside an `ON` handler: the fault being handled.
enum class FaultItem { message, kind };
struct FaultPrintItem {
  FaultItem item = FaultItem::message;
  SourceRange range;
};

// `expr WITH n DECIMALS [WIDTH w]` or `expr WIDTH w` in a PRINT: a number with that many digits
// after the point, right-aligned in at least w characters (language.md, *PRINT*).
struct FormattedNumber {
  OutOfLine value;
  std::unique_ptr<Expression> decimals;  // or null: the shortest form
  std::unique_ptr<Expression> width;     // or null: no padding
};

using PrintItem = std::variant<StringLiteral, Expression, FaultPrintItem, FormattedNumber>;

// `PRINT item {, item}`.
struct PrintStatement {
  std::vector<PrintItem> items;
};

// `IF test THEN` or `ELSE IF test THEN`, and the statements up to the next ELSE or END IF.
struct IfBranch {
  Expression test;
  Block body;
};

struct IfStatement {
  std::vector<IfBranch> branches;  // at least one
  std::optional<Block> else_body;
};

// `REPEAT count TIMES ... END REPEAT`.
struct RepeatStatement {
  Expression count;
  Block body;
};

// `FOR variable FROM from TO to [STEP step] ... END FOR`, inclusive bounds.
struct ForStatement {
  Name variable;
  OutOfLine from;
  OutOfLine to;
  std::unique_ptr<Expression> step;  // or null: step 1
  Block body;
};

// `WHILE test ... END WHILE`.
struct WhileStatement {
  Expression test;
  Block body;
};

// `TASK name ... END TASK`.
struct TaskStatement {
  Name name;
  std::vector<Name> parameters;  // `TASK place(row, col)`: local to each PERFORM of it
  Block body;
};

// `PERFORM name`.
struct PerformStatement {
  Name task;
  std::vector<Expression> arguments;  // `PERFORM place(1, 2)`: one per parameter
};

// The kinds of runtime fault a `TRY` catches (language.md, *TRY*); `any` is every one of them.
enum class FaultKind { servo, reading, conflict, device, guard, safety, search, timeout, any };

// `ON kind {, kind}` and the statements up to the next ON or END TRY.
struct FaultHandler {
  std::vector<FaultKind> kinds;
  std::vector<SourceRange> kind_ranges;  // where each kind is written, for messages
  Block body;
  SourceRange range;  // the `ON ...` line
};

// `TRY ... ON kind ... END TRY`.
struct TryStatement {
  Block body;
  std::vector<FaultHandler> handlers;  // at least one
};

// `RETRY AT MOST n TIMES`, in a handler: run the TRY's body again, at most n times in all.
struct RetryStatement {
  Expression limit;
};

// `RAISE`, in a handler: the fault goes on to the TRY around, or stops the run.
struct RaiseStatement {};

// `SAFETY WHEN test ... END SAFETY`: every motion in the body halts when the test holds.
struct SafetyStatement {
  Expression test;
  Block body;
};

// `ABORT "message"`.
struct AbortStatement {
  StringLiteral message;
};

// `WAIT seconds SECONDS`.
struct WaitStatement {
  Expression seconds;
};

// --- Simulation statements (language.md, *Simulation statements*; simulation.md) -------------------

// `SIMULATE MEASUREMENT NOISE OF sensor AS vector`: variance, sensor frame.
struct SimulateMeasurementNoiseStatement {
  Name sensor;
  Expression variance;
};

// `SIMULATE SYSTEM NOISE AT state AS vector [WITH MEAN vector]`: variance and drift per cycle.
struct SimulateSystemNoiseStatement {
  Name state;
  Expression variance;
  std::unique_ptr<Expression> mean;  // WITH MEAN, or null
};

// `SIMULATE ACTUATOR NOISE OF act AS vector`: repeatability variance.
struct SimulateActuatorNoiseStatement {
  Name actuator;
  Expression variance;
};

// `SIMULATE OFFSET OF state AS vector`: true location minus taught location.
struct SimulateOffsetStatement {
  Name state;
  Expression offset;
};

// `SIMULATE FAILURE OF sensor`.
struct SimulateFailureStatement {
  Name sensor;
};

// `SIMULATE RECOVERY OF sensor`.
struct SimulateRecoveryStatement {
  Name sensor;
};

// `SIMULATE CONTACT OF attribute OF sensor AT state`: the attribute reads how far the sensor has
// pressed past the state's true location (simulation.md, *Contacts*).
struct SimulateContactStatement {
  Name attribute;
  Name sensor;
  Name state;
};

// `SEARCH act AROUND state IN SPIRAL|RASTER WITHIN bound [MM] STEP step [MM] FOR attribute OF sensor
// {, attribute OF sensor} [UNTIL test]`: look for a lost part (language.md, *SEARCH*).
enum class SearchPatternName { spiral, raster };

// `attribute OF sensor` after FOR: it must read within its permitted range where the part is.
struct SearchedAttribute {
  Name attribute;
  Name sensor;
  SourceRange range;
};

struct SearchStatement {
  Name actuator;
  Name state;
  SearchPatternName pattern = SearchPatternName::spiral;
  bool remembering = false;                   // REMEMBERING: where the part was found before, first
  OutOfLine bound;                            // WITHIN, mm: the half-width of the square searched
  OutOfLine step;                             // STEP, mm: between neighbouring points
  std::vector<SearchedAttribute> attributes;  // at least one
  std::unique_ptr<Expression> until;          // UNTIL test, or null
};

// --- Digital I/O (language.md, *Digital I/O*) -------------------------------------------------------

// `SET channel OF device TO ON|OFF`: an output's level.
struct SetOutputStatement {
  Name channel;
  Name device;
  bool on = true;
};

// `WAIT FOR channel OF device [IS ON|OFF] WITHIN limit SECONDS`: until the channel reads the level
// (ON when not given), a TIMEOUT fault after `limit` seconds.
struct WaitForInputStatement {
  Name channel;
  Name device;
  bool on = true;
  Expression limit;
};

// `SIMULATE INPUT channel OF device AS ON|OFF [AFTER t SECONDS]`: what the simulated input reads.
struct SimulateInputStatement {
  Name channel;
  Name device;
  bool on = true;
  std::unique_ptr<Expression> after;  // or null: at once
};

// `SENSOR sensor OFF|ON`: the sensor is not read until it is switched on again (language.md,
// *Switching a sensor off and on*).
struct SensorSwitchStatement {
  Name sensor;
  bool on = true;
};

struct Statement {
  SourceRange range;
  std::variant<UseStatement, TeachStatement, DefineStatement, MoveStatement, EndIndexingStatement,
               FeedForwardStatement, ShiftStatement, IndexStatement, SetSpeedStatement,
               SetAccelerationStatement, InitializeStatement, HaltStatement, EmergencyStopStatement,
               LetStatement, PrintStatement, IfStatement, RepeatStatement, ForStatement, WhileStatement,
               TaskStatement, PerformStatement, AbortStatement, WaitStatement,
               SimulateMeasurementNoiseStatement, SimulateSystemNoiseStatement,
               SimulateActuatorNoiseStatement, SimulateOffsetStatement, SimulateFailureStatement,
               SimulateRecoveryStatement, TryStatement, RetryStatement, RaiseStatement, SafetyStatement,
               SimulateContactStatement, SearchStatement, SetOutputStatement, WaitForInputStatement,
               SimulateInputStatement, SensorSwitchStatement>
      node;
};

struct Program {
  Block statements;
  // The ids of the program's names (Name::id) are first_name_id up to, not including, end_name_id.
  std::uint32_t first_name_id = 0;
  std::uint32_t end_name_id = 0;
  // When the parser reported a syntax error: the variables (lower-case keys) of every LET and FOR
  // it read, those of the statements it had to leave out of `statements` among them. The checks
  // count them as assigned, so that a LET with a mistake is not reported again at every use of its
  // variable (language.md, *Errors*).
  std::vector<std::string> unparsed_assignments;
};

// --- Helpers ------------------------------------------------------------------------------------

// `abs`, `sqrt`, ... for messages.
std::string_view function_name(Function function);
// The function whose lower-case name is `key`, if any.
std::optional<Function> function_from_key(std::string_view key);
// `+`, `<=`, `AND`, ... as written in a program.
std::string_view operator_spelling(BinaryOperator op);
// `SERVO`, `READING`, ... as written in a program.
std::string_view fault_kind_spelling(FaultKind kind);

// A compact, canonical text of a node (keys, not spellings; numbers in shortest form), e.g.
// `(+ a (* 2 (of x start)))`, `(move puma :to start :achieving (30 angle force))`. For tests, the
// REPL's debugging output and messages that quote an expression.
std::string dump(const Expression& expression);
std::string dump(const Statement& statement);
std::string dump(const Block& block);

}  // namespace slp
