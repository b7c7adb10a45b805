#pragma once
// "Did you mean ...?": the defined name nearest to a misspelt one.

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

}  // namespace slp
