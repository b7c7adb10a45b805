#include "grammar/diagnostic.hpp"

#include <catch2/catch.hpp>

#include <string>

namespace slp {

TEST_CASE("printable text escapes control bytes, format characters and broken UTF-8", "[diagnostic]") {
  CHECK(printable("MOVE puma") == "MOVE puma");
  CHECK(printable(std::string("a\0b", 3)) == "a\\x00b");
  CHECK(printable("a\xff"
                  "b") == "a\\xffb");
  CHECK(printable("\t\n\x7f") == "\\x09\\x0a\\x7f");
  CHECK(printable("\xEF\xBB\xBF"
                  "x") == "\\xef\\xbb\\xbfx");  // U+FEFF
  CHECK(printable("a\xE2\x80\xAE"
                  "b") == "a\\xe2\\x80\\xaeb");                                // U+202E turns the text around
  CHECK(printable("caf\xC3\xA9 \xE2\x86\x92") == "caf\xC3\xA9 \xE2\x86\x92");  // UTF-8 stays
  CHECK(printable("\xC3") == "\\xc3");                                         // cut short
  CHECK(printable("\xC0\x80") == "\\xc0\\x80");                                // overlong NUL
  CHECK(printable("\xED\xA0\x80") == "\\xed\\xa0\\x80");                       // a surrogate
}

TEST_CASE("a message cuts a quoted word after 40 characters and escapes bytes", "[diagnostic]") {
  const std::string number(10'000'000, '9');
  CHECK(message_text("the number `" + number + "` is out of range") ==
        "the number `" + std::string(40, '9') + "...` is out of range");
  const std::string forty(40, 'x');
  CHECK(message_text("unknown state `" + forty + "`") == "unknown state `" + forty + "`");
  CHECK(message_text(std::string("found `\0`", 9)) == "found `\\x00`");
  CHECK(message_text("found ```") == "found ```");  // a backtick found: nothing to cut
  // Characters, not bytes: 41 two-byte letters are cut after 40 of them.
  std::string quoted = "`", cut = "`";
  for (int i = 0; i < 41; ++i) quoted += "\xC3\xA9";
  for (int i = 0; i < 40; ++i) cut += "\xC3\xA9";
  quoted += '`';
  cut += "...`";
  CHECK(message_text(quoted) == cut);
}

TEST_CASE("a quoted line shows bytes escaped with the caret under the escape", "[diagnostic]") {
  SourceMap sources;
  const SourceFile& file = sources.add("bad.slp", std::string("LET x\xff = 2\nLET y = 1 \0 2\n", 25));
  CHECK(render(make_error(file.range(5, 6), "found `\xff`"), sources) ==
        "bad.slp:1:6: error: found `\\xff`\n"
        "LET x\\xff = 2\n"
        "     ^~~~\n");
  CHECK(render(make_error(file.range(21, 22), std::string("found `\0`", 9)), sources) ==
        "bad.slp:2:11: error: found `\\x00`\n"
        "LET y = 1 \\x00 2\n"
        "          ^~~~\n");
}

TEST_CASE("columns count characters, so the caret and the column agree after UTF-8 letters", "[diagnostic]") {
  CHECK(character_column("LET x = 5", 9) == 9);
  CHECK(character_column("L\xC3\xA4nge = 5", 8) == 7);  // `=` after the two-byte `ä`
  CHECK(character_column("\xE2\x80\x93 x", 5) == 3);    // after a three-byte en dash
  CHECK(character_column("a\xff b", 4) == 4);           // a byte of no sequence counts one
  CHECK(character_column("ab", 5) == 5);                // past the end: a byte a column
  SourceMap sources;
  const SourceFile& file = sources.add("utf8.slp", "PRINT \"\xC3\xA4\xC3\xB6\xC3\xBC\", 1 / 0\n");
  // `/` is byte 18 (column 19 in bytes), the 16th character.
  CHECK(render(make_error(file.range(18, 19), "division by zero"), sources) ==
        "utf8.slp:1:16: error: division by zero\n"
        "PRINT \"\xC3\xA4\xC3\xB6\xC3\xBC\", 1 / 0\n"
        "               ^\n");
}

TEST_CASE("a long line is cut around the caret", "[diagnostic]") {
  SourceMap sources;
  const std::string head(1'000, 'a');
  const std::string line = head + " = oops " + std::string(10'000, 'b');
  const SourceFile& file = sources.add("long.slp", line + "\n");
  const std::string shown = render(make_error(file.range(1'003, 1'007), "here"), sources);
  const std::string window = std::string(37, 'a') + " = oops " + std::string(75, 'b');
  CHECK(shown ==
        "long.slp:1:1004: error: here\n"
        "..." +
            window + "...\n" + std::string(3 + 40, ' ') + "^~~~\n");
  CHECK(window.size() == widest_shown_line);
}

TEST_CASE("a short line is shown whole, with tabs kept under tabs", "[diagnostic]") {
  SourceMap sources;
  const SourceFile& file = sources.add("tab.slp", "\tMOVE pumo TO start\n");
  CHECK(render(make_error(file.range(6, 10), "unknown actuator `pumo`"), sources) ==
        "tab.slp:1:7: error: unknown actuator `pumo`\n"
        "\tMOVE pumo TO start\n"
        "\t     ^~~~\n");
}

TEST_CASE("a range that ends past the cut is marked to the cut", "[diagnostic]") {
  SourceMap sources;
  const std::string name(300, 'n');
  const SourceFile& file = sources.add("n.slp", "PRINT " + name + "\n");
  const std::string shown = render(make_error(file.range(6, 306), "long"), sources);
  CHECK(shown ==
        "n.slp:1:7: error: long\n"
        "PRINT " +
            name.substr(0, widest_shown_line - 6) + "...\n" + "      ^" +
            std::string(widest_shown_line - 7, '~') + "\n");
}

}  // namespace slp
