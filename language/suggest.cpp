#include "language/suggest.hpp"

#include <algorithm>
#include <cctype>

namespace slp {

namespace {

char lower(char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); }

std::size_t length_difference(std::string_view a, std::string_view b) {
  return a.size() > b.size() ? a.size() - b.size() : b.size() - a.size();
}

// The optimal string alignment distance of `a` and `b` when it is at most `bound`, otherwise some
// value above `bound`: the rows stop as soon as every cell of one exceeds the bound (no alignment
// through that row can come back under it).
int distance_within(std::string_view a, std::string_view b, int bound) {
  if (static_cast<int>(length_difference(a, b)) > bound) return bound + 1;
  const std::size_t n = b.size();
  std::vector<int> before(n + 1), previous(n + 1), current(n + 1);
  for (std::size_t j = 0; j <= n; ++j) previous[j] = static_cast<int>(j);
  int previous_minimum = 0;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    current[0] = static_cast<int>(i);
    int row_minimum = current[0];
    for (std::size_t j = 1; j <= n; ++j) {
      const int cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, previous[j - 1] + cost});
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) && lower(a[i - 2]) == lower(b[j - 1])) {
        current[j] = std::min(current[j], before[j - 2] + 1);
      }
      row_minimum = std::min(row_minimum, current[j]);
    }
    // A transposition reaches back two rows, so both must be over the bound.
    if (row_minimum > bound && previous_minimum > bound) return bound + 1;
    previous_minimum = row_minimum;
    std::swap(before, previous);
    std::swap(previous, current);
  }
  return previous[n];
}

}  // namespace

int edit_distance(std::string_view a, std::string_view b) {
  return distance_within(a, b, static_cast<int>(std::max(a.size(), b.size())));
}

std::optional<std::string> nearest_name(std::string_view name, const std::vector<std::string>& candidates) {
  SuggestionBudget unbounded{UINT64_MAX};
  return nearest_name(name, candidates, unbounded);
}

std::optional<std::string> nearest_name(std::string_view name, const std::vector<std::string>& candidates,
                                        SuggestionBudget& budget) {
  std::optional<std::string> best;
  if (name.size() > longest_suggested_name) return best;
  const int limit = static_cast<int>(name.size()) / 3;  // one edit in three letters; none for `x` or `ab`
  if (limit == 0) return best;
  int best_distance = limit + 1;
  for (const std::string& candidate : candidates) {
    // Only a candidate nearer than the best so far matters; one whose length differs by more
    // than that cannot be (each letter of difference is an edit).
    const int bound = best_distance - 1;
    const bool near_in_length = static_cast<int>(length_difference(name, candidate)) <= bound;
    const std::uint64_t cost =
        near_in_length ? std::max<std::uint64_t>(name.size() * candidate.size(), 1) : 1;
    if (cost > budget.letter_pairs) {
      budget.letter_pairs = 0;
      return std::nullopt;
    }
    budget.letter_pairs -= cost;
    if (!near_in_length) continue;
    const int d = distance_within(name, candidate, bound);
    if (d <= bound) {
      best_distance = d;
      best = candidate;
      if (d == 0) break;
    }
  }
  return best;
}

}  // namespace slp
