#pragma once
// Whether the lines `slp repl` has collected form a complete chunk it can run: every block a
// statement opened (IF, REPEAT, FOR, WHILE, TASK) closed by its END, and the last line not left
// open by a trailing `,`, `(` or AND (language.md). Decided from the words alone, before parsing,
// so that a block with a syntax error inside still collects up to its END and is reported whole.
//
// The words are read as the grammar places them (grammar/program_rules.hpp):
// - a block opens only at a statement position: the start of a line, or right after THEN, ELSE,
//   TIMES, a TASK's name or a FOR/WHILE head (a statement keyword ends the head), or a closer.
//   So `USE TASK "f"` opens nothing, and `ELSE IF` continues its IF;
// - `END` closes a block only when IF, REPEAT, FOR, WHILE or TASK follows it on the line:
//   `END INDEXING s` is a statement and `MOVE puma TO end` names a state;
// - a word right after OF is always a name (`... OF end`, a sensor called `if`);
// - strings and comments are skipped.
// A closer with no open block counts nothing; the parser reports it when the chunk runs.

#include <string_view>

namespace slp {

struct ChunkScan {
  int open_blocks = 0;     // blocks opened and not yet closed
  bool continued = false;  // the text ends in `,`, `(` or AND: the statement goes on
  bool empty = true;       // nothing but blanks and comments

  bool complete() const { return open_blocks == 0 && !continued; }
};

ChunkScan scan_chunk(std::string_view text);

}  // namespace slp
