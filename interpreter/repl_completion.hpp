#pragma once
// Tab completion in `slp repl`: plain functions from what has been typed to the sorted candidates,
// so that they are tested without a terminal. repl_line_editor.cpp hands them to libedit.

#include <string>
#include <string_view>
#include <vector>

namespace slp {

class Interpreter;

// The names a session knows, spelled as first defined.
struct SessionNames {
  std::vector<std::string> actuators;
  std::vector<std::string> sensors;
  std::vector<std::string> attributes;  // of every sensor, each once
  std::vector<std::string> states;
  std::vector<std::string> variables;  // with the built-in `cycle`
  std::vector<std::string> tasks;

  // All of them, in the order above.
  std::vector<std::string> all() const;
};

SessionNames session_names(const Interpreter& interpreter);

// Every keyword of the language (language.md), upper case, with the functions `ABS` ... `ROUND`.
const std::vector<std::string_view>& language_keywords();

// The words that complete `prefix`, ignoring case: every keyword (upper case, or lower case when
// the prefix is typed in lower case) and every name as given. Sorted ignoring case, each word once
// (a name wins over the keyword it spells, as a state may be called `end`). An empty prefix
// matches everything.
std::vector<std::string> completion_candidates(std::string_view prefix,
                                               const std::vector<std::string>& names);

// What replaces the typed word when `candidates` (from the functions here) are offered for it: the
// longest beginning they share, ignoring case, spelled as the first candidate spells it; the typed
// word itself when they share no more than it. (libedit's own choice is case-sensitive, so `st`
// with `STACK` and `states` would get nothing.)
std::string common_completion(std::string_view typed, const std::vector<std::string>& candidates);

struct LineCompletion {
  std::vector<std::string> candidates;
  bool file_names = false;  // complete a file name instead (`:load`, inside a string)
};

// What completes `word` when `before` is the text of the line in front of it: a `:` command at the
// start of a line, a file for `:load` and inside a string (`USE TASK "...`), a state then a sensor
// for `:pair`, else keywords and every name of the session.
LineCompletion complete_line(std::string_view before, std::string_view word, const SessionNames& names);

}  // namespace slp
