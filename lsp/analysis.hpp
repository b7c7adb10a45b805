#pragma once
// One open program checked as `slp check` checks it (language/program_check.hpp, check_program)
// and what the editor features need of the result: its diagnostics in the client's positions, the
// word under a position and what it names in the program and its cell.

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

// Checks `text` as the program at `path` (absolute). Definition files are read from the disk.
std::unique_ptr<Analysis> analyze(const std::filesystem::path& path, std::string text);

// What a definition file open in the editor is by its name (`.itask`, `.states`, `.pos`, and
// the original names `itask`, `taskrt`, `states`): the word of its USE statement, or none.
std::optional<std::string_view> definition_file_kind(const std::filesystem::path& path);

// Checks the definition file at `path` (read from the disk) as a program holding only `USE kind
// "path"` would: its own errors are the notes of that USE, at their places in the file.
std::unique_ptr<Analysis> analyze_definition_file(const std::filesystem::path& path, std::string_view kind);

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

// A name under a place of a line: the bytes [begin, end) of the line (grammar/program_rules.hpp's
// name_token: a letter, then letters, digits, `_` and `-` or `.` joiners).
struct Word {
  std::string text;
  std::string key;  // lower case
  std::size_t begin = 0;
  std::size_t end = 0;
};
std::optional<Word> word_at(std::string_view line, std::size_t byte);

// Calls `f` with each statement of `block`, nested ones included, before those nested in it.
void for_each_statement(const Block& block, const std::function<void(const Statement&)>& f);

// Where a name is defined: a state in the state file and in the positions file (or at the TEACH or
// DEFINE that defines it), a sensor or an actuator in the installed task, a task at its TASK line,
// a variable at its first LET. The first kind the name is, in that order; empty when none.
enum class NameKind { none, state, sensor, actuator, task, variable };
struct NameDefinition {
  NameKind kind = NameKind::none;
  std::vector<SourceRange> places;  // each a name as written there
};
NameDefinition find_definition(const Analysis& analysis, std::string_view key);

// Every place of the document's text where `key` stands as a name, in order (not in comments or
// strings): 0-based lines and byte ranges of them.
struct WordPlace {
  std::size_t line = 0;
  std::size_t begin = 0;
  std::size_t end = 0;
};
std::vector<WordPlace> word_places(std::string_view text, std::string_view key);

}  // namespace slp::lsp
