#include "grammar/source.hpp"

#include <catch2/catch.hpp>

#include "grammar/diagnostic.hpp"

namespace slp {

TEST_CASE("positions are 1-based lines and columns", "[source]") {
  const SourceFile file("a.slp", "MOVE puma\nTO start\n");
  CHECK(file.line_count() == 3);
  CHECK(file.position(0).line == 1);
  CHECK(file.position(0).column == 1);
  CHECK(file.position(10).line == 2);
  CHECK(file.position(13).column == 4);
  CHECK(file.line(2) == "TO start");
  CHECK(file.line(3).empty());
  CHECK(file.line(4).empty());
}

TEST_CASE("a line ending in CRLF is quoted without the carriage return", "[source]") {
  const SourceFile file("a.slp", "HALT puma\r\nHALT table\r\n");
  CHECK(file.line(1) == "HALT puma");
}

TEST_CASE("a UTF-8 byte-order mark at the start is no part of the text", "[source]") {
  const SourceFile file("bom.slp", "\xEF\xBB\xBFPRINT 1\nPRINT 2\n");
  CHECK(file.text() == "PRINT 1\nPRINT 2\n");
  CHECK(file.line(1) == "PRINT 1");
  const SourceFile middle("mid.slp", "PRINT 1\n\xEF\xBB\xBF");
  CHECK(middle.text().size() == 11);  // only at the start
}

TEST_CASE("UTF-8 characters are decoded, and malformed bytes have no length", "[source]") {
  CHECK(utf8_character_at("a", 0).code_point == U'a');
  CHECK(utf8_character_at("\xC3\xA9", 0).length == 2);
  CHECK(utf8_character_at("\xC3\xA9", 0).code_point == 0xE9);
  CHECK(utf8_character_at("\xF0\x9F\x99\x82", 0).code_point == 0x1F642);
  CHECK(utf8_character_at("\xff", 0).length == 0);
  CHECK(utf8_character_at("\xC3", 0).length == 0);              // cut short
  CHECK(utf8_character_at("\xE0\x80\x80", 0).length == 0);      // overlong
  CHECK(utf8_character_at("\xED\xA0\x80", 0).length == 0);      // a surrogate
  CHECK(utf8_character_at("\xF4\x90\x80\x80", 0).length == 0);  // past U+10FFFF
  CHECK(utf8_character_at("\x80", 0).length == 0);              // a stray continuation
  CHECK(utf8_character_at("a", 1).length == 0);                 // past the end
}

TEST_CASE("a diagnostic renders as file:line:col, the line and a caret", "[diagnostic]") {
  SourceMap sources;
  const SourceFile& file = sources.add("prog.slp", "MOVE puma\nMOVE pumo TO start\n");
  Diagnostic d = make_error(file.range(15, 19), "unknown actuator `pumo`");
  d.notes.push_back(make_note(file.range(0, 0), "did you mean `puma`?"));
  CHECK(render(d, sources) ==
        "prog.slp:2:6: error: unknown actuator `pumo`\n"
        "MOVE pumo TO start\n"
        "     ^~~~\n"
        "prog.slp:1:1: note: did you mean `puma`?\n"
        "MOVE puma\n"
        "^\n");
}

TEST_CASE("a diagnostic in a file that is not loaded prints the header only", "[diagnostic]") {
  const SourceMap sources;
  SourceFile other("gone.slp", "x");
  CHECK(render(make_warning(other.range(0, 1), "w"), sources) == "gone.slp:1:1: warning: w\n");
}

TEST_CASE("has_errors ignores warnings and notes", "[diagnostic]") {
  const SourceFile file("a", "");
  CHECK_FALSE(has_errors({make_warning(file.range(0, 0), "w")}));
  CHECK(has_errors({make_warning(file.range(0, 0), "w"), make_error(file.range(0, 0), "e")}));
}

}  // namespace slp
