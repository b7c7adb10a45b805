#pragma once
// Finding and reading the definition files a program runs against: its USE statements and the
// command line's --task/--states/--positions (which win), parsed into records.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "grammar/ast.hpp"
#include "grammar/definition_records.hpp"
#include "grammar/diagnostic.hpp"
#include "grammar/source.hpp"

namespace slp {

struct DefinitionPaths {
  std::optional<std::string> task;       // installed task file
  std::optional<std::string> states;     // state parameter file
  std::optional<std::string> positions;  // taught positions
  // A state or positions file in force that does not exist is read as an empty one (`slp define
  // states` and `slp define positions`, which are about to create it), not as an error.
  bool missing_files_empty = false;
  // Definition files open in an editor, by their absolute, normal path (the language server): their
  // text as it stands there, unsaved edits included, is read instead of the disk's.
  const std::map<std::string, std::string>* open_files = nullptr;
};

struct DefinitionRecords {
  std::optional<InstalledTaskRecord> task;
  std::optional<StateFileRecord> states;
  std::optional<PositionsFileRecord> positions;
  std::vector<std::string> files;             // the files read, in order, for reports
  std::optional<std::string> positions_file;  // the taught positions' file, as named
  // A state file is in force but could not be read or has errors (reported at the file): its
  // states are not known, so neither the positions nor the program's uses of states are checked
  // against them (one mistake, one error).
  bool states_unusable = false;
  bool positions_unusable = false;  // the same for a positions file: no state's position is known

  bool any() const { return task || states || positions; }
};

struct DefinitionLoad {
  DefinitionRecords records;
  std::vector<Diagnostic> diagnostics;
  bool unreadable_file = false;  // a USE or command-line file could not be read: exit status 2
};

// The USE statements of `program`, wherever they stand (language.md: evaluated before anything
// else). A second USE of the same kind is an error.
std::vector<const UseStatement*> use_statements(const Program& program, std::vector<Diagnostic>& diagnostics);

// Reads and parses every definition file. A USE file that cannot be read or does not parse is
// reported at the USE statement, with a note per error at the file's own position; a command-line
// file's errors are reported in the file itself. Relative USE paths resolve against
// `program_folder`. Every file read is added to `sources` so diagnostics can quote it.
DefinitionLoad load_definition_files(const Program& program, const std::filesystem::path& program_folder,
                                     const DefinitionPaths& command_line, SourceMap& sources);

}  // namespace slp
