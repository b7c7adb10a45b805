#pragma once
// Everything `slp check` does to one program, and what `slp run` does before anything moves:
// parse, read the definition files, build the cell, resolve every name (language.md, *Errors*).

#include <cstddef>
#include <filesystem>
#include <vector>

#include "grammar/ast.hpp"
#include "grammar/diagnostic.hpp"
#include "grammar/source.hpp"
#include "language/cell_builder.hpp"
#include "language/definition_files.hpp"
#include "language/name_check.hpp"

namespace slp {

struct CheckedProgram {
  Program program;
  DefinitionRecords records;
  CellDefinitions cell;                     // built from the records
  std::vector<Diagnostic> diagnostics;      // syntax, definition files, names; in source order per file
  bool unreadable_definition_file = false;  // a definition file could not be read (exit status 2)
  bool definitions_checked = false;         // names were resolved against definitions
  std::size_t statement_count = 0;          // every statement, nested ones included
  // What the checks bound the program's variables and tasks to (language/name_check.hpp); the
  // states it teaches have their slots in `cell.states` already.
  NameSlots variable_slots;
  NameSlots task_slots;
};

CheckedProgram check_program_file(const SourceFile& source, const std::filesystem::path& folder,
                                  const DefinitionPaths& command_line, SourceMap& sources);

// Every statement of `block`, nested ones included.
std::size_t count_statements(const Block& block);

}  // namespace slp
