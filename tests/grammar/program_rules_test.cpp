#include "grammar/program_rules.hpp"

#include <string>

#include <catch2/catch.hpp>
#include <tao/pegtl/contrib/analyze.hpp>

namespace slp {

namespace pegtl = tao::pegtl;
namespace r = program_rules;

namespace {

// Whether `Rule` matches all of `text`, without actions.
template <typename Rule>
bool matches_whole(const std::string& text) {
  pegtl::memory_input in(text, "test");
  try {
    return pegtl::parse<pegtl::seq<Rule, pegtl::eof>>(in);
  } catch (const r::syntax_error&) {
    return false;
  } catch (const pegtl::parse_error&) {
    return false;
  }
}

}  // namespace

TEST_CASE("the program grammar has no rule that can loop without consuming input", "[program_rules]") {
  CHECK(pegtl::analyze<r::program>(-1) == 0);
  CHECK(pegtl::analyze<r::lone_expression>(-1) == 0);
}

TEST_CASE("names may contain - and . but not end with them", "[program_rules]") {
  CHECK(matches_whole<r::name_token>("x-cofg"));
  CHECK(matches_whole<r::name_token>("end.int"));
  CHECK(matches_whole<r::name_token>("peg_index2"));
  CHECK_FALSE(matches_whole<r::name_token>("x-"));
  CHECK_FALSE(matches_whole<r::name_token>("x."));
  CHECK_FALSE(matches_whole<r::name_token>("2x"));
  CHECK_FALSE(matches_whole<r::name_token>("_x"));
}

TEST_CASE("a keyword is a whole word in any case", "[program_rules]") {
  CHECK(matches_whole<r::kw_move>("MOVE"));
  CHECK(matches_whole<r::kw_move>("move "));
  CHECK(matches_whole<r::kw_move>("MoVe"));
  CHECK_FALSE(matches_whole<r::kw_move>("MOVES"));
  CHECK_FALSE(matches_whole<r::kw_end>("end.int"));
  CHECK_FALSE(matches_whole<r::kw_end>("end-x"));
  CHECK(matches_whole<r::kw_feed_forward>("Feed-Forward"));
  CHECK(r::kw_feed_forward::spelling == "FEED-FORWARD");
  CHECK(r::kw_move::spelling == "MOVE");
}

TEST_CASE("numbers are written as in language.md", "[program_rules]") {
  for (const char* text : {"30", "5.0", ".2", "1e-3", "2E+5", "30."}) {
    INFO(text);
    CHECK(matches_whole<r::number>(text));
  }
  CHECK_FALSE(matches_whole<r::number>("."));
  CHECK_FALSE(matches_whole<r::number>("e5"));
  CHECK_FALSE(matches_whole<r::number>("-5"));  // the sign is a unary operator
}

TEST_CASE("strings are one line with two escapes", "[program_rules]") {
  CHECK(matches_whole<r::string_literal>(R"("plain")"));
  CHECK(matches_whole<r::string_literal>(R"("a \"quote\" and a \\")"));
  CHECK_FALSE(matches_whole<r::string_literal>("\"two\nlines\""));
  CHECK_FALSE(matches_whole<r::string_literal>(R"("bad \n")"));
}

TEST_CASE("a line may continue after a comma, an open parenthesis or AND", "[program_rules]") {
  CHECK(matches_whole<r::vector>("(1,\n 2, 3)"));
  CHECK(matches_whole<r::vector>("(\n1, 2)"));
  CHECK(matches_whole<r::vector>("(1, # first\n 2)"));
  CHECK_FALSE(matches_whole<r::vector>("(1\n, 2)"));
  CHECK(matches_whole<r::test>("a AND\n b"));
  CHECK_FALSE(matches_whole<r::test>("a\n AND b"));
}

}  // namespace slp
