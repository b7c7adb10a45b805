// Positions as a client counts them (lsp/text_document.hpp): UTF-16 code units by default, UTF-8
// bytes or UTF-32 characters when offered, and edits applied at those positions.

#include "lsp/text_document.hpp"

#include <catch2/catch.hpp>

namespace slp::lsp {
namespace {

// `Länge 😀 x`: `ä` is 2 bytes and 1 UTF-16 unit; `😀` (U+1F600) 4 bytes and 2 units.
const std::string line = "L\xC3\xA4nge \xF0\x9F\x98\x80 x";

TEST_CASE("a byte column is counted in the encoding's units", "[lsp-text-document]") {
  CHECK(units_before(line, 0, PositionEncoding::utf16) == 0);
  CHECK(units_before(line, 3, PositionEncoding::utf16) == 2);   // after `Lä`
  CHECK(units_before(line, 11, PositionEncoding::utf16) == 8);  // after the emoji: 5 + 1 + 2
  CHECK(units_before(line, 11, PositionEncoding::utf8) == 11);
  CHECK(units_before(line, 11, PositionEncoding::utf32) == 7);
  CHECK(units_before(line, 20, PositionEncoding::utf16) == 10 + 7);  // past the end: a unit a byte
}

TEST_CASE("a unit offset is turned back into a byte offset", "[lsp-text-document]") {
  CHECK(byte_offset(line, 2, PositionEncoding::utf16) == 3);
  CHECK(byte_offset(line, 8, PositionEncoding::utf16) == 11);
  CHECK(byte_offset(line, 7, PositionEncoding::utf16) == 7);  // between the surrogates: the emoji's start
  CHECK(byte_offset(line, 7, PositionEncoding::utf32) == 11);
  CHECK(byte_offset(line, 100, PositionEncoding::utf16) == line.size());
}

TEST_CASE("bytes of no UTF-8 sequence count one unit each", "[lsp-text-document]") {
  const std::string bad =
      "a\xFF\xFE"
      "b";
  CHECK(units_before(bad, 4, PositionEncoding::utf16) == 4);
  CHECK(byte_offset(bad, 3, PositionEncoding::utf16) == 3);
}

TEST_CASE("an incremental change replaces its range", "[lsp-text-document]") {
  TextDocument d("file:///p.slp", "LET a = 1\nPRINT \"" + line + "\" a\n", 1);
  REQUIRE(d.replace(Range{{1, 19}, {1, 20}}, "b", PositionEncoding::utf16));  // the `a` after the string
  CHECK(d.line(1) == "PRINT \"" + line + "\" b");
  REQUIRE(d.replace(Range{{0, 4}, {0, 5}}, "b", PositionEncoding::utf16));
  CHECK(d.line(0) == "LET b = 1");
  REQUIRE(d.replace(Range{{5, 0}, {9, 0}}, "WAIT 1\n", PositionEncoding::utf16));  // past the end: appended
  CHECK(d.text().ends_with("\nWAIT 1\n"));
  CHECK_FALSE(d.replace(Range{{1, 3}, {0, 1}}, "x", PositionEncoding::utf16));
}

TEST_CASE("lines are found with CRLF line breaks", "[lsp-text-document]") {
  TextDocument d("file:///p.slp", "a\r\nbc\r\n", 0);
  CHECK(d.line(0) == "a");
  CHECK(d.line(1) == "bc");
  CHECK(d.line(2).empty());
  CHECK(d.line(9).empty());
}

}  // namespace
}  // namespace slp::lsp
