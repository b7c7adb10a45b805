// Programs that do not parse: each malformed program's first error, with its message and its
// line:column, and how many errors the file has. Then files with several errors, which are all
// reported in source order, and nesting too deep for the stack.

#include <algorithm>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "grammar/parse.hpp"
#include "test_support.hpp"

namespace slp {

namespace {

struct Rejected {
  const char* source;
  int line;
  int column;
  const char* message;
  std::size_t errors;  // how many the whole file has
};

// clang-format off
const std::vector<Rejected> rejected = {
    {"MOVE puma TOO start", 1, 11, "expected `TO`, `ACHIEVING`, `BY` or `STRAIGHT` after the actuator name `puma`, found `TOO`", 1},
    {"MOVE", 1, 5, "expected an actuator's name after `MOVE`, found the end of the file", 1},
    {"MOVE puma", 1, 10, "expected `TO`, `ACHIEVING`, `BY` or `STRAIGHT` after the actuator name `puma`, found the end of the file", 1},
    {"MOVE puma TO", 1, 13, "expected a state's name after `TO`, found the end of the file", 1},
    {"MOVE puma TO start ACHEIVING 30 IN angle OF force", 1, 20, "expected `ACHIEVING`, `UNTIL`, `INDEXED BY` or the end of the statement after the state `start`, found `ACHEIVING`", 1},
    {"MOVE puma TO start ACHIEVING", 1, 29, "expected a condition such as `30 IN angle OF force` after `ACHIEVING`, found the end of the file", 1},
    {"MOVE puma TO start ACHIEVING 30", 1, 32, "expected `IN` after the condition's value `30`, found the end of the file", 1},
    {"MOVE puma TO start ACHIEVING 30 IN", 1, 35, "expected an attribute's name after `IN`, found the end of the file", 1},
    {"MOVE puma TO start ACHIEVING 30 IN angle", 1, 41, "expected `OF` after `angle`, found the end of the file", 1},
    {"MOVE puma TO start ACHIEVING 30 IN angle OF", 1, 44, "expected a sensor's name after `OF`, found the end of the file", 1},
    {"MOVE puma TO start ACHIEVING 30 IN angle force", 1, 42, "expected `OF` after `angle`, found `force`", 1},
    {"MOVE puma TO start ACHIEVING 30 IN angle OF force AND", 1, 54, "expected another condition after `AND`, found the end of the file", 1},
    {"MOVE puma TO start ACHIEVING 30 IN angle OF force 40 IN tilt OF force", 1, 51, "expected `AND` and another condition, or the end of the statement, after the sensor `force`, found `40`", 1},
    {"MOVE puma TO start INDEXED peg", 1, 28, "expected `BY` after `INDEXED`, found `peg`", 1},
    {"MOVE puma TO start INDEXED BY", 1, 30, "expected the offset state's name after `BY`, found the end of the file", 1},
    {"MOVE puma TO start INDEXED BY peg extra", 1, 35, "expected `ACHIEVING`, `UNTIL` or the end of the statement after the offset state `peg`, found `extra`", 1},
    {"MOVE puma STRAIGHT start", 1, 20, "expected `TO` after `STRAIGHT`, found `start`", 1},
    {"MOVE puma STRAIGHT TO hole IN STEPS", 1, 31, "expected an expression after `IN`, found `STEPS`", 1},
    {"MOVE puma STRAIGHT TO hole IN 10", 1, 33, "expected `STEPS` after the number of steps `10`, found the end of the file", 1},
    {"MOVE puma STRAIGHT TO hole IN 10 STEPS now", 1, 40, "expected `ACHIEVING`, `UNTIL` or the end of the statement after `STEPS`, found `now`", 1},
    {"MOVE puma STRAIGHT TO hole INDEXED BY peg", 1, 28, "expected `IN`, `ACHIEVING`, `UNTIL` or the end of the statement after the state `hole`, found `INDEXED`", 1},
    {"MOVE puma BY", 1, 13, "expected a vector such as `(0, 0, 50, 0, 0, 0)` after `BY`, found the end of the file", 1},
    {"MOVE puma BY 5", 1, 14, "expected a vector such as `(0, 0, 50, 0, 0, 0)` after `BY`, found `5`", 1},
    {"MOVE puma BY (1, 2, 3) now", 1, 24, "expected `UNTIL` or the end of the statement after the vector, found `now`", 1},
    {"MOVE puma TO start ACHIEVING 30 IN angle OF force AND AND", 1, 55, "expected another condition after `AND`, found `AND`", 1},
    {"FEED-FORWARD BETWEEN btow OF camera AND 128 TO start", 1, 14, "expected `ERROR` after `FEED-FORWARD`, found `BETWEEN`", 1},
    {"FEED-FORWARD ERROR btow OF camera AND 128 TO start", 1, 20, "expected `BETWEEN` after `ERROR`, found `btow`", 1},
    {"FEED-FORWARD ERROR BETWEEN OF camera AND 128 TO start", 1, 28, "expected a name before `OF`", 1},
    {"FEED-FORWARD ERROR BETWEEN btow camera AND 128 TO start", 1, 33, "expected `OF` after `btow`, found `camera`", 1},
    {"FEED-FORWARD ERROR BETWEEN btow OF camera 128 TO start", 1, 43, "expected `AND` and the set-point after the sensor `camera`, found `128`", 1},
    {"FEED-FORWARD ERROR BETWEEN btow OF camera AND TO start", 1, 47, "expected an expression after `AND`, found `TO`", 1},
    {"FEED-FORWARD ERROR BETWEEN btow OF camera AND 128 start", 1, 51, "expected `,` and another attribute, or `TO` and a state, after the set-point `128`, found `start`", 1},
    {"FEED-FORWARD ERROR BETWEEN btow OF camera AND 128, 5 TO start", 1, 52, "expected another attribute of the sensor after `,` (`yerror OF ircc AND 0`), found `5`", 1},
    {"FEED-FORWARD ERROR BETWEEN btow OF camera AND 128, wtob camera AND 128 TO start", 1, 57, "expected `OF` after `wtob`, found `camera`", 1},
    {"FEED-FORWARD ERROR BETWEEN btow OF camera AND 128, wtob OF camera 128 TO start", 1, 67, "expected `AND` and the set-point after the sensor `camera`, found `128`", 1},
    {"FEED-FORWARD ERROR BETWEEN btow OF camera AND 128, wtob OF camera AND 128 start", 1, 75, "expected `,` and another attribute, or `TO` and a state, after the set-point `128`, found `start`", 1},
    {"FEED-FORWARD ERROR BETWEEN btow OF camera AND 128 TO", 1, 53, "expected a state's name after `TO`, found the end of the file", 1},
    {"USE", 1, 4, "expected `TASK`, `STATES` or `POSITIONS` after `USE`, found the end of the file", 1},
    {"USE TASKS \"a.task\"", 1, 5, "expected `TASK`, `STATES` or `POSITIONS` after `USE`, found `TASKS`", 1},
    {"USE TASK cell.task", 1, 10, "expected the file's path in quotes after `TASK`, found `cell.task`", 1},
    {"USE TASK \"a.task\" now", 1, 19, "expected the end of the statement after `\"a.task\"`, found `now`", 1},
    {"TEACH AS (1,2,3,4,5,6)", 1, 7, "expected a name before `AS`", 1},
    {"TEACH start (1,2,3,4,5,6)", 1, 13, "expected `AS` after `start`, found `(`", 1},
    {"TEACH start AS 1,2,3", 1, 16, "expected a vector such as `(0, 0, 50, 0, 0, 0)` after `AS`, found `1`", 1},
    {"TEACH start AS (1, 2, 3", 1, 24, "expected `,` or `)` after the component `3`, found the end of the file", 1},
    {"TEACH start AS (1, , 3)", 1, 20, "expected another component after `,`, found `,`", 1},
    {"TEACH start AS ()", 1, 17, "expected the vector's first component after `(`, found `)`", 1},
    {"DEFINE here POSITION OF puma", 1, 13, "expected `AS` after `here`, found `POSITION`", 1},
    {"DEFINE here AS POSITON OF puma", 1, 16, "expected `POSITION` after `AS`, found `POSITON`", 1},
    {"DEFINE here AS POSITION puma", 1, 25, "expected `OF` after `POSITION`, found `puma`", 1},
    {"DEFINE here AS POSITION OF", 1, 27, "expected an actuator's name after `OF`, found the end of the file", 1},
    {"SHIFT start (1,2,3,4,5,6)", 1, 13, "expected `BY` after `start`, found `(`", 1},
    {"SHIFT start BY", 1, 15, "expected a vector such as `(0, 0, 50, 0, 0, 0)` after `BY`, found the end of the file", 1},
    {"INDEX stack peg", 1, 13, "expected `BY` after `stack`, found `peg`", 1},
    {"INDEX stack BY", 1, 15, "expected the offset state's name after `BY`, found the end of the file", 1},
    {"SET puma TO 50", 1, 5, "expected `SPEED`, `ACCELERATION` or an output (`valve OF gripper`) after `SET`, found `puma`", 1},
    {"SET SPEED puma TO 50", 1, 11, "expected `OF` after `SPEED`, found `puma`", 1},
    {"SET SPEED OF puma 50", 1, 19, "expected `TO` and a percentage after the actuator name `puma`, found `50`", 1},
    {"SET SPEED OF puma TO", 1, 21, "expected an expression after `TO`, found the end of the file", 1},
    {"SET ACCELERATION OF TO 5", 1, 21, "expected a name before `TO`", 1},
    {"INITIALIZE", 1, 11, "expected an actuator's name after `INITIALIZE`, found the end of the file", 1},
    {"HALT", 1, 5, "expected an actuator's name after `HALT`, found the end of the file", 1},
    {"HALT puma table", 1, 11, "expected the end of the statement after `puma`, found `table`", 1},
    {"EMERGENCY puma", 1, 11, "expected `STOP` after `EMERGENCY`, found `puma`", 1},
    {"EMERGENCY STOP", 1, 15, "expected an actuator's name after `STOP`, found the end of the file", 1},
    {"LET = 3", 1, 5, "expected a variable's name after `LET`, found `=`", 1},
    {"LET x 3", 1, 7, "expected `=` after the variable `x`, found `3`", 1},
    {"LET x =", 1, 8, "expected an expression after `=`, found the end of the file", 1},
    {"LET x = 3 4", 1, 11, "expected the end of the statement after `3`, found `4`", 1},
    {"LET end = 3", 1, 5, "`end` is a keyword and cannot name a variable", 1},
    {"LET to = 3", 1, 5, "`to` is a keyword and cannot name a variable", 1},
    {"LET x = 1 +", 1, 12, "expected an expression after `+`, found the end of the file", 1},
    {"LET x = 2 *", 1, 12, "expected an expression after `*`, found the end of the file", 1},
    {"LET x = (1 + 2", 1, 15, "expected `,` or `)` after `2`, found the end of the file", 1},
    {"LET x = (1 2)", 1, 12, "expected `,` or `)` after `1`, found `2`", 1},
    {"LET x = ()", 1, 10, "expected an expression after `(`, found `)`", 1},
    {"LET x = foo(1)", 1, 9, "`foo` is not a function; the functions are `abs`, `sqrt`, `min`, `max`, `floor` and `round`", 1},
    {"LET x = abs()", 1, 13, "expected the function's argument after `(`, found `)`", 1},
    {"LET x = abs(1, 2)", 1, 9, "`abs` takes one argument, not 2", 1},
    {"LET x = min(1)", 1, 9, "`min` takes two or more arguments, not 1", 1},
    {"LET x = a OF", 1, 13, "expected a sensor's or a state's name after `OF`, found the end of the file", 1},
    {"LET x = a > 1", 1, 11, "expected the end of the statement after `a`, found `>`", 1},
    {"LET x = 1e999", 1, 9, "the number `1e999` is out of range", 1},
    {"LET x = - ", 1, 11, "expected an expression after `-`, found the end of the file", 1},
    {"PRINT", 1, 6, "expected a string or an expression after `PRINT`, found the end of the file", 1},
    {"PRINT \"a\",", 1, 11, "expected a string or an expression after `,`, found the end of the file", 1},
    {"PRINT \"unterminated", 1, 20, "expected `\"` to close the string before the end of the file", 1},
    {"PRINT \"bad \\n\"", 1, 13, "expected `\"` or `\\` after a backslash in a string, found `n`", 1},
    {"PRINT \"a\" \"b\"", 1, 11, "expected the end of the statement after `\"a\"`, found a string", 1},
    {"ABORT", 1, 6, "expected the message in quotes after `ABORT`, found the end of the file", 1},
    {"ABORT stop", 1, 7, "expected the message in quotes after `ABORT`, found `stop`", 1},
    {"WAIT 3", 1, 7, "expected `SECONDS` after the time `3`, found the end of the file", 1},
    {"WAIT SECONDS", 1, 6, "expected an expression after `WAIT`, found `SECONDS`", 1},
    {"PERFORM", 1, 8, "expected a task's name after `PERFORM`, found the end of the file", 1},
    {"PERFORM end", 1, 9, "`end` is a keyword and cannot name a task", 1},
    {"IF x > 0\n  HALT puma\nEND IF", 1, 9, "expected `THEN` after the test `0`, found the end of the line", 1},
    {"IF THEN\nEND IF", 1, 4, "expected a test such as `x > 0` after `IF`, found `THEN`", 1},
    {"IF x > THEN\nEND IF", 1, 8, "expected an expression after `>`, found `THEN`", 1},
    {"IF x = = 1 THEN\nEND IF", 1, 8, "expected an expression after `=`, found `=`", 1},
    {"IF x > 1 AND THEN\nEND IF", 1, 14, "expected a test after `AND`, found `THEN`", 1},
    {"IF NOT THEN\nEND IF", 1, 8, "expected a test after `NOT`, found `THEN`", 1},
    {"IF x OR THEN\nEND IF", 1, 9, "expected a test after `OR`, found `THEN`", 1},
    {"IF x > 0 THEN\n  HALT puma", 2, 12, "`IF` at 1:1 has no `END IF`", 1},
    {"IF x > 0 THEN\n  HALT puma\nEND FOR", 3, 1, "`IF` at 1:1 has no `END IF`", 2},
    {"REPEAT TIMES\nEND REPEAT", 1, 8, "expected an expression after `REPEAT`, found `TIMES`", 1},
    {"REPEAT 3\nEND REPEAT", 1, 9, "expected `TIMES` after the count `3`, found the end of the line", 1},
    {"REPEAT 3 TIMES\n  HALT puma", 2, 12, "`REPEAT` at 1:1 has no `END REPEAT`", 1},
    {"FOR FROM 1 TO 3\nEND FOR", 1, 5, "expected a variable's name after `FOR`, found `FROM`", 1},
    {"FOR i 1 TO 3\nEND FOR", 1, 7, "expected `FROM` after `i`, found `1`", 1},
    {"FOR i FROM TO 3\nEND FOR", 1, 12, "expected an expression after `FROM`, found `TO`", 1},
    {"FOR i FROM 1 3\nEND FOR", 1, 14, "expected `TO` after the first value `1`, found `3`", 1},
    {"FOR i FROM 1 TO\nEND FOR", 1, 16, "expected an expression after `TO`, found the end of the line", 1},
    {"FOR i FROM 1 TO 3 STEP\nEND FOR", 1, 23, "expected an expression after `STEP`, found the end of the line", 1},
    {"FOR end FROM 1 TO 3\nEND FOR", 1, 5, "`end` is a keyword and cannot name a variable", 1},
    {"FOR i FROM 1 TO 3\n  HALT puma", 2, 12, "`FOR` at 1:1 has no `END FOR`", 1},
    {"WHILE\nEND WHILE", 1, 6, "expected a test such as `x > 0` after `WHILE`, found the end of the line", 1},
    {"WHILE x < 3\n  HALT puma", 2, 12, "`WHILE` at 1:1 has no `END WHILE`", 1},
    {"TASK\nEND TASK", 1, 5, "expected a task's name after `TASK`, found the end of the line", 1},
    {"TASK if\nEND TASK", 1, 6, "`if` is a keyword and cannot name a task", 1},
    {"TASK pick\n  HALT puma", 2, 12, "`TASK` at 1:1 has no `END TASK`", 1},
    {"IF a THEN\n  TASK inner\n  END TASK\nEND IF", 2, 3, "a `TASK` can only be defined at the top level of a program, not inside a block", 1},
    {"END IF", 1, 1, "`END IF` without a matching `IF`", 1},
    {"END REPEAT", 1, 1, "`END REPEAT` without a matching `REPEAT`", 1},
    {"END FOR", 1, 1, "`END FOR` without a matching `FOR`", 1},
    {"END WHILE", 1, 1, "`END WHILE` without a matching `WHILE`", 1},
    {"END TASK", 1, 1, "`END TASK` without a matching `TASK`", 1},
    {"ELSE", 1, 1, "`ELSE` without a matching `IF`", 1},
    {"END", 1, 4, "expected `INDEXING`, `IF`, `REPEAT`, `FOR`, `WHILE`, `TASK`, `TRY` or `SAFETY` after `END`, found the end of the file", 1},
    {"END INDEXING", 1, 13, "expected a state's name after `INDEXING`, found the end of the file", 1},
    {"END foo", 1, 5, "expected `INDEXING`, `IF`, `REPEAT`, `FOR`, `WHILE`, `TASK`, `TRY` or `SAFETY` after `END`, found `foo`", 1},
    {"SIMULATE", 1, 9, "expected `MEASUREMENT NOISE`, `SYSTEM NOISE`, `ACTUATOR NOISE`, `OFFSET`, `FAILURE`, `RECOVERY`, `CONTACT` or `INPUT` after `SIMULATE`, found the end of the file", 1},
    {"SIMULATE NOISE OF force AS (1,2,3,4,5,6)", 1, 10, "expected `MEASUREMENT NOISE`, `SYSTEM NOISE`, `ACTUATOR NOISE`, `OFFSET`, `FAILURE`, `RECOVERY`, `CONTACT` or `INPUT` after `SIMULATE`, found `NOISE`", 1},
    {"SIMULATE MEASUREMENT OF force AS (1,2,3,4,5,6)", 1, 22, "expected `NOISE` after `MEASUREMENT`, found `OF`", 1},
    {"SIMULATE MEASUREMENT NOISE force AS (1,2,3,4,5,6)", 1, 28, "expected `OF` after `NOISE`, found `force`", 1},
    {"SIMULATE MEASUREMENT NOISE OF force (1,2,3,4,5,6)", 1, 37, "expected `AS` after `force`, found `(`", 1},
    {"SIMULATE MEASUREMENT NOISE OF force AS", 1, 39, "expected a vector such as `(0, 0, 50, 0, 0, 0)` after `AS`, found the end of the file", 1},
    {"SIMULATE SYSTEM NOISE OF hole AS (1,2,3,4,5,6)", 1, 23, "expected `AT` after `NOISE`, found `OF`", 1},
    {"SIMULATE SYSTEM NOISE AT hole AS (1,2,3,4,5,6) WITH (1,2,3,4,5,6)", 1, 53, "expected `MEAN` after `WITH`, found `(`", 1},
    {"SIMULATE SYSTEM NOISE AT hole AS (1,2,3,4,5,6) WITH MEAN", 1, 57, "expected a vector such as `(0, 0, 50, 0, 0, 0)` after `MEAN`, found the end of the file", 1},
    {"SIMULATE SYSTEM NOISE AT hole AS (1,2,3,4,5,6) MEAN (1,2,3,4,5,6)", 1, 48, "expected `WITH MEAN` or the end of the statement after the vector, found `MEAN`", 1},
    {"SIMULATE ACTUATOR NOISE puma AS (1,2,3,4,5,6)", 1, 25, "expected `OF` after `NOISE`, found `puma`", 1},
    {"SIMULATE OFFSET hole AS (1,2,3,4,5,6)", 1, 17, "expected `OF` after `OFFSET`, found `hole`", 1},
    {"SIMULATE FAILURE camera", 1, 18, "expected `OF` after `FAILURE`, found `camera`", 1},
    {"SIMULATE RECOVERY OF", 1, 21, "expected a sensor's name after `OF`, found the end of the file", 1},
    {"SIMULATE FAILURE OF camera now", 1, 28, "expected the end of the statement after `camera`, found `now`", 1},
    {"MOVE puma BY (0,0,1,0,0,0) UNTIL", 1, 33, "expected a test such as `zerror OF ircc > 5` after `UNTIL`, found the end of the file", 1},
    {"MOVE puma TO hole UNTIL a > 1 ACHIEVING 1 IN b OF c", 1, 31, "expected the end of the statement after the test, found `ACHIEVING`", 1},
    {"MOVE puma ACHIEVING 1 IN b OF c UNTIL a > 1", 1, 33, "expected `AND` and another condition, or the end of the statement, after the sensor `c`, found `UNTIL`", 1},
    {"TRY now\nON ANY\nEND TRY", 1, 5, "expected the end of the line after `TRY`: its body begins on the next line, found `now`", 1},
    {"TRY\nON\nEND TRY", 2, 3, "expected a fault kind (`SERVO`, `READING`, `CONFLICT`, `DEVICE`, `GUARD`, `SAFETY`, `SEARCH`, `TIMEOUT` or `ANY`) after `ON`, found the end of the line", 1},
    {"TRY\nON GUARD, 5\nEND TRY", 2, 11, "expected another fault kind after `,`, found `5`", 1},
    {"TRY\nON GUARD SERVO\nEND TRY", 2, 10, "expected `,` and another fault kind, or the end of the line, after `GUARD`, found `SERVO`", 1},
    {"TRY\nON ANY\n  RETRY 2 TIMES\nEND TRY", 3, 9, "expected `AT` after `RETRY`, found `2`", 1},
    {"TRY\nON ANY\n  RETRY AT MOST TIMES\nEND TRY", 3, 17, "expected the number of retries after `MOST`, found `TIMES`", 1},
    {"TRY\nON ANY\n  RAISE it\nEND TRY", 3, 9, "expected the end of the statement after `RAISE`, found `it`", 1},
    {"ON GUARD", 1, 1, "`ON` without a matching `TRY`", 1},
    {"END TRY", 1, 1, "`END TRY` without a matching `TRY`", 1},
    {"SAFETY fz OF force > 5\nEND SAFETY", 1, 8, "expected `WHEN` after `SAFETY`, found `fz`", 1},
    {"SAFETY WHEN\nEND SAFETY", 1, 12, "expected a test such as `x > 0` after `WHEN`, found the end of the line", 1},
    {"TRY\nON ANY\n", 3, 1, "`TRY` at 1:1 has no `END TRY`", 1},
    {"SIMULATE CONTACT OF zerror OF ircc hole", 1, 36, "expected `AT` after `ircc`, found `hole`", 1},
    {"PERFORM place(1 2)", 1, 17, "expected `,` or `)` after the argument `1`, found `2`", 1},
    {"PERFORM place()", 1, 15, "expected the task's first argument after `(`, found `)`", 1},
    {"TASK place(row col)\nEND TASK", 1, 16, "expected `,` or `)` after the parameter `row`, found `col`", 1},
    {"TASK place(1)\nEND TASK", 1, 12, "expected a parameter's name after `(`, found `1`", 1},
    {"TASK place(end)\nEND TASK", 1, 12, "`end` is a keyword and cannot name a variable", 1},
    {"PRINT x WITH 2", 1, 15, "expected `DECIMALS` after the number of decimals `2`, found the end of the file", 1},
    {"PRINT x WIDTH", 1, 14, "expected the width in characters after `WIDTH`, found the end of the file", 1},
    {"MOVEE puma TO start", 1, 1, "expected a statement, found `MOVEE`", 1},
    {"x = 3", 1, 1, "expected a statement, found `x`", 1},
    {"42", 1, 1, "expected a statement, found `42`", 1},
    {"(1, 2)", 1, 1, "expected a statement, found `(`", 1},
    {"puma TO start", 1, 1, "expected a statement, found `puma`", 1},
    {"HALT puma )", 1, 11, "expected the end of the statement after `puma`, found `)`", 1},
    {"@HALT puma", 1, 1, "expected a statement, found `@`", 1},
    {"move puma too start", 1, 11, "expected `TO`, `ACHIEVING`, `BY` or `STRAIGHT` after the actuator name `puma`, found `too`", 1},
    {"HALT puma # fine\nHALT", 2, 5, "expected an actuator's name after `HALT`, found the end of the file", 1},
    // Characters outside ASCII (language.md, *Names*): one error that says what the character is.
    {"LET l\xC3\xA4nge = 5", 1, 6, "names are ASCII letters, digits, underscores, `-` and `.`; `\xC3\xA4` in `l\xC3\xA4nge` is not allowed", 1},
    {"PRINT gr\xC3\xB6\xC3\x9F" "e", 1, 9, "names are ASCII letters, digits, underscores, `-` and `.`; `\xC3\xB6` in `gr\xC3\xB6\xC3\x9F" "e` is not allowed", 1},
    {"\xC3\xA4rger = 1", 1, 1, "names are ASCII letters, digits, underscores, `-` and `.`; `\xC3\xA4` in `\xC3\xA4rger` is not allowed", 1},
    {"MOVE p\xC3\xBCma TO start", 1, 7, "names are ASCII letters, digits, underscores, `-` and `.`; `\xC3\xBC` in `p\xC3\xBCma` is not allowed", 1},
    {"LET x = 5 \xE2\x80\x93 3", 1, 11, "`\xE2\x80\x93` is an en dash, not `-`; write `-`", 1},
    {"LET x = \xE2\x80\x94" "3", 1, 9, "`\xE2\x80\x94` is an em dash, not `-`; write `-`", 1},
    {"LET x = \xE2\x88\x92" "3", 1, 9, "`\xE2\x88\x92` is the Unicode minus sign, not `-`; write `-`", 1},
    {"PRINT \xE2\x80\x9Chi\xE2\x80\x9D", 1, 7, "`\xE2\x80\x9C` is a typographic quote, not `\"`; write `\"`", 1},
    {"PRINT 2 \xC3\x97 3", 1, 9, "`\xC3\x97` is the multiplication sign, not `*`; write `*`", 1},
    // Other languages' habits.
    {"IF 1 < y < 3 THEN\nEND IF", 1, 10, "comparisons do not chain; write `1 < y AND y < 3`", 1},
    {"WHILE a + 1 >= b <> c\nEND WHILE", 1, 18, "comparisons do not chain; write `a + 1 >= b AND b <> c`", 1},
    {"WHILE x < 3 DO\nEND WHILE", 1, 13, "`WHILE` takes no `DO`: its body begins on the next line", 1},
    {"FOR i FROM 1 TO 3 do\nEND FOR", 1, 19, "`FOR` takes no `DO`: its body begins on the next line", 1},
    {"IF x > 1 THEN\n  HALT puma\nENDIF", 3, 1, "`ENDIF` is written `END IF`, two words", 1},
    {"REPEAT 2 TIMES\n  HALT puma\nendrepeat", 3, 1, "`endrepeat` is written `END REPEAT`, two words", 1},
    {"IF x > 1 THEN HALT puma EndIf", 1, 25, "`EndIf` is written `END IF`, two words", 1},
    {"ENDIF", 1, 1, "expected a statement, found `ENDIF`", 1},
};
// clang-format on

std::string listing(const ParseResult& result) { return test::listing(result.diagnostics); }

}  // namespace

TEST_CASE("a malformed program gets a message in words at the offending token", "[parse][errors]") {
  const Rejected& example = GENERATE(from_range(rejected));
  INFO(example.source);
  const ParseResult result = parse(example.source, "reject.slp");
  INFO(listing(result));
  REQUIRE(result.diagnostics.size() == example.errors);
  const Diagnostic& first = result.diagnostics.front();
  CHECK(first.severity == Severity::error);
  CHECK(first.message == example.message);
  CHECK(first.range.begin.line == example.line);
  CHECK(first.range.begin.column == example.column);
  CHECK(*first.range.file == "reject.slp");
}

TEST_CASE("no message names a grammar rule or a C++ type", "[parse][errors]") {
  for (const Rejected& example : rejected) {
    for (const Diagnostic& d : parse(example.source, "reject.slp").diagnostics) {
      INFO(d.message);
      CHECK(d.message.find("slp::") == std::string::npos);
      CHECK(d.message.find("tao::") == std::string::npos);
      CHECK(d.message.find('_') == std::string::npos);  // rule names are snake_case
      CHECK(d.message.find("<slp") == std::string::npos);
    }
  }
}

TEST_CASE("a diagnostic points at the whole offending token", "[parse][errors]") {
  const ParseResult result = parse("MOVE puma TOO start", "token.slp");
  REQUIRE(result.diagnostics.size() == 1);
  CHECK(result.diagnostics[0].range.begin.column == 11);
  CHECK(result.diagnostics[0].range.end.column == 14);
  SourceMap sources;
  sources.add("token.slp", "MOVE puma TOO start");
  CHECK(
      render(result.diagnostics[0], sources) ==
      "token.slp:1:11: error: expected `TO`, `ACHIEVING`, `BY` or `STRAIGHT` after the actuator name `puma`, "
      "found `TOO`\n"
      "MOVE puma TOO start\n"
      "          ^~~\n"
      "token.slp:1:11: note: did you mean `TO`?\n"
      "MOVE puma TOO start\n"
      "          ^~~\n");
}

TEST_CASE("a misspelt statement keyword gets a suggestion", "[parse][errors]") {
  const ParseResult result = parse("MOVEE puma TO start\nPRNT x\nfrobnicate", "typo.slp");
  REQUIRE(result.diagnostics.size() == 3);
  REQUIRE(result.diagnostics[0].notes.size() == 1);
  CHECK(result.diagnostics[0].notes[0].severity == Severity::note);
  CHECK(result.diagnostics[0].notes[0].message == "did you mean `MOVE`?");
  REQUIRE(result.diagnostics[1].notes.size() == 1);
  CHECK(result.diagnostics[1].notes[0].message == "did you mean `PRINT`?");
  CHECK(result.diagnostics[2].notes.empty());
}

TEST_CASE("a statement keyword or a keyword the parser expects, two letters swapped, gets a suggestion",
          "[parse][errors]") {
  const ParseResult result =
      parse("mvoe puma TO start\nMOVE puma TO start ACHEIVING 3 IN angle OF force\n", "swap.slp");
  REQUIRE(result.diagnostics.size() == 2);
  REQUIRE(result.diagnostics[0].notes.size() == 1);
  CHECK(result.diagnostics[0].notes[0].message == "did you mean `MOVE`?");
  CHECK(result.diagnostics[1].message ==
        "expected `ACHIEVING`, `UNTIL`, `INDEXED BY` or the end of the statement after the state `start`, "
        "found `ACHEIVING`");
  REQUIRE(result.diagnostics[1].notes.size() == 1);
  CHECK(result.diagnostics[1].notes[0].message == "did you mean `ACHIEVING`?");
}

TEST_CASE("an assignment without LET is told how to write it", "[parse][errors]") {
  const ParseResult result = parse("count = count + 1", "let.slp");
  REQUIRE(result.diagnostics.size() == 1);
  REQUIRE(result.diagnostics[0].notes.size() == 1);
  CHECK(result.diagnostics[0].notes[0].message == "write `LET count = ...` to assign a variable");
}

TEST_CASE("every error of a file is reported, in source order, and the good lines are kept",
          "[parse][errors]") {
  const ParseResult result = parse(
      "HALT puma\n"
      "MOVE puma TOO start\n"
      "LET x = 3\n"
      "SET SPEED OF puma 50\n"
      "PRINT \"unterminated\n"
      "INITIALIZE puma\n"
      "LET end = 1\n",
      "many.slp");
  CHECK(listing(result) ==
        "2:11: expected `TO`, `ACHIEVING`, `BY` or `STRAIGHT` after the actuator name `puma`, found `TOO`\n"
        "4:19: expected `TO` and a percentage after the actuator name `puma`, found `50`\n"
        "5:20: expected `\"` to close the string before the end of the line\n"
        "7:5: `end` is a keyword and cannot name a variable\n");
  CHECK(dump(result.program.statements) == "(halt puma)\n(let x 3)\n(initialize puma)");
}

TEST_CASE("errors inside blocks keep the blocks' structure", "[parse][errors]") {
  const ParseResult result = parse(
      "FOR i FROM 1 TO 3\n"
      "  IF i > 1 THEN\n"
      "    HALT puma now\n"
      "    PRINT i\n"
      "  ELSE\n"
      "    MOVE puma TOO start\n"
      "  END IF\n"
      "  PRINT (i\n"
      "END FOR\n"
      "HALT table\n",
      "blocks.slp");
  CHECK(listing(result) ==
        "3:15: expected the end of the statement after `puma`, found `now`\n"
        "6:15: expected `TO`, `ACHIEVING`, `BY` or `STRAIGHT` after the actuator name `puma`, found `TOO`\n"
        "8:11: expected `,` or `)` after `i`, found the end of the line\n");
  CHECK(dump(result.program.statements) == "(for i 1 3 ((if (> i 1) ((print i)) :else ())))\n(halt table)");
}

TEST_CASE("an error in a block header is one error and the block is still read", "[parse][errors]") {
  const ParseResult result = parse(
      "IF x > THEN\n"
      "  HALT puma oops\n"
      "END IF\n"
      "WHILE\n"
      "END WHILE\n"
      "IF cycle = THEN PRINT 1 END IF\n"
      "HALT table\n",
      "header.slp");
  CHECK(listing(result) ==
        "1:8: expected an expression after `>`, found `THEN`\n"
        "2:13: expected the end of the statement after `puma`, found `oops`\n"
        "4:6: expected a test such as `x > 0` after `WHILE`, found the end of the line\n"
        "6:12: expected an expression after `=`, found `THEN`\n");
  CHECK(dump(result.program.statements) == "(halt table)");
  // The broken blocks are left out; the statements of their bodies stay in their place, so that
  // the checks still see them (`PRINT 1` above is skipped with the rest of its header's line).
  const ParseResult kept =
      parse("REPEAT 2 TIMES\n  IF x > THEN\n    HALT puma\n  END IF\nEND REPEAT\n", "kept.slp");
  CHECK(listing(kept) == "2:10: expected an expression after `>`, found `THEN`\n");
  CHECK(dump(kept.program.statements) == "(repeat 2 ((halt puma)))");
}

TEST_CASE("a block written with ENDIF or DO is read as the block, with one error", "[parse][errors]") {
  const ParseResult result =
      parse("IF x > 1 THEN\n  HALT puma\nENDIF\nWHILE x < 3 DO\n  HALT table\nEND WHILE\n", "habits.slp");
  CHECK(listing(result) ==
        "3:1: `ENDIF` is written `END IF`, two words\n"
        "4:13: `WHILE` takes no `DO`: its body begins on the next line\n");
  CHECK(dump(result.program.statements) == "(if (> x 1) ((halt puma)))\n(while (< x 3) ((halt table)))");
}

TEST_CASE("a stray ENDIF is told the two words", "[parse][errors]") {
  const ParseResult result = parse("ENDIF\n", "stray.slp");
  REQUIRE(result.diagnostics.size() == 1);
  REQUIRE(result.diagnostics[0].notes.size() == 1);
  CHECK(result.diagnostics[0].notes[0].message == "did you mean `END IF`?");
}

TEST_CASE("the variables of LETs and FORs that do not parse are remembered", "[parse][errors]") {
  const ParseResult result =
      parse("LET x = 1 +\nFOR i FROM 1 TO\nEND FOR\nLET l\xC3\xA4nge = 2\nLET y = 3\n", "let.slp");
  CHECK(result.diagnostics.size() == 3);
  // `l` is not remembered: the name runs on into `ä`.
  CHECK(result.program.unparsed_assignments == std::vector<std::string>{"i", "x", "y"});
  CHECK(parse("LET y = 3\n", "fine.slp").program.unparsed_assignments.empty());
}

TEST_CASE("an error on a one-line block leaves its END in place", "[parse][errors]") {
  const ParseResult result = parse("IF c THEN PRINT ) END IF\nHALT puma\n", "oneline.slp");
  CHECK(listing(result) == "1:17: expected a string or an expression after `PRINT`, found `)`\n");
  CHECK(dump(result.program.statements) == "(if c ())\n(halt puma)");
}

TEST_CASE("skipping a bad statement skips the lines it continues on", "[parse][errors]") {
  const ParseResult result = parse(
      "MOVE puma TO start ACHIEVING 30 IN angle OF force AND\n"
      "   40 IN tilt force AND\n"
      "   50 IN roll OF force\n"
      "TEACH start AS (1, 2,\n"
      "  3 4, 5, 6)\n"
      "HALT puma\n",
      "continued.slp");
  CHECK(listing(result) ==
        "2:15: expected `OF` after `tilt`, found `force`\n"
        "5:5: expected `,` or `)` after the component `3`, found `4`\n");
  CHECK(dump(result.program.statements) == "(halt puma)");
}

TEST_CASE("unterminated and mismatched blocks name the block and where it starts", "[parse][errors]") {
  const ParseResult result = parse(
      "IF a THEN\n"
      "  FOR j FROM 1 TO 2\n"
      "    PRINT j\n"
      "END IF\n"
      "END WHILE\n"
      "REPEAT 2 TIMES\n"
      "  HALT puma\n",
      "unterminated.slp");
  CHECK(listing(result) ==
        "4:1: `FOR` at 2:3 has no `END FOR`\n"
        "5:1: `END WHILE` without a matching `WHILE`\n"
        "8:1: `REPEAT` at 6:1 has no `END REPEAT`\n");
  // The IF kept its FOR, and the REPEAT its body.
  CHECK(dump(result.program.statements) == "(if a ((for j 1 2 ((print j)))))\n(repeat 2 ((halt puma)))");
}

namespace {

struct BlockKind {
  const char* opener;  // one or more lines, without the last line break
  const char* closer;
  const char* dumped;  // the block as dump() writes it, `{}` where its body goes
};

// clang-format off
const BlockKind block_kinds[] = {
    {"FOR i FROM 1 TO 2", "END FOR", "(for i 1 2 ({}))"},
    {"IF x > 0 THEN", "END IF", "(if (> x 0) ({}))"},
    {"IF x > 0 THEN\nELSE", "END IF", "(if (> x 0) () :else ({}))"},
    {"WHILE x > 0", "END WHILE", "(while (> x 0) ({}))"},
    {"REPEAT 2 TIMES", "END REPEAT", "(repeat 2 ({}))"},
};
// clang-format on

// `depth` blocks of `kind` one inside the other, with `junk` after the innermost closer.
std::string nested_blocks(const BlockKind& kind, int depth, const std::string& junk) {
  std::string text;
  for (int i = 0; i < depth; ++i) text.append(kind.opener).append("\n");
  text.append(kind.closer).append(junk).append("\n");
  for (int i = 1; i < depth; ++i) text.append(kind.closer).append("\n");
  return text + "HALT puma\n";
}

std::string nested_dump(const BlockKind& kind, int depth) {
  std::string body;
  for (int i = 0; i < depth; ++i) {
    const std::string pattern = kind.dumped;
    const std::size_t at = pattern.find("{}");
    body = pattern.substr(0, at) + body + pattern.substr(at + 2);
  }
  return body;
}

}  // namespace

TEST_CASE("junk after the innermost END of nested blocks is one error, at any depth",
          "[parse][errors][nesting]") {
  // Each parse path used to report it again: 2^depth errors, and a stray END after them.
  for (const BlockKind& kind : block_kinds) {
    for (const int depth : {1, 2, 30}) {
      for (const std::string junk : {" x", ",", " (1,"}) {
        const std::string text = nested_blocks(kind, depth, junk);
        INFO(text);
        const ParseResult result = parse(text, "junk.slp");
        const std::string opener = kind.opener;
        const int line = depth * static_cast<int>(1 + std::count(opener.begin(), opener.end(), '\n')) + 1;
        const std::string closer = kind.closer;
        const std::string found = junk == " x" ? "`x`" : "`,`";
        REQUIRE(listing(result) == std::to_string(line) + ":" +
                                       std::to_string(closer.size() + (junk == "," ? 1 : 2)) +
                                       ": expected the end of the statement after `" + closer.substr(4) +
                                       "`, found " + (junk == " (1," ? "`(`" : found) + "\n");
        // The blocks are kept, so nothing they assign goes missing for the checks.
        CHECK(dump(result.program.statements) == nested_dump(kind, depth) + "\n(halt puma)");
      }
    }
  }
}

TEST_CASE("junk after END TASK and after a block's END in a task is one error each", "[parse][errors]") {
  const ParseResult result = parse(
      "TASK pick\n"
      "  IF x > 0 THEN\n"
      "    PRINT x\n"
      "  END IF y\n"
      "END TASK z\n"
      "PERFORM pick\n",
      "task.slp");
  CHECK(listing(result) ==
        "4:10: expected the end of the statement after `IF`, found `y`\n"
        "5:10: expected the end of the statement after `TASK`, found `z`\n");
  CHECK(dump(result.program.statements) == "(task pick ((if (> x 0) ((print x)))))\n(perform pick)");
}

TEST_CASE("junk after an END stops before another closer on its line", "[parse][errors]") {
  const ParseResult result = parse("IF a THEN\n  IF b THEN\n  END IF x END IF\nHALT puma\n", "line.slp");
  CHECK(listing(result) == "3:10: expected the end of the statement after `IF`, found `x`\n");
  CHECK(dump(result.program.statements) == "(if a ((if b ())))\n(halt puma)");
}

TEST_CASE("text that ends inside nested blocks is one error, at the innermost", "[parse][errors]") {
  std::string text;
  for (int i = 0; i < 26; ++i) text += "FOR i FROM 1 TO 2\n";
  text += "END FOR,\n";
  const ParseResult result = parse(text, "open.slp");
  CHECK(listing(result) ==
        "27:8: expected the end of the statement after `FOR`, found `,`\n"
        "28:1: `FOR` at 25:1 has no `END FOR`\n");
  REQUIRE(result.diagnostics.size() == 2);
  REQUIRE(result.diagnostics[1].notes.size() == 1);
  CHECK(result.diagnostics[1].notes[0].message == "the 24 blocks around it have no `END` either");
  const ParseResult two = parse("IF a THEN\n  WHILE b\n", "two.slp");
  CHECK(listing(two) == "3:1: `WHILE` at 2:3 has no `END WHILE`\n");
  REQUIRE(two.diagnostics.size() == 1);
  REQUIRE(two.diagnostics[0].notes.size() == 1);
  CHECK(two.diagnostics[0].notes[0].message == "the block around it has no `END` either");
  CHECK(two.unfinished);
}

TEST_CASE("100,000 nested parentheses are one error and the next line still parses",
          "[parse][errors][nesting]") {
  std::string deep = "LET x = ";
  deep.append(100000, '(').append("1").append(100000, ')').append("\nHALT puma\n");
  const ParseResult result = parse(deep, "parens.slp");
  REQUIRE(result.diagnostics.size() == 1);
  CHECK(result.diagnostics[0].message == "expressions nested deeper than 200 levels");
  CHECK(result.diagnostics[0].range.begin.line == 1);
  CHECK(result.diagnostics[0].range.begin.column == 9 + max_expression_depth);
  CHECK(dump(result.program.statements) == "(halt puma)");
}

TEST_CASE("deep unary operators, NOT and calls are counted like parentheses", "[parse][errors][nesting]") {
  std::string minus = "LET x = ";
  minus.append(50000, '-').append("1\n");
  std::string nots = "IF ";
  for (int i = 0; i < 20000; ++i) nots += "NOT ";
  nots += "x THEN\nEND IF\n";
  std::string calls = "LET y = ";
  for (int i = 0; i < 5000; ++i) calls += "abs(";
  calls.append("1").append(5000, ')').append("\n");
  const ParseResult result = parse(minus + nots + calls + "HALT puma\n", "unary.slp");
  CHECK(listing(result) ==
        "1:209: expressions nested deeper than 200 levels\n"
        "2:804: expressions nested deeper than 200 levels\n"
        "4:812: expressions nested deeper than 200 levels\n");
  CHECK(dump(result.program.statements) == "(halt puma)");
}

TEST_CASE("parentheses nested on continued lines are counted and skipped as one statement",
          "[parse][errors][nesting]") {
  std::string deep = "LET z = ";
  for (int i = 0; i < 300; ++i) deep += "(\n";
  deep.append("1").append(300, ')').append("\nHALT puma\n");
  const ParseResult result = parse(deep, "lines.slp");
  CHECK(listing(result) == "201:1: expressions nested deeper than 200 levels\n");
  CHECK(dump(result.program.statements) == "(halt puma)");
}

namespace {

bool is_logical(const std::string& op) { return op == "AND" || op == "OR"; }

// `LET x = 1 op 1 op ... op 1` with `operators` operators (`IF 1 op 1 ... THEN` for AND and OR):
// read flat, a tree `operators` deep.
std::string chain(const std::string& op, int operators) {
  std::string text = is_logical(op) ? "IF 1" : "LET x = 1";
  for (int i = 0; i < operators; ++i) text.append(" ").append(op).append(" 1");
  return text + (is_logical(op) ? " THEN\nEND IF\n" : "\n");
}

// The column of the chain's operator number `n` (from 1).
std::size_t chain_column(const std::string& op, int n) {
  return (is_logical(op) ? 4 : 9) + static_cast<std::size_t>(n - 1) * (op.size() + 3) + 2;
}

const Expression& chain_expression(const Statement& s) {
  if (const auto* let = std::get_if<LetStatement>(&s.node)) return let->value;
  return std::get<IfStatement>(s.node).branches.at(0).test;
}

const std::string deep_message =
    "the expression is more than 1000 operators deep; compute a part of it first with `LET`";

}  // namespace

TEST_CASE("an operator chain as deep as the limit parses, and is that deep", "[parse][nesting]") {
  for (const char* op : {"+", "-", "*", "/", "AND", "OR"}) {
    INFO(op);
    const ParseResult result = parse(chain(op, max_operator_depth), "chain.slp");
    REQUIRE(listing(result).empty());
    CHECK(depth(chain_expression(result.program.statements.at(0))) == max_operator_depth);
  }
}

TEST_CASE("one operator past the limit is one error, at that operator", "[parse][errors][nesting]") {
  for (const std::string op : {"+", "*", "AND", "OR"}) {
    INFO(op);
    const std::size_t column = chain_column(op, max_operator_depth + 1);
    const ParseResult result = parse(chain(op, max_operator_depth + 1) + "HALT puma\n", "chain.slp");
    CHECK(listing(result) == "1:" + std::to_string(column) + ": " + deep_message + "\n");
    REQUIRE(result.diagnostics.size() == 1);
    CHECK(result.diagnostics[0].range.end.column == static_cast<int>(column + op.size()));
    CHECK(dump(result.program.statements) == "(halt puma)");
  }
}

TEST_CASE("50,000-term chains of +, * and AND are one error each and the next line parses",
          "[parse][errors][nesting]") {
  std::string test = "IF x > 0";
  for (int i = 0; i < 49999; ++i) test += " AND x > 1";
  const ParseResult result =
      parse(chain("+", 49999) + chain("*", 49999) + test + " THEN\nEND IF\nHALT puma\n", "chains.slp");
  // The comparisons are 1 deep, so the 1000th AND is the one too deep.
  CHECK(listing(result) == "1:4011: " + deep_message + "\n2:4011: " + deep_message +
                               "\n3:" + std::to_string(8 + 999 * 10 + 2) + ": " + deep_message + "\n");
  CHECK(dump(result.program.statements) == "(halt puma)");
}

TEST_CASE("unary operators, calls and vectors count into an expression's depth", "[parse][nesting]") {
  const auto let_depth = [](const std::string& expression) {
    const ParseResult result = parse("LET x = " + expression, "depth.slp");
    INFO(listing(result));
    REQUIRE(result.diagnostics.empty());
    return depth(std::get<LetStatement>(result.program.statements.at(0).node).value);
  };
  CHECK(let_depth("1") == 0);
  CHECK(let_depth("-1") == 0);  // a signed number is a number
  CHECK(let_depth("-x") == 1);
  CHECK(let_depth("(1 + 2) * 3") == 2);
  CHECK(let_depth("1 + 2 * 3") == 2);
  CHECK(let_depth("-(1 + 2)") == 2);
  CHECK(let_depth("abs(1 + 2)") == 2);
  CHECK(let_depth("min(1, 2 + 3 + 4)") == 3);
  CHECK(let_depth("a OF b") == 0);
  // Nesting as written and depth together: 99 times `-(x + `, then 802 `+`: 2 * 99 + 802 = 1000.
  std::string mixed;
  for (int i = 0; i < 99; ++i) mixed += "-(x + ";
  mixed.append("x").append(99, ')');
  for (int i = 0; i < max_operator_depth - 198; ++i) mixed += " + x";
  CHECK(let_depth(mixed) == max_operator_depth);
  const ParseResult tests = parse("IF NOT x > 1 THEN\nEND IF", "depth.slp");
  REQUIRE(tests.diagnostics.empty());
  CHECK(depth(chain_expression(tests.program.statements.at(0))) == 2);
  const ParseResult over = parse("LET x = " + mixed + " + x", "depth.slp");
  CHECK(listing(over) == "1:" + std::to_string(9 + mixed.size() + 1) + ": " + deep_message + "\n");
}

TEST_CASE("a size function deeper than the limit is one error", "[parse][errors][nesting]") {
  std::string text = "error";
  for (int i = 0; i < 50000; ++i) text += " * 2";
  const SourceFile size_function("camera.sensor:4", text);
  const ExpressionResult result = parse_expression(size_function);
  CHECK_FALSE(result.expression.has_value());
  CHECK(test::listing(result.diagnostics) == "1:4007: " + deep_message + "\n");
}

TEST_CASE("nesting up to the limits parses", "[parse][nesting]") {
  const int parens = max_expression_depth;
  std::string expression = "LET x = ";
  expression.append(parens, '(').append("1").append(parens, ')');
  CHECK(parse(expression, "ok.slp").diagnostics.empty());
  std::string blocks;
  for (int i = 0; i < max_block_depth; ++i) blocks += "IF x THEN\n";
  blocks += "HALT puma\n";
  for (int i = 0; i < max_block_depth; ++i) blocks += "END IF\n";
  const ParseResult result = parse(blocks, "ok.slp");
  CHECK(result.diagnostics.empty());
  CHECK(result.program.statements.size() == 1);
}

TEST_CASE("the deepest expression in the deepest block parses", "[parse][nesting]") {
  // The most stack the limits allow: every block level and every expression level at once.
  std::string deep;
  for (int i = 0; i < max_block_depth; ++i) deep += "WHILE x\n";
  deep += "LET x = ";
  for (int i = 0; i < max_expression_depth / 2; ++i) deep += "-(";
  deep.append("1").append(max_expression_depth / 2, ')').append("\n");
  for (int i = 0; i < max_block_depth; ++i) deep += "END WHILE\n";
  const ParseResult result = parse(deep, "deepest.slp");
  CHECK(listing(result).empty());
  CHECK(result.program.statements.size() == 1);
}

TEST_CASE("10,000 nested IF blocks are one error", "[parse][errors][nesting]") {
  std::string deep = "HALT table\n";
  for (int i = 0; i < 10000; ++i) deep += "IF x THEN\n";
  deep += "HALT puma\n";
  for (int i = 0; i < 10000; ++i) deep += "END IF\n";
  const ParseResult result = parse(deep, "blocks.slp");
  REQUIRE(result.diagnostics.size() == 1);
  CHECK(result.diagnostics[0].message == "blocks nested deeper than 100 levels");
  CHECK(result.diagnostics[0].range.begin.line == 2 + max_block_depth);
  CHECK(result.diagnostics[0].range.begin.column == 1);
  CHECK(dump(result.program.statements) == "(halt table)");
}

TEST_CASE("deeply nested blocks of every kind are one error", "[parse][errors][nesting]") {
  const char* openers[] = {"REPEAT 2 TIMES\n", "FOR i FROM 1 TO 2\n", "WHILE x\n", "IF x THEN\nELSE\n"};
  for (const char* opener : openers) {
    std::string deep;
    for (int i = 0; i < 1000; ++i) deep += opener;
    INFO(opener);
    const ParseResult result = parse(deep, "kinds.slp");
    REQUIRE(result.diagnostics.size() == 1);
    CHECK(result.diagnostics[0].message == "blocks nested deeper than 100 levels");
  }
}

}  // namespace slp

namespace slp {

TEST_CASE("text that ends inside a block or a continued line is unfinished, for a REPL", "[parse][repl]") {
  CHECK(parse("IF x THEN", "repl").unfinished);
  CHECK(parse("IF x THEN\n  HALT puma\n", "repl").unfinished);
  CHECK(parse("FOR i FROM 1 TO 3\n  REPEAT 2 TIMES\n", "repl").unfinished);
  CHECK(parse("TEACH start AS (1, 2,", "repl").unfinished);
  CHECK(parse("TEACH start AS (", "repl").unfinished);
  CHECK(parse("MOVE puma ACHIEVING 1 IN a OF b AND", "repl").unfinished);
  CHECK_FALSE(parse("HALT puma", "repl").unfinished);    // complete
  CHECK_FALSE(parse("MOVE puma", "repl").unfinished);    // an error, not a continuation
  CHECK_FALSE(parse("IF x > THEN", "repl").unfinished);  // an error before the end
  CHECK_FALSE(parse("END IF", "repl").unfinished);
}

}  // namespace slp
