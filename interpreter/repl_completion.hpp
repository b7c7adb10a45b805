#pragma once
// Tab completion in `slp repl`: plain functions from what has been typed to the sorted candidates,
// so that they are tested without a terminal. repl_line_editor.cpp hands them to libedit. The rules
// of a statement are the language's (language/completion.hpp), shared with the language server.

#include <string>
#include <string_view>
#include <vector>

#include "language/completion.hpp"

namespace slp {

class Session;

// The names of the session's cell, its variables (with `cycle`) and its tasks.
SessionNames session_names(const Session& session);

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
