#pragma once
// "Did you mean ...?": the defined name nearest to a misspelt one.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace slp {

// The edit distance between two names, case-insensitive (adjacent transpositions count as one edit).
int edit_distance(std::string_view a, std::string_view b);

// Names longer than this get no suggestion: the search costs at most this many letters times the
// candidates' letters, however long the names a hostile program makes up.
inline constexpr std::size_t longest_suggested_name = 64;

// The candidate nearest to `name`, when it is near enough to be a likely misspelling
// (at most a third of the name's length in edits, so names under three letters get none, nor names
// over `longest_suggested_name`). Ties go to the first candidate.
std::optional<std::string> nearest_name(std::string_view name, const std::vector<std::string>& candidates);

// The work a run of checks may spend on suggestions, in letter pairs compared (a name's length
// times a candidate's; 1 for a candidate the length rules out): a program of 20,000 misspelt
// names, each searched among 20,000 others, would take minutes. Once it is spent, no more
// suggestions; the nearest names are never searched halfway.
struct SuggestionBudget {
  std::uint64_t letter_pairs = 100'000'000;
};
std::optional<std::string> nearest_name(std::string_view name, const std::vector<std::string>& candidates,
                                        SuggestionBudget& budget);

}  // namespace slp
