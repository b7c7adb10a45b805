#include "language/json.hpp"

#include <catch2/catch.hpp>
#include <limits>

namespace slp {

TEST_CASE("strings are escaped for JSON", "[json]") {
  CHECK(json_string("plain") == "\"plain\"");
  CHECK(json_string("say \"hi\"\\") == "\"say \\\"hi\\\"\\\\\"");
  CHECK(json_string("a\nb\tc") == "\"a\\nb\\tc\"");
  CHECK(json_string(std::string("\x01", 1)) == "\"\\u0001\"");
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
