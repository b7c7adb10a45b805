#include "names/names.hpp"

#include <algorithm>

namespace slp {

namespace {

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
      const int cost = fold_letter(a[i - 1]) == fold_letter(b[j - 1]) ? 0 : 1;
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, previous[j - 1] + cost});
      if (i > 1 && j > 1 && fold_letter(a[i - 1]) == fold_letter(b[j - 2]) &&
          fold_letter(a[i - 2]) == fold_letter(b[j - 1])) {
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

std::string fold_case(std::string_view name) {
  std::string folded(name);
  for (char& c : folded) c = fold_letter(c);
  return folded;
}

bool same_name(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(),
                                            [](char x, char y) { return fold_letter(x) == fold_letter(y); });
}

bool begins_with_name(std::string_view name, std::string_view prefix) {
  return prefix.size() <= name.size() && same_name(name.substr(0, prefix.size()), prefix);
}

bool before_ignoring_case(std::string_view a, std::string_view b) {
  const auto folded_less = [](char x, char y) { return fold_letter(x) < fold_letter(y); };
  if (std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end(), folded_less)) return true;
  if (std::lexicographical_compare(b.begin(), b.end(), a.begin(), a.end(), folded_less)) return false;
  return a < b;
}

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

std::string_view nearest_keyword(std::string_view word, std::span<const std::string_view> keywords) {
  std::string_view best;
  if (word.empty() || word.size() > longest_suggested_name) return best;
  int best_distance = word.size() <= 4 ? 2 : 3;  // at most 1 edit for short words, 2 otherwise
  for (const std::string_view keyword : keywords) {
    const int bound = best_distance - 1;
    int d = distance_within(word, keyword, bound);
    if (const std::size_t blank = keyword.find(' '); blank != std::string_view::npos) {
      std::string joined(keyword);
      joined.erase(blank, 1);
      d = std::min(d, distance_within(word, joined, bound));
    }
    if (d < best_distance) {
      best = keyword;
      best_distance = d;
      if (d == 0) break;
    }
  }
  return best;
}

}  // namespace slp
