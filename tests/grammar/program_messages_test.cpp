#include "grammar/program_messages.hpp"

#include <catch2/catch.hpp>

namespace slp {

using namespace program_messages;

TEST_CASE("the found token is named as written, or as the end of the line or file", "[program_messages]") {
  const std::string_view text = "MOVE x-cofg 1.5e-3 <= \"s\" (\n# c\n";
  CHECK(describe_found(text, 0) == "`MOVE`");
  CHECK(describe_found(text, 4) == "`x-cofg`");  // blanks before the token are skipped
  CHECK(describe_found(text, 12) == "`1.5e-3`");
  CHECK(describe_found(text, 19) == "`<=`");
  CHECK(describe_found(text, 22) == "a string");
  CHECK(describe_found(text, 26) == "`(`");
  CHECK(describe_found(text, 27) == "the end of the line");
  CHECK(describe_found(text, 28) == "the end of the line");  // a comment ends the line
  CHECK(describe_found(text, text.size()) == "the end of the file");
}

TEST_CASE("a token's span covers the whole token", "[program_messages]") {
  const TokenSpan span = token_at("LET   end.int = 3", 3);
  CHECK(span.begin == 6);
  CHECK(span.end == 13);
  const TokenSpan at_end = token_at("HALT\n", 4);
  CHECK(at_end.begin == 4);
  CHECK(at_end.end == 4);
}

TEST_CASE("the previous token is found across blanks, line breaks and comments", "[program_messages]") {
  CHECK(previous_token("MOVE puma TOO", 10) == "puma");
  CHECK(previous_token("LET x = a-b ", 12) == "a-b");
  CHECK(previous_token("IF a AND # why\n   ", 18) == "AND");
  CHECK(previous_token("PRINT \"a # b\" x", 14) == "\"a # b\"");
  CHECK(previous_token("IF x <= y", 8) == "<=");
  CHECK(previous_token("   ", 3).empty());
}

TEST_CASE("placeholders are filled from the text around the error", "[program_messages]") {
  CHECK(fill("expected `TO` after the actuator name `{prev}`, found {found}", {}, "MOVE puma TOO", 10) ==
        "expected `TO` after the actuator name `puma`, found `TOO`");
  CHECK(fill({}, "AS", "TEACH start (1)", 12) == "expected `AS` after `start`, found `(`");
}

TEST_CASE("a misspelt statement keyword has a nearest keyword", "[program_messages]") {
  CHECK(nearest_statement_keyword("MOVEE") == "MOVE");
  CHECK(nearest_statement_keyword("prnt") == "PRINT");
  CHECK(nearest_statement_keyword("Feed-Foward") == "FEED-FORWARD");
  CHECK(nearest_statement_keyword("frobnicate").empty());
  CHECK(nearest_statement_keyword("x").empty());
}

}  // namespace slp
