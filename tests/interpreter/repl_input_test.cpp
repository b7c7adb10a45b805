#include "interpreter/repl_input.hpp"

#include <catch2/catch.hpp>

#include "grammar/parse.hpp"

namespace slp {

namespace {

bool complete(std::string_view text) { return scan_chunk(text).complete(); }
int open_blocks(std::string_view text) { return scan_chunk(text).open_blocks; }

}  // namespace

TEST_CASE("a simple statement is complete at the end of its line", "[repl_input]") {
  CHECK(complete("PRINT 1\n"));
  CHECK(complete("MOVE puma TO start ACHIEVING 30 IN angle OF force\n"));
  CHECK(complete("LET x = 3"));  // the line break is not needed
  CHECK(complete("USE TASK \"../layup.itask\"\n"));
  CHECK(complete("use task \"f\"\n"));
  CHECK(complete("END INDEXING start\n"));
  CHECK(complete("PERFORM pick\n"));
}

TEST_CASE("blank and comment lines are empty and complete", "[repl_input]") {
  CHECK(scan_chunk("").empty);
  CHECK(scan_chunk("   \n").empty);
  CHECK(scan_chunk("# IF x THEN\n").empty);
  CHECK(complete("# REPEAT 3 TIMES\n"));
  CHECK_FALSE(scan_chunk("PRINT 1\n").empty);
}

TEST_CASE("a block collects lines until its END", "[repl_input]") {
  CHECK_FALSE(complete("REPEAT 3 TIMES\n"));
  CHECK_FALSE(complete("REPEAT 3 TIMES\n  PRINT 1\n"));
  CHECK(complete("REPEAT 3 TIMES\n  PRINT 1\nEND REPEAT\n"));
  CHECK_FALSE(complete("IF x > 1 THEN\n"));
  CHECK_FALSE(complete("IF x > 1 THEN\n PRINT 1\nELSE\n PRINT 2\n"));
  CHECK(complete("IF x > 1 THEN\n PRINT 1\nELSE IF x < 0 THEN\n PRINT 3\nELSE\n PRINT 2\nEND IF\n"));
  CHECK_FALSE(complete("FOR i FROM 1 TO 3 STEP 1\n"));
  CHECK(complete("FOR i FROM 1 TO 3 STEP 1\n PRINT i\nEND FOR\n"));
  CHECK_FALSE(complete("WHILE x < 3\n LET x = x + 1\n"));
  CHECK(complete("WHILE x < 3\n LET x = x + 1\nEND WHILE\n"));
  CHECK_FALSE(complete("TASK pick\n MOVE puma TO stack\n"));
  CHECK(complete("TASK pick\n MOVE puma TO stack\nEND TASK\n"));
  CHECK(complete("task pick\n move puma to stack\nend task\n"));  // any case
}

TEST_CASE("nested blocks count every level", "[repl_input]") {
  const std::string outer = "REPEAT 2 TIMES\n  FOR i FROM 1 TO 3\n    IF i = 2 THEN\n";
  CHECK(open_blocks(outer) == 3);
  CHECK(open_blocks(outer + "      PRINT i\n    END IF\n") == 2);
  CHECK(open_blocks(outer + "      PRINT i\n    END IF\n  END FOR\n") == 1);
  CHECK(complete(outer + "      PRINT i\n    END IF\n  END FOR\nEND REPEAT\n"));
}

TEST_CASE("a block on one line is complete", "[repl_input]") {
  CHECK(complete("IF x THEN PRINT 1 END IF\n"));
  CHECK(complete("IF cycle = 25 THEN SIMULATE MEASUREMENT NOISE OF force AS (0,0,0,2,0,0) END IF\n"));
  CHECK(complete("IF x THEN PRINT 1 ELSE PRINT 2 END IF\n"));
  CHECK(complete("IF a THEN IF b THEN PRINT 1 END IF END IF\n"));
  CHECK_FALSE(complete("IF a THEN IF b THEN PRINT 1 END IF\n"));
  CHECK(complete("REPEAT 3 TIMES PRINT 1 END REPEAT\n"));
  CHECK(complete("FOR i FROM 1 TO 3 PRINT i END FOR\n"));
  CHECK(complete("WHILE x < 3 LET x = x + 1 END WHILE\n"));
  CHECK(complete("TASK pick MOVE puma TO stack END TASK\n"));
  // A statement keyword ends a FOR or WHILE head, so a block may start the body on the head's line.
  CHECK(open_blocks("FOR i FROM 1 TO 3 IF i = 2 THEN PRINT i END IF\n") == 1);
  // TRY and SAFETY open blocks; ON is a handler of the open TRY, not a block (issue 14).
  CHECK(open_blocks("TRY\n  MOVE puma BY (0, 0, 1, 0, 0, 0) UNTIL a > 1\n") == 1);
  CHECK(open_blocks("TRY\n  HALT puma\nON GUARD, SERVO\n  RETRY AT MOST 2 TIMES\n") == 1);
  CHECK(open_blocks("TRY\nON ANY\nEND TRY\n") == 0);
  CHECK(open_blocks("SAFETY WHEN a > 1\n  TRY\n  ON ANY\n  ENDTRY\n") == 1);
  CHECK(open_blocks("SAFETY WHEN a > 1\nEND SAFETY\n") == 0);
  CHECK(open_blocks("MOVE puma TO on\n") == 0);
  // SEARCH's FOR is no loop: the statement is complete at the end of its line; SEARCH starts a
  // FOR's body on the head's line like any statement keyword.
  CHECK(complete("SEARCH puma AROUND hole IN SPIRAL WITHIN 10 STEP 2 FOR xerror OF ircc\n"));
  CHECK(open_blocks("FOR i FROM 1 TO 3 SEARCH puma AROUND hole IN RASTER WITHIN i STEP 1 FOR a OF s\n") == 1);
  CHECK(open_blocks("WHILE x < 3 REPEAT 2 TIMES\n") == 2);
  CHECK(open_blocks("REPEAT 2 TIMES REPEAT 3 TIMES\n") == 2);
}

TEST_CASE("TASK, END and ELSE open or close a block only where the grammar says", "[repl_input]") {
  CHECK(complete("USE TASK \"pegs.itask\"\n"));
  CHECK(open_blocks("IF x THEN\n USE TASK \"f\"\n") == 1);
  CHECK(complete("END INDEXING pallet\n"));
  CHECK(open_blocks("REPEAT 3 TIMES\n MOVE puma TO pallet INDEXED BY step\n END INDEXING pallet\n") == 1);
  // ELSE IF continues its IF; an IF on the line after ELSE is a new block inside the ELSE.
  CHECK(open_blocks("IF a THEN\nELSE IF b THEN\n") == 1);
  CHECK(open_blocks("IF a THEN\nELSE\n IF b THEN\n") == 2);
  CHECK(open_blocks("IF a THEN\nELSE REPEAT 2 TIMES\n") == 2);
}

TEST_CASE("names may be spelt like keywords", "[repl_input]") {
  // language.md: a state may be called `end`; devices and sensors may be called like keywords.
  CHECK(complete("MOVE puma TO end\n"));
  CHECK(complete("MOVE puma TO END\n"));
  CHECK(complete("MOVE puma TO end ACHIEVING 30 IN angle OF force\n"));
  CHECK(complete("MOVE puma STRAIGHT TO end IN 10 STEPS ACHIEVING 30 IN angle OF force\n"));
  CHECK(complete("FEED-FORWARD ERROR BETWEEN wtob OF camera AND 128 TO end\n"));
  CHECK(complete("SIMULATE OFFSET OF end AS (0.8, 0, 0, 0, 0, 0)\n"));
  CHECK(complete("TEACH end AS (1, 2, 3, 4, 5, 6)\n"));
  CHECK(complete("MOVE puma TO while\n"));
  CHECK(complete("MOVE puma TO repeat\n"));
  CHECK(complete("MOVE puma TO if ACHIEVING 1 IN a OF task\n"));
  CHECK(complete("MOVE puma TO else\n"));
  CHECK(complete("PRINT x OF end\n"));
  CHECK(open_blocks("IF x OF end > 3 THEN\n") == 1);
  CHECK(complete("IF x OF end > 3 THEN PRINT z OF end END IF\n"));
  CHECK(complete("IF a THEN MOVE puma TO end END IF\n"));
  CHECK(open_blocks("IF a THEN\n MOVE puma TO end\n") == 1);
  CHECK(complete("IF a THEN\n MOVE puma TO end\nEND IF\n"));
  // After OF comes a name, even `if` or `end`.
  CHECK(open_blocks("WHILE a OF if < 3\n") == 1);
  CHECK(open_blocks("WHILE angle OF force < 3 PRINT angle OF end\n") == 1);
}

TEST_CASE("strings and comments hide keywords", "[repl_input]") {
  CHECK(complete("PRINT \"END IF\"\n"));
  CHECK(complete("PRINT \"REPEAT 3 TIMES\"\n"));
  CHECK(complete("PRINT \"say \\\"IF x THEN\\\" # not a comment\"\n"));
  CHECK(open_blocks("IF x THEN # END IF\n") == 1);
  CHECK(complete("PRINT 1 # REPEAT 3 TIMES\n"));
  CHECK(complete("ABORT \"stop\" # IF\n"));
  CHECK(open_blocks("REPEAT 2 TIMES\n PRINT \"END REPEAT\"\n") == 1);
  CHECK(complete("PRINT \"unterminated END\n"));  // a string ends with its line
}

TEST_CASE("a trailing comma, open parenthesis or AND continues the statement", "[repl_input]") {
  CHECK(scan_chunk("TEACH start AS (1, 2,\n").continued);
  CHECK_FALSE(complete("TEACH start AS (1, 2,\n"));
  CHECK(complete("TEACH start AS (1, 2,\n 3, 4, 5, 6)\n"));
  CHECK_FALSE(complete("PRINT abs(\n"));
  CHECK(complete("PRINT abs(\n -3)\n"));
  CHECK_FALSE(complete("MOVE robot TO newpoint ACHIEVING 50 IN x-cofg OF camera AND\n"));
  CHECK_FALSE(complete("MOVE robot TO newpoint ACHIEVING 50 IN x-cofg OF camera and # more\n"));
  CHECK(complete("MOVE robot TO newpoint ACHIEVING 50 IN x-cofg OF camera AND\n 50 IN y-cofg OF camera\n"));
  CHECK_FALSE(complete("PRINT 1,\n\n# still going\n"));  // blank and comment lines keep it open
  CHECK(complete("PRINT 1,\n\n 2\n"));
  CHECK_FALSE(complete("FEED-FORWARD ERROR BETWEEN xerror OF ircc AND 0,\n"));  // another attribute follows
  CHECK(complete("FEED-FORWARD ERROR BETWEEN xerror OF ircc AND 0,\n  yerror OF ircc AND 0 TO hole\n"));
  CHECK(complete("PRINT 1, \"(\"\n"));  // a `(` in a string is text
  CHECK(complete("PRINT x OF and\n"));  // `and` after OF names a sensor or state
  CHECK(complete("PRINT 1 # ends with ,\n"));
  // The head of a continued line counts where it stands: the IF spans two lines.
  CHECK(open_blocks("IF a > 1 AND\n b > 2 THEN\n") == 1);
  CHECK(open_blocks("IF a > 1 AND\n b > 2 THEN PRINT (1,\n 2) END IF\n") == 0);
}

TEST_CASE("names with - and . are one word, numbers are not words", "[repl_input]") {
  CHECK(complete("MOVE puma TO end.int\n"));
  CHECK(complete("LET end-x = 1\n"));  // a syntax error, but one statement
  CHECK(open_blocks("REPEAT 3TIMES\n") == 1);
  CHECK(complete("REPEAT 1e-3 TIMES PRINT .5 END REPEAT\n"));
  CHECK(complete("LET x = a-if\n"));  // `a-if` is one name
}

TEST_CASE("a closer without an open block counts nothing", "[repl_input]") {
  CHECK(complete("END IF\n"));
  CHECK(complete("END REPEAT\nEND FOR\n"));
  CHECK(open_blocks("END IF\nREPEAT 2 TIMES\n") == 1);
  // Any closer closes the innermost block: the parser reports the mismatch when it runs.
  CHECK(complete("REPEAT 2 TIMES\nEND IF\n"));
}

TEST_CASE("a block whose header has a syntax error still collects to its END", "[repl_input]") {
  CHECK_FALSE(complete("REPEAT 3\n"));
  CHECK_FALSE(complete("IF x >\n PRINT 1\n"));
  CHECK(complete("IF x >\n PRINT 1\nEND IF\n"));
  CHECK_FALSE(complete("TASK\n"));
  CHECK_FALSE(complete("REPEAT 3 TIMES\n MOVE puma TOO start\n"));
}

TEST_CASE("what the scan calls complete the parser reads as finished", "[repl_input]") {
  // The parser knows when text ended inside a block (ParseResult::unfinished); the scan agrees.
  const std::vector<std::string> chunks = {
      "PRINT 1\n",
      "IF x THEN PRINT 1 END IF\n",
      "REPEAT 3 TIMES\n PRINT 1\nEND REPEAT\n",
      "IF x THEN\n PRINT 1\nELSE IF y THEN\n PRINT 2\nELSE\n PRINT 3\nEND IF\n",
      "FOR i FROM 1 TO 3\n MOVE puma TO end\nEND FOR\n",
      "TASK t\n USE TASK \"f\"\nEND TASK\n",
      "WHILE a OF end < 3\n END INDEXING end\nEND WHILE\n",
      "TEACH start AS (1, 2,\n 3, 4, 5, 6)\n",
  };
  for (const std::string& text : chunks) {
    INFO(text);
    CHECK(complete(text));
    CHECK_FALSE(parse(text, "chunk.slp").unfinished);
  }
  const std::vector<std::string> unfinished = {
      "REPEAT 3 TIMES\n PRINT 1\n", "IF x THEN\n MOVE puma TO end\n", "IF a THEN IF b THEN PRINT 1 END IF\n",
      "TASK t\n USE TASK \"f\"\n",  "TEACH start AS (1, 2,\n",
  };
  for (const std::string& text : unfinished) {
    INFO(text);
    CHECK_FALSE(complete(text));
    CHECK(parse(text, "chunk.slp").unfinished);
  }
}

}  // namespace slp
