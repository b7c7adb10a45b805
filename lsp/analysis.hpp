#pragma once
// One open program checked as `slp check` checks it (language/program_check.hpp, check_program)
// and what the editor features need of the result: its diagnostics in the client's positions, the
// name under a position and what the checks bound it to in the program and its cell.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "grammar/source.hpp"
#include "language/program_check.hpp"
#include "lsp/json_rpc.hpp"
#include "lsp/text_document.hpp"

namespace slp::lsp {

struct Analysis {
  std::filesystem::path path;  // the document's, absolute: its USE files resolve against its folder
  SourceMap sources;           // the document (named by `path`) and every definition file read
  const SourceFile* source = nullptr;
  CheckedProgram checked;
};

// The definition files open in the editor, by absolute, normal path: their text, unsaved edits
// included, is what the programs that USE them are checked against (DefinitionPaths::open_files).
using OpenFiles = std::map<std::string, std::string>;

// Checks `text` as the program at `path` (absolute). Definition files are read from `open` when
// there, else from the disk. The names the checks bind are listed (CheckedProgram::bound_names).
std::unique_ptr<Analysis> analyze(const std::filesystem::path& path, std::string text,
                                  const OpenFiles* open = nullptr);

// What a definition file open in the editor is by its name (`.itask`, `.states`, `.pos`, and
// the original names `itask`, `taskrt`, `states`): the word of its USE statement, or none.
std::optional<std::string_view> definition_file_kind(const std::filesystem::path& path);

// Checks the definition file at `path` (from `open` when there, else from the disk) as a program
// holding only `USE kind "path"` would: its own errors are the notes of that USE, at their places
// in the file.
std::unique_ptr<Analysis> analyze_definition_file(const std::filesystem::path& path, std::string_view kind,
                                                  const OpenFiles* open = nullptr);

// A sensor's or an actuator's own file (`.sen`, `.act`; docs/definitions.md), which no program
// USEs: the file's kind, or none.
enum class PartFile { sensor, actuator };
std::optional<PartFile> part_file_kind(const std::filesystem::path& path);
// Checks `text` as the part file at `path`: its diagnostics are the file's own, at their places.
std::unique_ptr<Analysis> analyze_part_file(const std::filesystem::path& path, PartFile kind,
                                            std::string text);

// An LSP Range of a language range, its columns counted in `encoding` on the lines of `sources`
// (byte columns when the file is not there); an end before the beginning is the beginning.
Json lsp_range(const SourceRange& range, const SourceMap& sources, PositionEncoding encoding);

// The URI a diagnostic's file is published under (its name made absolute and normal).
std::string uri_of_file(std::string_view file_name);

// The LSP diagnostics of the check, by the URI of the file they stand in (the document's own
// always among them, perhaps empty). Each is `slp check`'s: its place, its severity, its message as
// message_text() prints it, its notes as relatedInformation. A note that stands in another file
// (an error of a USE file, in that file) is also a diagnostic of that file.
std::map<std::string, Json> lsp_diagnostics(const Analysis& analysis, PositionEncoding encoding);

// Calls `f` with each statement of `block`, nested ones included, before those nested in it.
void for_each_statement(const Block& block, const std::function<void(const Statement&)>& f);

// A name of the document as the checks bound it (CheckedProgram::bindings): the one whose range
// holds the 0-based `line` and byte `byte` of it (a place just after a name is in it); null when
// none there was bound.
const Name* bound_name_at(const Analysis& analysis, std::size_t line, std::size_t byte);

// Where a bound name is defined, by what the checks bound it to (not by its word: a variable
// named like a state goes to its LET, a name in another case to the same definition): a state in
// the state file and in the positions file (or at the first TEACH or DEFINE that makes it), a
// sensor, an actuator, a sensor's attribute or an I/O channel in the installed task, a task at its
// TASK line, a variable at the parameter or LOCAL of the task it is used in, else at its first LET
// or FOR. `none` for a component (`x OF ...`), `cycle`, ON and OFF.
enum class NameKind { none, state, sensor, actuator, attribute, io_channel, task, variable };
struct NameDefinition {
  NameKind kind = NameKind::none;
  std::vector<SourceRange> places;  // each a name as written there
};
NameDefinition definition_of(const Analysis& analysis, const Name& name);

// Every name of the document bound to what `name` is bound to, in source order.
std::vector<const Name*> uses_of(const Analysis& analysis, const Name& name);

}  // namespace slp::lsp
