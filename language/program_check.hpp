#pragma once
// Everything `slp check` does to one program, and what `slp run` does before anything moves:
// parse, read the definition files, build the cell, resolve every name (language.md, *Errors*).

#include <cstddef>
#include <filesystem>
#include <optional>
#include <vector>

#include "grammar/ast.hpp"
#include "grammar/diagnostic.hpp"
#include "grammar/source.hpp"
#include "language/cell_builder.hpp"
#include "language/definition_files.hpp"
#include "language/name_check.hpp"

namespace slp {

// A state the program moves to (MOVE ... TO) that has no taught position and that the program never
// teaches (TEACH, DEFINE): its first motion stops the run (language.md, MOVE).
struct UntaughtMotion {
  const State* state;
  const Name* first_use;                          // as the first motion spells it
  const SourceRange* first_motion;                // where `slp check` warns
  const SourceRange* every_run_motion = nullptr;  // a motion of the program itself to it, if any
};
// In source order, each state once. None when the positions file has errors (reported there).
std::vector<UntaughtMotion> untaught_motions(const Program& program, const CellDefinitions& cell);

// A motion every run reaches (a statement of the program itself) to a state with no taught position
// that the program never teaches: the check's warning, and the error `slp run` gives instead of
// starting when the state still has none once the cell has started (`--resume` may restore one).
struct CertainStop {
  std::string state;   // its key
  Diagnostic warning;  // as it is among the diagnostics
  Diagnostic error;
};

struct CheckedProgram {
  Program program;
  DefinitionRecords records;
  CellDefinitions cell;                     // built from the records
  std::vector<Diagnostic> diagnostics;      // syntax, definition files, names; in source order per file
  bool unreadable_definition_file = false;  // a definition file could not be read (exit status 2)
  bool definitions_checked = false;         // names were resolved against definitions
  std::size_t statement_count = 0;          // every statement, nested ones included
  // What the checks bound each name of the program to, by its id (language/resolution.hpp).
  Bindings bindings;
  std::vector<const Name*> bound_names;  // with `list_names`: every name bound (CheckResult)
  // What the checks bound the program's variables and tasks to (language/name_check.hpp); the
  // states it teaches have their slots in `cell.states` already.
  NameSlots variable_slots;
  NameSlots task_slots;
  std::vector<CertainStop> certain_stops;  // in source order
};

CheckedProgram check_program_file(const SourceFile& source, const std::filesystem::path& folder,
                                  const DefinitionPaths& command_line, SourceMap& sources,
                                  bool list_names = false);

// What `slp check` reports of one program (docs/commands.md, `slp check`), and the language
// server (lsp/) of a document: check_program_file's diagnostics with no_definitions_warning() in
// source order among the program's own, and a warning on a program that has no statements.
CheckedProgram check_program(const SourceFile& source, const std::filesystem::path& folder,
                             const DefinitionPaths& command_line, SourceMap& sources,
                             bool list_names = false);

// The first name of the cell (an actuator, a sensor or a state) that `block` uses, in the order of
// its statements; null when it names none.
const Name* first_cell_name(const Block& block);

// A program that names devices or states but loads no definition files is checked for its syntax
// only: said as a warning at the first such name (docs/commands.md, `slp check`).
std::optional<Diagnostic> no_definitions_warning(const CheckedProgram& checked);

// Every statement of `block`, nested ones included.
std::size_t count_statements(const Block& block);

}  // namespace slp
