#include "names/names.hpp"

#include <catch2/catch.hpp>

#include <random>
#include <string>

namespace slp {

TEST_CASE("edit distance counts insertions, deletions, substitutions and swaps", "[names]") {
  CHECK(edit_distance("puma", "puma") == 0);
  CHECK(edit_distance("PUMA", "puma") == 0);
  CHECK(edit_distance("pumo", "puma") == 1);
  CHECK(edit_distance("pmua", "puma") == 1);
  CHECK(edit_distance("pum", "puma") == 1);
  CHECK(edit_distance("", "abc") == 3);
  CHECK(edit_distance("camera", "force") == 6);
}

TEST_CASE("the nearest defined name is suggested only when it is close", "[names]") {
  const std::vector<std::string> actuators = {"puma", "table"};
  CHECK(nearest_name("pumo", actuators) == "puma");
  CHECK(nearest_name("tabel", actuators) == "table");
  CHECK_FALSE(nearest_name("gripper", actuators).has_value());
  CHECK_FALSE(nearest_name("x", {}).has_value());
  CHECK_FALSE(nearest_name("y", {"x"}).has_value());
  CHECK(nearest_name("pum", actuators) == "puma");
}

TEST_CASE("a name longer than the longest suggested gets no suggestion, however near", "[names]") {
  const std::string name(longest_suggested_name + 1, 'a');
  std::string misspelt = name;
  misspelt.back() = 'b';
  CHECK_FALSE(nearest_name(misspelt, {name}).has_value());
  const std::string longest(longest_suggested_name, 'a');
  std::string near = longest;
  near.back() = 'b';
  CHECK(nearest_name(near, {longest}) == longest);
}

TEST_CASE("two names of 100,000 letters are compared in bounded work", "[names]") {
  // Was a full 100,000 x 100,000 table (64 s in `slp check`); now no comparison at all.
  const std::string defined(100'000, 'a');
  std::string used = defined;
  used.back() = 'b';
  CHECK_FALSE(nearest_name(used, {defined}).has_value());
  CHECK_FALSE(nearest_name("pumo", {defined, used}).has_value());
}

TEST_CASE("suggestions stop when their budget is spent, never halfway through a search", "[names]") {
  const std::vector<std::string> actuators = {"puma", "table"};
  // Exactly one search of `pumo`: `puma` (4 x 4 letters, distance 1), then `table`, too long for
  // a distance under 1 (1).
  SuggestionBudget budget{4 * 4 + 1};
  CHECK(nearest_name("pumo", actuators, budget) == "puma");
  CHECK(budget.letter_pairs == 0);
  CHECK_FALSE(nearest_name("pumo", actuators, budget).has_value());
  SuggestionBudget short_budget{4 * 4};  // `puma` fits, `table` does not: no half answer
  CHECK_FALSE(nearest_name("tabel", {"puma", "table"}, short_budget).has_value());
  CHECK(short_budget.letter_pairs == 0);
}

TEST_CASE("the bounded search suggests what a full comparison with every candidate would", "[names]") {
  std::mt19937 random(13);  // seeded: the same names every run
  const auto random_name = [&](std::size_t length) {
    std::string name;
    for (std::size_t i = 0; i < length; ++i) name += static_cast<char>('a' + random() % 4);
    return name;
  };
  for (int round = 0; round < 300; ++round) {
    std::vector<std::string> candidates;
    for (int i = 0; i < 8; ++i) candidates.push_back(random_name(1 + random() % 12));
    const std::string name = random_name(3 + random() % 10);
    const int limit = static_cast<int>(name.size()) / 3;
    std::optional<std::string> expected;
    int best = limit + 1;
    for (const std::string& c : candidates) {
      const int d = edit_distance(name, c);
      if (d < best) {
        best = d;
        expected = c;
      }
    }
    INFO(name);
    CHECK(nearest_name(name, candidates) == expected);
  }
}

TEST_CASE("names are folded to ASCII lower case, other bytes as they are", "[names]") {
  CHECK(fold_case("Puma_2.A-b") == "puma_2.a-b");
  CHECK(fold_case("GR\xc3\x96SSE") == "gr\xc3\x96sse");  // `Ö` is not a name's letter: kept
  CHECK(same_name("START", "start"));
  CHECK_FALSE(same_name("start", "starts"));
  CHECK(begins_with_name("FEED-FORWARD", "fee"));
  CHECK_FALSE(begins_with_name("fe", "fee"));
  CHECK(before_ignoring_case("apple", "Banana"));
  CHECK(before_ignoring_case("Apple", "apple"));  // one name folded: the spelling decides
  CHECK_FALSE(before_ignoring_case("apple", "apple"));
}

TEST_CASE("a keyword is suggested for a misspelling of one or two edits, swaps among them", "[names]") {
  static constexpr std::string_view keywords[] = {"END IF", "MOVE", "PRINT", "ACHIEVING", "END"};
  CHECK(nearest_keyword("mvoe", keywords) == "MOVE");  // a swap is one edit
  CHECK(nearest_keyword("MOVEE", keywords) == "MOVE");
  CHECK(nearest_keyword("PRNT", keywords) == "PRINT");
  CHECK(nearest_keyword("ACHEIVING", keywords) == "ACHIEVING");
  CHECK(nearest_keyword("achievign", keywords) == "ACHIEVING");
  CHECK(nearest_keyword("ENDIF", keywords) == "END IF");  // two words written as one
  CHECK(nearest_keyword("emvo", keywords).empty());       // two edits in four letters: too far
  CHECK(nearest_keyword("frobnicate", keywords).empty());
  CHECK(nearest_keyword("", keywords).empty());
  CHECK(nearest_keyword(std::string(longest_suggested_name + 1, 'm'), keywords).empty());
}

}  // namespace slp
