#pragma once
// Names: one rule for every part of slp that compares or suggests them (the grammar's keywords, the
// language's names, the REPL, the devices file, the command line). Names and keywords are
// case-insensitive in ASCII (language.md, *Names*); a misspelling is measured as the optimal string
// alignment distance (Damerau: insertions, deletions, substitutions and swaps of two neighbouring
// letters, each one edit), so `mvoe` is one edit from `MOVE`, as `MOVEE` is.
//
// This library is below every other (docs/building.md): it includes nothing of the project and
// links nothing, so that grammar and runtime, which never include each other, can both use it.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace slp {

// ASCII lower case; every other byte (the bytes of a UTF-8 letter among them) as it is.
constexpr char fold_letter(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

// The name folded to lower case: what two spellings of one name have in common (`Puma`, `PUMA`).
std::string fold_case(std::string_view name);
// Whether `a` and `b` are one name, ignoring case.
bool same_name(std::string_view a, std::string_view b);
// Whether `name` begins with `prefix`, ignoring case (completion).
bool begins_with_name(std::string_view name, std::string_view prefix);
// Case-insensitive order, then the spelling, so that the order is total (listings, completion).
bool before_ignoring_case(std::string_view a, std::string_view b);

// The optimal string alignment distance between two names, ignoring case (a swap of two
// neighbouring letters counts as one edit).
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

// The keyword nearest to `word`, or empty when none is near: keywords are few and short, so a word
// of at most 4 letters may be 1 edit away, a longer one 2 (`PRNT` is `PRINT`, `ACHEIVING` is
// `ACHIEVING`, `X` is nothing). A keyword of two words (`END IF`) is also matched written as one
// (`ENDIF`). Ties go to the first keyword; words over `longest_suggested_name` get none.
std::string_view nearest_keyword(std::string_view word, std::span<const std::string_view> keywords);

}  // namespace slp
