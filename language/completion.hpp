#pragma once
// Completion in context, for every front end that offers it (the REPL's tab, an editor's
// completion through the language server): plain functions from the text before and after the
// word being typed to the sorted candidates (docs/repl.md, *Completion*).

#include <string>
#include <string_view>
#include <vector>

#include "language/cell_builder.hpp"

namespace slp {

// The names a session knows, spelled as first defined.
struct SessionNames {
  std::vector<std::string> actuators;
  std::vector<std::string> sensors;
  std::vector<std::string> attributes;  // of every sensor, each once
  std::vector<std::string> states;
  std::vector<std::string> variables;  // with the built-in `cycle`
  std::vector<std::string> tasks;
  // Each sensor's attributes, in the order of `sensors`.
  std::vector<std::vector<std::string>> sensor_attributes;
  // Digital I/O (language.md, *Digital I/O*): the devices, and each device's inputs and outputs in
  // the order of `io_devices`.
  std::vector<std::string> io_devices;
  std::vector<std::vector<std::string>> device_inputs;
  std::vector<std::vector<std::string>> device_outputs;

  // All of them, in the order above.
  std::vector<std::string> all() const;
};

// The names of `cell` (its actuators, sensors and their attributes, I/O devices and channels,
// states) and the built-in variable `cycle`; no tasks.
SessionNames cell_names_for_completion(const CellDefinitions& cell);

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

// Where the end of `before` (the text of a line before the word) stands: in code, inside a string
// (`"` ... with `\"` escaped) or in a comment (`#` outside strings).
enum class CompletionPlace { code, string, comment };
CompletionPlace completion_place(std::string_view before);

// What completes `word` in a statement whose text before it on the line is `before` and behind it
// `after` (the REPL's rules, docs/repl.md): the statement keywords at its start; actuators after
// `MOVE`, `HALT`, `INITIALIZE`, `STOP` and `SPEED OF`; states after `TO` (not in `SET` or `FOR`),
// `TEACH`, `SHIFT`, `INDEX`, `AT`, `BY` of an index; the sensors (and states for a component `x` ...
// `t`) after `OF`, never a keyword; attributes after `BETWEEN`, after `IN` in `ACHIEVING`, and
// before `OF sensor` (that sensor's); tasks after `PERFORM`; else keywords and every name.
std::vector<std::string> complete_statement(std::string_view before, std::string_view word,
                                            const SessionNames& names, std::string_view after = {});

}  // namespace slp
