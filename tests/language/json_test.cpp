#include "language/json.hpp"

#include <catch2/catch.hpp>
#include <limits>
#include <string>

namespace slp {

TEST_CASE("strings are escaped for JSON", "[json]") {
  CHECK(json_string("plain") == "\"plain\"");
  CHECK(json_string("say \"hi\"\\") == "\"say \\\"hi\\\"\\\\\"");
  CHECK(json_string("a\nb\tc") == "\"a\\nb\\tc\"");
  CHECK(json_string(std::string("\x01", 1)) == "\"\\u0001\"");
}

TEST_CASE("a byte to escape is escaped wherever it falls in a long string", "[json]") {
  // Long strings are scanned eight bytes at a time: each special byte at each place of a word.
  for (const std::string special : {"\"", "\\", "\n", "\x01", "\x1f", "\xff", "\xC3\xA9"}) {
    for (std::size_t at = 0; at <= 24; ++at) {
      const std::string s = std::string(at, 'a') + special + std::string(24 - at, ' ');
      const std::string escaped = special == "\""     ? "\\\""
                                  : special == "\\"   ? "\\\\"
                                  : special == "\n"   ? "\\n"
                                  : special == "\x01" ? "\\u0001"
                                  : special == "\x1f" ? "\\u001f"
                                  : special == "\xff" ? "\\\\xff"
                                                      : special;
      INFO(at);
      std::string expected(1, '"');
      expected += std::string(at, 'a');
      expected += escaped;
      expected += std::string(24 - at, ' ');
      expected += '"';
      CHECK(json_string(s) == expected);
    }
  }
  CHECK(json_string("a plain string of more than eight bytes, ~ and DEL \x7f too") ==
        "\"a plain string of more than eight bytes, ~ and DEL \x7f too\"");
}

TEST_CASE("a JSON string is valid UTF-8 whatever the bytes", "[json]") {
  CHECK(json_string("caf\xC3\xA9") == "\"caf\xC3\xA9\"");
  CHECK(json_string("a\xff"
                    "b") == "\"a\\\\xffb\"");              // the text \xff
  CHECK(json_string("\xE2\x82") == "\"\\\\xe2\\\\x82\"");  // a sequence cut short
  CHECK(json_string(std::string("\0", 1)) == "\"\\u0000\"");
}

TEST_CASE("numbers are written in the shortest exact form", "[json]") {
  CHECK(json_number(42) == "42");
  CHECK(json_number(0.5) == "0.5");
  CHECK(json_number(0.1) == "0.1");
  CHECK(json_number(-1e-06) == "-1e-06");
  CHECK(json_number(std::numeric_limits<double>::quiet_NaN()) == "null");
}

TEST_CASE("the writer separates members and nests", "[json]") {
  JsonWriter w;
  w.begin_object().key("a").value(1).key("b").begin_array().value("x").value(true).null().end_array();
  w.key("c").begin_object().end_object().end_object();
  CHECK(w.text() == "{\"a\": 1, \"b\": [\"x\", true, null], \"c\": {}}");
}

}  // namespace slp
