#pragma once
// "Did you mean ...?": the defined name nearest to a misspelt one.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace slp {

// The edit distance between two names, case-insensitive (adjacent transpositions count as one edit).
int edit_distance(std::string_view a, std::string_view b);

// The candidate nearest to `name`, when it is near enough to be a likely misspelling
// (at most a third of the name's length in edits, so names under three letters get none). Ties go to the
// first candidate.
std::optional<std::string> nearest_name(std::string_view name, const std::vector<std::string>& candidates);

}  // namespace slp
