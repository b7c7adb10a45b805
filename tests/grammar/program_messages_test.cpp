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
  CHECK(nearest_statement_keyword("mvoe") == "MOVE");  // swapped letters: one edit (issue 24)
  CHECK(nearest_statement_keyword("PIRNT") == "PRINT");
  CHECK(nearest_statement_keyword("prnt") == "PRINT");
  CHECK(nearest_statement_keyword("Feed-Foward") == "FEED-FORWARD");
  CHECK(nearest_statement_keyword("frobnicate").empty());
  // A closer written as one word is the two words, not `END`.
  CHECK(nearest_statement_keyword("ENDIF") == "END IF");
  CHECK(nearest_statement_keyword("endwhile") == "END WHILE");
  CHECK(nearest_statement_keyword("ENDFOR") == "END FOR");
  CHECK(nearest_statement_keyword("EndRepeat") == "END REPEAT");
  CHECK(nearest_statement_keyword("ENDTASK") == "END TASK");
  CHECK(nearest_statement_keyword("ELSEIF") == "ELSE IF");
  CHECK(nearest_statement_keyword("x").empty());
}

TEST_CASE("a character outside ASCII is named for what it is", "[program_messages]") {
  const auto message = [](std::string_view text, std::size_t at) {
    return describe_not_ascii(text, at).message;
  };
  CHECK(message("LET l\xC3\xA4nge = 5", 5) ==
        "names are ASCII letters, digits, underscores, `-` and `.`; `\xC3\xA4` in `l\xC3\xA4nge` is not "
        "allowed");
  CHECK(message("LET \xC3\xBC = 5", 4) ==
        "names are ASCII letters, digits, underscores, `-` and `.`; `\xC3\xBC` is not allowed");
  CHECK(message("5 \xE2\x80\x93 3", 2) == "`\xE2\x80\x93` is an en dash, not `-`; write `-`");
  CHECK(message("5 \xE2\x80\x94 3", 2) == "`\xE2\x80\x94` is an em dash, not `-`; write `-`");
  CHECK(message("\xE2\x88\x92"
                "3",
                0) == "`\xE2\x88\x92` is the Unicode minus sign, not `-`; write `-`");
  CHECK(message("\xE2\x80\x9Chi\xE2\x80\x9D", 0) ==
        "`\xE2\x80\x9C` is a typographic quote, not `\"`; write `\"`");
  CHECK(message("x \xE2\x89\xA4 1", 2) ==
        "`\xE2\x89\xA4` is the sign less-than or equal, not `<=`; write `<=`");
  CHECK(message("1 \xE2\x82\xAC", 2) ==
        "`\xE2\x82\xAC` is not allowed here: outside strings and comments a program is written in ASCII");
  // The whole name is the range, from the letter on: the caret stands under the letter.
  const NotAscii name = describe_not_ascii(
      "PRINT gr\xC3\xB6\xC3\x9F"
      "e + 1",
      8);
  CHECK(name.begin == 8);
  CHECK(name.end == 13);
  // Left to the parser's own message, which shows them escaped: broken UTF-8, format characters.
  CHECK(message("x \xff", 2).empty());
  CHECK(message("x \xEF\xBB\xBF", 2).empty());
  CHECK(message("x \xE2\x80\xAE", 2).empty());
}

}  // namespace slp
