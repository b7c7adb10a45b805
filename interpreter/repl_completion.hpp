#pragma once
// Tab completion in `slp repl`: plain functions from what has been typed to the sorted candidates,
// so that they are tested without a terminal. repl_line_editor.cpp hands them to libedit.

#include <string>
#include <string_view>
#include <vector>

namespace slp {

class Session;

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

SessionNames session_names(const Session& session);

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
  bool file_names = false;  // complete a file name instead (`:load`, inside a string): file_candidates()
  bool in_string = false;   // the file name stands in a string: a file completes with the closing `"`
};

// What completes `word` when `before` is the text of the line in front of it and `after` the text
// behind it: a `:` command at the start of a line, a file for `:load` and inside a string (`USE
// TASK "...`), a state then a sensor for `:pair`. In a statement, what the words before it want
// (docs/repl.md): the statement keywords at its start; actuators after `MOVE`, `HALT`,
// `INITIALIZE`, `STOP` and `SPEED OF`; states after `TO` (not in `SET` or `FOR`), `TEACH`, `SHIFT`,
// `INDEX`, `AT`, `BY` of an index; the sensors (and states for a component `x` ... `t`) after `OF`,
// never a keyword; attributes after `BETWEEN`, after `IN` in `ACHIEVING`, and before `OF sensor`
// (that sensor's); tasks after `PERFORM`; else keywords and every name of the session.
LineCompletion complete_line(std::string_view before, std::string_view word, const SessionNames& names,
                             std::string_view after = {});

// The files and folders whose path begins with `typed` (`programs/la`), as `typed`'s folder part
// followed by each entry's name; a folder ends in `/`, so that completion goes on into it. Entries
// beginning with `.` only when the typed name does. Sorted.
std::vector<std::string> file_candidates(std::string_view typed);

}  // namespace slp
