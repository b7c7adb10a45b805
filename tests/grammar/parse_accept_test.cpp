// Programs that parse: every statement form of language.md, in upper, lower and mixed case, with
// the shape of the AST asserted through dump() (grammar/ast.hpp).

#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "grammar/parse.hpp"
#include "test_support.hpp"

namespace slp {

namespace {

struct Accepted {
  const char* source;
  const char* ast;  // dump() of the program
};

// clang-format off
const std::vector<Accepted> accepted = {
    // The sentences at the top of language.md and the two of the issue, exactly as written.
    {"MOVE puma TO start ACHIEVING 30 IN angle OF force", "(move puma :to start :achieving (in 30 angle force))"},
    {"MOVE robot TO newpoint ACHIEVING 50 IN x-cofg OF camera AND 50 IN y-cofg OF camera",
     "(move robot :to newpoint :achieving (in 50 x-cofg camera) (in 50 y-cofg camera))"},
    {"MOVE puma ACHIEVING 30 IN angle OF force", "(move puma :achieving (in 30 angle force))"},
    {"FEED-FORWARD ERROR BETWEEN btow OF camera AND 128 TO start", "(feed-forward btow camera 128 start)"},
    {"FEED-FORWARD ERROR BETWEEN xerror OF ircc AND 0.0 TO hole", "(feed-forward xerror ircc 0 hole)"},
    {"FEED-FORWARD ERROR BETWEEN xerror OF ircc AND 0, yerror OF ircc AND 2 * 3 TO hole",
     "(feed-forward xerror ircc 0 yerror ircc (* 2 3) hole)"},
    {"FEED-FORWARD ERROR BETWEEN xerror OF ircc AND min(1, 2),\n  yerror OF ircc AND x OF hole TO hole",
     "(feed-forward xerror ircc (min 1 2) yerror ircc (of x hole) hole)"},
    // A statement's confidence (docs/language.md): after the conditions, after STEPS' conditions,
    // after the feed-forward's state; `confidence` stays a name elsewhere.
    {"MOVE puma TO start ACHIEVING 30 IN angle OF force WITH 99 % CONFIDENCE",
     "(move puma :to start :achieving (in 30 angle force) :confidence 99)"},
    {"MOVE puma STRAIGHT TO end IN 10 STEPS ACHIEVING 30 IN angle OF force AND 128 IN btow OF camera with c % confidence",
     "(move puma :straight :to end :steps 10 :achieving (in 30 angle force) (in 128 btow camera) :confidence c)"},
    {"MOVE puma ACHIEVING 30 IN angle OF force WITH 2 * 45 %CONFIDENCE",
     "(move puma :achieving (in 30 angle force) :confidence (* 2 45))"},
    {"FEED-FORWARD ERROR BETWEEN btow OF camera AND 128 TO start WITH 80 % CONFIDENCE",
     "(feed-forward btow camera 128 start :confidence 80)"},
    {"LET confidence = 99", "(let confidence 99)"},
    // Definitions in force
    {"USE TASK \"cells/layup.task\"", "(use task \"cells/layup.task\")"},
    {"USE STATES \"layup.states\"", "(use states \"layup.states\")"},
    {"USE POSITIONS \"taught.pos\"", "(use positions \"taught.pos\")"},
    {"TEACH start AS (0, 0, 50, 0, 0, 0)", "(teach start (vector 0 0 50 0 0 0))"},
    {"DEFINE here AS POSITION OF puma", "(define here puma)"},
    // Sensor-level motion
    {"MOVE puma TO start", "(move puma :to start)"},
    {"MOVE puma TO stack INDEXED BY peg_index", "(move puma :to stack :indexed-by peg_index)"},
    {"MOVE puma TO stack INDEXED BY peg_index ACHIEVING 2 IN height OF laser",
     "(move puma :to stack :indexed-by peg_index :achieving (in 2 height laser))"},
    {"END INDEXING stack", "(end-indexing stack)"},
    {"MOVE puma STRAIGHT TO hole", "(move puma :straight :to hole)"},
    {"MOVE puma STRAIGHT TO hole IN 10 STEPS ACHIEVING 0 IN xerror OF ircc",
     "(move puma :straight :to hole :steps 10 :achieving (in 0 xerror ircc))"},
    {"MOVE puma STRAIGHT TO hole ACHIEVING 0 IN xerror OF ircc", "(move puma :straight :to hole :achieving (in 0 xerror ircc))"},
    {"MOVE puma TO start ACHIEVING z OF start + 5 IN height OF laser AND -2 IN tilt OF laser",
     "(move puma :to start :achieving (in (+ (of z start) 5) height laser) (in -2 tilt laser))"},
    // Low-level motion and state arithmetic
    {"MOVE table BY (0,0,0,15,0,0)", "(move table :by (vector 0 0 0 15 0 0))"},
    {"SHIFT start BY (1, -2, 0.5, 0, 0, 0)", "(shift start (vector 1 -2 0.5 0 0 0))"},
    {"INDEX stack BY peg_index", "(index stack peg_index)"},
    {"SET SPEED OF puma TO 50", "(set-speed puma 50)"},
    {"SET ACCELERATION OF puma TO speed / 2", "(set-acceleration puma (/ speed 2))"},
    {"INITIALIZE puma", "(initialize puma)"},
    {"HALT puma", "(halt puma)"},
    {"EMERGENCY STOP puma", "(emergency-stop puma)"},
    // Values, control flow and structure
    {"LET x = 1", "(let x 1)"},
    {"PRINT \"x = \", x, \" mm\"", "(print \"x = \" x \" mm\")"},
    {"PRINT \"say \\\"hi\\\" \\\\ bye\"", "(print \"say \\\"hi\\\" \\\\ bye\")"},
    {"IF x > 0 THEN\n  HALT puma\nEND IF", "(if (> x 0) ((halt puma)))"},
    {"IF x > 0 THEN\n  HALT puma\nELSE IF x < 0 THEN\n  HALT table\nELSE\n  PRINT x\nEND IF",
     "(if (> x 0) ((halt puma)) :elseif (< x 0) ((halt table)) :else ((print x)))"},
    {"IF a = 1 THEN\nELSE\nEND IF", "(if (= a 1) () :else ())"},
    {"REPEAT 3 TIMES\n  PERFORM pick\nEND REPEAT", "(repeat 3 ((perform pick)))"},
    {"FOR i FROM 1 TO 10\n  PRINT i\nEND FOR", "(for i 1 10 ((print i)))"},
    {"FOR i FROM 10 TO 0 STEP -2\nEND FOR", "(for i 10 0 :step -2 ())"},
    {"WHILE z OF start < 100\n  SHIFT start BY (0, 0, 1, 0, 0, 0)\nEND WHILE",
     "(while (< (of z start) 100) ((shift start (vector 0 0 1 0 0 0))))"},
    {"TASK pick\n  MOVE puma TO stack\nEND TASK\nPERFORM pick", "(task pick ((move puma :to stack)))\n(perform pick)"},
    {"ABORT \"gripper did not close\"", "(abort \"gripper did not close\")"},
    {"WAIT 0.5 SECONDS", "(wait 0.5)"},
    // Simulation statements
    {"SIMULATE MEASUREMENT NOISE OF force AS (0,0,0,2,0,0)", "(simulate-measurement-noise force (vector 0 0 0 2 0 0))"},
    {"SIMULATE SYSTEM NOISE AT hole AS (0.1, 0.1, 0, 0, 0, 0)", "(simulate-system-noise hole (vector 0.1 0.1 0 0 0 0))"},
    {"SIMULATE SYSTEM NOISE AT hole AS (1,1,0,0,0,0) WITH MEAN (0.01,0,0,0,0,0)",
     "(simulate-system-noise hole (vector 1 1 0 0 0 0) :mean (vector 0.01 0 0 0 0 0))"},
    {"SIMULATE ACTUATOR NOISE OF puma AS (0.2,0.2,0.2,0,0,0)", "(simulate-actuator-noise puma (vector 0.2 0.2 0.2 0 0 0))"},
    {"SIMULATE OFFSET OF hole AS (1.5,0,0,0,0,0)", "(simulate-offset hole (vector 1.5 0 0 0 0 0))"},
    {"SIMULATE FAILURE OF camera", "(simulate-failure camera)"},
    {"SIMULATE RECOVERY OF camera", "(simulate-recovery camera)"},
    // Guarded motion, safety levels and error recovery (language.md, issue 14)
    {"MOVE puma BY (0, 0, -20, 0, 0, 0) UNTIL zerror OF ircc > 5",
     "(move puma :by (vector 0 0 -20 0 0 0) :until (> (of zerror ircc) 5))"},
    {"MOVE puma TO hole UNTIL fz OF force > 5 AND\n  x OF puma < 3", "(move puma :to hole :until (and (> (of fz force) 5) (< (of x puma) 3)))"},
    {"MOVE puma TO peg INDEXED BY peg_index UNTIL a > 1", "(move puma :to peg :indexed-by peg_index :until (> a 1))"},
    {"MOVE puma STRAIGHT TO hole UNTIL NOT a = 1", "(move puma :straight :to hole :until (not (= a 1)))"},
    {"move puma straight to hole in 4 steps until a > 1", "(move puma :straight :to hole :steps 4 :until (> a 1))"},
    {"SAFETY WHEN fz OF force > 50\n  MOVE puma TO hole\nEND SAFETY", "(safety (> (of fz force) 50) ((move puma :to hole)))"},
    {"TRY\n  HALT puma\nON GUARD, servo\n  PRINT FAULT KIND, \": \", fault message\n  RETRY AT MOST 2 TIMES\nON ANY\n  RAISE\nEND TRY",
     "(try ((halt puma)) :on guard servo ((print fault-kind \": \" fault-message) (retry 2)) :on any ((raise)))"},
    {"TRY\nON reading, conflict, device, safety\nEnd Try", "(try () :on reading conflict device safety ())"},
    {"TRY\n  IF a = 1 THEN HALT puma END IF\nON ANY\n  HALT table\nEND TRY", "(try ((if (= a 1) ((halt puma)))) :on any ((halt table)))"},
    {"LET fault = 1\nPRINT fault", "(let fault 1)\n(print fault)"},
    // SEARCH (language.md): the pattern, MM optional, several attributes, UNTIL, the fault kind
    {"SEARCH puma AROUND hole IN SPIRAL WITHIN 30 MM STEP 5 MM FOR xerror OF ircc, yerror OF ircc",
     "(search puma :around hole :spiral 30 5 :for xerror ircc yerror ircc)"},
    {"search puma around hole in raster within r step r / 4 for xerror of ircc until zerror of ircc < 5",
     "(search puma :around hole :raster r (/ r 4) :for xerror ircc :until (< (of zerror ircc) 5))"},
    {"SEARCH puma AROUND hole IN SPIRAL WITHIN 3 STEP 1 FOR xerror OF ircc,\n  yerror OF ircc",
     "(search puma :around hole :spiral 3 1 :for xerror ircc yerror ircc)"},
    {"LET mm = 2\nSEARCH puma AROUND hole IN SPIRAL WITHIN mm MM STEP mm FOR xerror OF ircc",
     "(let mm 2)\n(search puma :around hole :spiral mm mm :for xerror ircc)"},
    {"TRY\nON search, any\nEND TRY", "(try () :on search any ())"},
    {"SIMULATE CONTACT OF zerror OF ircc AT hole", "(simulate-contact zerror ircc hole)"},
    {"TASK place(row, col)\n  PRINT row\nEND TASK\nPERFORM place(1, x OF hole + 2)",
     "(task place :parameters row col ((print row)))\n(perform place 1 (+ (of x hole) 2))"},
    {"TASK t (a,\n  b)\nEND TASK", "(task t :parameters a b ())"},
    {"PRINT x WITH 2 DECIMALS, y WIDTH 8, z WITH n DECIMALS WIDTH w + 1",
     "(print (format x :decimals 2) (format y :width 8) (format z :decimals n :width (+ w 1)))"},
    // Blocks on one line (language.md, *Simulation statements*)
    {"IF cycle = 25 THEN SIMULATE MEASUREMENT NOISE OF force AS (0,0,0,2,0,0) END IF",
     "(if (= cycle 25) ((simulate-measurement-noise force (vector 0 0 0 2 0 0))))"},
    {"IF a THEN HALT puma ELSE HALT table END IF", "(if a ((halt puma)) :else ((halt table)))"},
    {"REPEAT 2 TIMES HALT puma END REPEAT", "(repeat 2 ((halt puma)))"},
    // Keywords as device, state, sensor and attribute names
    {"MOVE puma TO end", "(move puma :to end)"},
    {"TEACH start AS (1,2,3,4,5,6)\nTEACH stack AS (1,2,3,4,5,6)\nTEACH safe AS (1,2,3,4,5,6)\nTEACH open AS (1,2,3,4,5,6)",
     "(teach start (vector 1 2 3 4 5 6))\n(teach stack (vector 1 2 3 4 5 6))\n(teach safe (vector 1 2 3 4 5 6))\n"
     "(teach open (vector 1 2 3 4 5 6))"},
    {"MOVE to TO achieving ACHIEVING 1 IN in OF of", "(move to :to achieving :achieving (in 1 in of))"},
    {"IF cycle = 1 THEN MOVE puma TO end END IF", "(if (= cycle 1) ((move puma :to end)))"},
    {"MOVE puma TO end.int", "(move puma :to end.int)"},
    {"LET speed = 3\nLET offset = error", "(let speed 3)\n(let offset error)"},
    // Expressions
    {"LET x = 30 + -5.0 - .2 * 1e-3 / +4", "(let x (- (+ 30 -5) (/ (* 0.2 0.001) 4)))"},
    {"LET x = a - b - c", "(let x (- (- a b) c))"},
    {"LET x = a-b - c", "(let x (- a-b c))"},
    {"LET x = (a + b) * -(c)", "(let x (* (+ a b) (neg c)))"},
    {"LET x = abs(a) + sqrt(2) + min(a, b) + max(a, b, c) + floor(a) + round(b)",
     "(let x (+ (+ (+ (+ (+ (abs a) (sqrt 2)) (min a b)) (max a b c)) (floor a)) (round b)))"},
    {"LET x = angle OF force * 2", "(let x (* (of angle force) 2))"},
    {"IF a = 1 OR b <> 2 AND NOT c <= 3 THEN\nEND IF", "(if (or (= a 1) (and (<> b 2) (not (<= c 3)))) ())"},
    {"IF a < 1 OR a >= 2 OR a > 3 THEN\nEND IF", "(if (or (or (< a 1) (>= a 2)) (> a 3)) ())"},
    {"IF (a > 1) AND (b < 2) THEN\nEND IF", "(if (and (> a 1) (< b 2)) ())"},
    {"IF NOT NOT a THEN\nEND IF", "(if (not (not a)) ())"},
    {"LET v = (1, 2)", "(let v (vector 1 2))"},
    {"LET x = --3", "(let x 3)"},
    // Layout: comments, blank lines, continuation after `,` `(` and AND, CRLF
    {"# a comment\n\n   HALT puma   # trailing\n\n", "(halt puma)"},
    {"MOVE robot TO newpoint ACHIEVING 50 IN x-cofg OF camera AND\n    50 IN y-cofg OF camera",
     "(move robot :to newpoint :achieving (in 50 x-cofg camera) (in 50 y-cofg camera))"},
    {"TEACH start AS (\n  0, 0, 50,\n  0, 0, 0)", "(teach start (vector 0 0 50 0 0 0))"},
    {"PRINT \"a\",  # first\n  \"b\"", "(print \"a\" \"b\")"},
    {"IF a AND\n   b THEN\nEND IF", "(if (and a b) ())"},
    {"FEED-FORWARD ERROR BETWEEN btow OF camera AND\n 128 TO start", "(feed-forward btow camera 128 start)"},
    {"HALT puma\r\nHALT table\r\n", "(halt puma)\n(halt table)"},
    {"PRINT \"50 # not a comment\" # a comment", "(print \"50 # not a comment\")"},
    {"\tHALT puma", "(halt puma)"},
    {"HALT puma", "(halt puma)"},
    {"", ""},
};
// clang-format on

enum class Case { as_written, upper, lower, mixed };

// The program in another case, outside strings and comments (which keep their case).
std::string recased(std::string text, Case c) {
  bool in_string = false;
  bool escaped = false;
  bool in_comment = false;
  bool up = true;
  for (char& ch : text) {
    if (in_comment) {
      in_comment = ch != '\n';
      continue;
    }
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (ch == '\\') {
        escaped = true;
      } else if (ch == '"') {
        in_string = false;
      }
      continue;
    }
    if (ch == '"') {
      in_string = true;
      continue;
    }
    if (ch == '#') {
      in_comment = true;
      continue;
    }
    const bool letter = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z');
    if (!letter) continue;
    const auto to_upper = [&] { ch = static_cast<char>(ch >= 'a' ? ch - 'a' + 'A' : ch); };
    const auto to_lower = [&] { ch = static_cast<char>(ch <= 'Z' ? ch - 'A' + 'a' : ch); };
    switch (c) {
      case Case::as_written:
        break;
      case Case::upper:
        to_upper();
        break;
      case Case::lower:
        to_lower();
        break;
      case Case::mixed:
        up ? to_upper() : to_lower();
        up = !up;
        break;
    }
  }
  return text;
}

std::string diagnostics_text(const ParseResult& result) { return test::listing(result.diagnostics); }

}  // namespace

TEST_CASE("every statement form parses to its syntax tree in upper, lower and mixed case", "[parse]") {
  const Accepted& example = GENERATE(from_range(accepted));
  const Case c = GENERATE(Case::as_written, Case::upper, Case::lower, Case::mixed);
  const std::string source = recased(example.source, c);
  INFO(source);
  const ParseResult result = parse(source, "accept.slp");
  CHECK(diagnostics_text(result).empty());
  CHECK(dump(result.program.statements) == example.ast);
}

TEST_CASE("a name keeps its spelling and gets a lower-case key", "[parse]") {
  const ParseResult result = parse("MOVE Puma TO START", "names.slp");
  REQUIRE(result.diagnostics.empty());
  const auto& move = std::get<MoveStatement>(result.program.statements.at(0).node);
  CHECK(move.actuator.spelling == "Puma");
  CHECK(move.actuator.key == "puma");
  REQUIRE(move.target.has_value());
  CHECK(move.target->spelling == "START");
  CHECK(move.target->key == "start");
}

TEST_CASE("nodes carry the range of the text they were read from", "[parse]") {
  const ParseResult result =
      parse("HALT puma\n  LET x = a + 20 * b   # c\nPRINT \"hi\", x OF start", "ranges.slp");
  REQUIRE(result.diagnostics.empty());
  const Block& program = result.program.statements;
  REQUIRE(program.size() == 3);
  CHECK(*program[0].range.file == "ranges.slp");
  CHECK(program[1].range.begin.line == 2);
  CHECK(program[1].range.begin.column == 3);
  CHECK(program[1].range.end.line == 2);
  CHECK(program[1].range.end.column == 21);  // after `b`, before the blanks and the comment
  const auto& let = std::get<LetStatement>(program[1].node);
  CHECK(let.variable.range.begin.column == 7);
  CHECK(let.variable.range.end.column == 8);
  CHECK(let.value.range.begin.column == 11);
  CHECK(let.value.range.end.column == 21);
  const auto& sum = std::get<BinaryExpression>(let.value.node);
  CHECK(sum.operator_range.begin.column == 13);
  CHECK(sum.operator_range.end.column == 14);
  CHECK(sum.right->range.begin.column == 15);
  const auto& print = std::get<PrintStatement>(program[2].node);
  REQUIRE(print.items.size() == 2);
  CHECK(std::get<StringLiteral>(print.items[0]).value == "hi");
  CHECK(std::get<StringLiteral>(print.items[0]).range.begin.column == 7);
  const Expression& of = std::get<Expression>(print.items[1]);
  CHECK(of.range.begin.column == 13);
  CHECK(of.range.end.column == 23);
}

TEST_CASE("a block statement's range spans its END", "[parse]") {
  const ParseResult result = parse("IF a THEN\n  HALT puma\nEND IF\n", "blocks.slp");
  REQUIRE(result.diagnostics.empty());
  const Statement& if_statement = result.program.statements.at(0);
  CHECK(if_statement.range.begin.line == 1);
  CHECK(if_statement.range.end.line == 3);
  CHECK(if_statement.range.end.column == 7);
  const auto& body = std::get<IfStatement>(if_statement.node).branches.at(0).body;
  CHECK(body.at(0).range.begin.line == 2);
  CHECK(body.at(0).range.begin.column == 3);
}

TEST_CASE("a signed number is one literal and a grouped expression keeps its parentheses", "[parse]") {
  const ParseResult result = parse("LET x = -5.0\nLET y = (a)", "numbers.slp");
  REQUIRE(result.diagnostics.empty());
  const auto& x = std::get<LetStatement>(result.program.statements.at(0).node).value;
  REQUIRE(std::holds_alternative<NumberLiteral>(x.node));
  CHECK(std::get<NumberLiteral>(x.node).value == -5.0);
  CHECK(x.range.begin.column == 9);
  const auto& y = std::get<LetStatement>(result.program.statements.at(1).node).value;
  CHECK(std::holds_alternative<VariableExpression>(y.node));
  CHECK(y.range.begin.column == 9);
  CHECK(y.range.end.column == 12);
}

TEST_CASE("parse keeps no state between calls", "[parse]") {
  const ParseResult bad = parse("MOVE puma TOO start", "one.slp");
  CHECK(bad.diagnostics.size() == 1);
  const ParseResult good = parse("MOVE puma TO start", "two.slp");
  CHECK(good.diagnostics.empty());
  CHECK(dump(good.program.statements) == "(move puma :to start)");
}

TEST_CASE("a lone expression parses with positions in its own source", "[parse]") {
  const SourceFile size_function("camera.sensor:4", "error / 10");
  const ExpressionResult result = parse_expression(size_function);
  REQUIRE(result.diagnostics.empty());
  REQUIRE(result.expression.has_value());
  CHECK(dump(*result.expression) == "(/ error 10)");
  CHECK(result.expression->range.begin.column == 1);
  CHECK(result.expression->range.end.column == 11);

  const SourceFile bad("camera.sensor:4", "error /");
  const ExpressionResult failed = parse_expression(bad);
  CHECK_FALSE(failed.expression.has_value());
  REQUIRE(failed.diagnostics.size() == 1);
  CHECK(failed.diagnostics[0].message == "expected an expression after `/`, found the end of the file");
  CHECK(failed.diagnostics[0].range.begin.column == 8);

  const SourceFile trailing("camera.sensor:4", "error 10");
  const ExpressionResult extra = parse_expression(trailing);
  REQUIRE(extra.diagnostics.size() == 1);
  CHECK(extra.diagnostics[0].message == "expected the end of the expression after `error`, found `10`");
}

TEST_CASE("reserved keywords are the words that start statements or stand next to expressions", "[parse]") {
  for (const char* word :
       {"move", "end", "to", "and", "then", "if", "of", "in", "not", "abs", "min", "step", "feed-forward"}) {
    INFO(word);
    CHECK(is_keyword(word));
  }
  for (const char* word : {"speed", "offset", "error", "noise", "position", "cycle", "x", "start", "puma"}) {
    INFO(word);
    CHECK_FALSE(is_keyword(word));
  }
}

}  // namespace slp
