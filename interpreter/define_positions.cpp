// Taught positions (docs/definitions.md, *Taught positions*): `slp define positions PROGRAM`, which
// asks where each state the program moves to and has no position stands, and the REPL's `:teach`,
// which writes where an actuator stands as a state's position. Both write the positions file
// atomically, a state's line replaced where the file has one, else added at its end.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "grammar/definition_parse.hpp"
#include "grammar/parse.hpp"
#include "interpreter/define_command.hpp"
#include "interpreter/define_drafts.hpp"
#include "language/cell_builder.hpp"
#include "language/diagnostic_output.hpp"
#include "language/file_io.hpp"
#include "language/program_check.hpp"
#include "names/names.hpp"
#include "runtime/named_table.hpp"

namespace slp {

namespace fs = std::filesystem;
using namespace drafts;

namespace {

std::size_t offset_of(const SourceFile& file, SourcePosition position) {
  const std::string_view line = file.line(position.line);
  return static_cast<std::size_t>(line.data() - file.text().data()) +
         static_cast<std::size_t>(position.column - 1);
}

std::string position_line(const std::string& name, const std::vector<std::string>& numbers) {
  return fmt::format("{} ({})", name, fmt::join(numbers, ", "));
}

// The positions file `existing` (named `path` in messages) with `name` at `numbers`.
std::string positions_with(const std::string& existing, const std::string& path, const std::string& name,
                           const std::vector<std::string>& numbers) {
  const SourceFile file(path, existing);
  const DefinitionResult<PositionsFileRecord> parsed = parse_positions_file(file);
  if (auto error = first_error(parsed.diagnostics)) {
    throw DefineError(
        fmt::format("the positions file `{}` has errors ({}); nothing is written", path, *error), 1);
  }
  if (parsed.record) {
    for (const PositionRecord& p : parsed.record->positions) {
      if (p.name.key != fold_case(name)) continue;
      // The file's spelling of the name stays; its line is replaced.
      const std::size_t begin = offset_of(file, p.range.begin);
      const std::size_t end = offset_of(file, p.range.end);
      return existing.substr(0, begin) + position_line(p.name.spelling, numbers) + existing.substr(end);
    }
  }
  return ending_line(existing) + position_line(name, numbers) + "\n";
}

std::optional<std::string> positions_file_error(const std::string& text) {
  const SourceFile file(draft_name, text);
  return first_error(parse_positions_file(file).diagnostics);
}

std::string file_text_or_empty(const fs::path& path) {
  std::error_code error;
  if (fs::symlink_status(path, error).type() == fs::file_type::not_found) return {};
  const FileText text = read_file_text(path.string());
  if (!text.text) {
    throw DefineError(fmt::format("cannot read the positions file `{}`: {}", path.string(), text.error), 2);
  }
  return *text.text;
}

// The cell's checks of a taught position (its limits): `state` with a state file of that state
// alone and a positions file of that position.
std::optional<std::string> position_error(const std::string& state, const std::vector<std::string>& numbers) {
  const SourceFile positions(draft_name, position_line(state, numbers) + "\n");
  const SourceFile states(
      draft_name, fmt::format("{} (0, 0, 0, 0, 0, 0)\n(0, 0, 0, 0, 0, 0)\n(0, 0, 0, 0, 0, 0)\n", state));
  DefinitionResult<PositionsFileRecord> p = parse_positions_file(positions);
  DefinitionResult<StateFileRecord> s = parse_state_file(states);
  if (auto error = first_error(p.diagnostics)) return error;
  if (auto error = first_error(s.diagnostics)) return error;
  DefinitionRecords records;
  records.positions = std::move(p.record);
  records.states = std::move(s.record);
  std::vector<Diagnostic> diagnostics;
  build_cell(records, diagnostics);
  return first_error(diagnostics);
}

}  // namespace

namespace drafts {

std::optional<fs::path> definition_file_of(const Program& program, const fs::path& folder,
                                           const DefinitionPaths& paths, UseKind kind) {
  const std::optional<std::string>& given = kind == UseKind::task     ? paths.task
                                            : kind == UseKind::states ? paths.states
                                                                      : paths.positions;
  if (given) return fs::path(*given);
  std::vector<Diagnostic> ignored;
  for (const UseStatement* use : use_statements(program, ignored)) {
    if (use->kind != kind) continue;
    fs::path path = use->path.value;
    if (path.is_relative()) path = folder / path;
    return path;
  }
  return std::nullopt;
}

std::string positions_file_with(const fs::path& path, const std::vector<TaughtPosition>& positions) {
  std::string text = file_text_or_empty(path);
  for (const TaughtPosition& p : positions) text = positions_with(text, path.string(), p.state, p.numbers);
  if (auto e = positions_file_error(text)) {
    throw DefineError(fmt::format("the positions file would not be valid: {}", *e), 1);
  }
  return text;
}

std::string ask_position(Dialogue& dialogue, const std::string& state, bool optional,
                         std::vector<std::string>& numbers) {
  const std::string answer =
      dialogue.ask({fmt::format("the taught position of `{}` (x y z o a t, mm and Z-Y-Z degrees)", state),
                    optional ? std::optional<std::string>("") : std::nullopt, optional ? "none" : ""},
                   [optional, &state](const std::string& a) -> std::optional<std::string> {
                     if (optional && a.empty()) return std::nullopt;
                     const VectorAnswer v = vector_answer(a);
                     if (auto e = numbers_error(v, 6)) return e;
                     return position_error(state, v.items);
                   });
  numbers = answer.empty() ? std::vector<std::string>{} : vector_answer(answer).items;
  return answer;
}

}  // namespace drafts

std::string teach_position(const DefinitionPaths& paths, const std::string& state, const Vector6& pose) {
  if (!paths.positions) {
    throw DefineError(
        "no positions file is in force: start the session with --positions FILE, or `USE POSITIONS \"FILE\"` "
        "(it is created when it does not exist)",
        2);
  }
  if (!paths.states) throw DefineError("no state file is in force: a taught position is a state's", 2);
  // The state file's own states only: a position the file lacks a state for is an error there.
  DefinitionPaths states_only;
  states_only.states = paths.states;
  SourceMap sources;
  const DefinitionLoad load = load_definition_files(Program{}, {}, states_only, sources);
  bool known = false;
  if (load.records.states) {
    for (const StateRecord& r : load.records.states->states) known = known || r.name.key == fold_case(state);
  }
  if (!known) {
    throw DefineError(fmt::format("`{}` is not a state of the state file `{}`: a taught position is one of "
                                  "its states' (`:define states PROGRAM` adds states)",
                                  state, *paths.states),
                      1);
  }
  std::vector<std::string> numbers;
  for (int i = 0; i < 6; ++i) numbers.push_back(format_number(pose[i]));
  const fs::path path = *paths.positions;
  write_definition(path, positions_file_with(path, {{state, numbers}}));
  return path.string();
}

PositionsDefined define_positions(Dialogue& dialogue, const DefineOptions& options, std::ostream& err) {
  const std::string& program = options.program;
  const FileText text = read_file_text(program);
  if (!text.text) throw DefineError(fmt::format("cannot read the program `{}`: {}", program, text.error), 2);
  SourceMap sources;
  const SourceFile& source = sources.add(program, *text.text);
  ParseResult parsed = parse(source);
  if (has_errors(parsed.diagnostics)) {
    print_diagnostics(parsed.diagnostics, sources, err);
    throw DefineError(
        fmt::format("the program `{}` has errors; its positions are defined once it parses", program), 1);
  }
  const fs::path folder = fs::path(program).parent_path();
  const std::optional<fs::path> file =
      definition_file_of(parsed.program, folder, options.definitions, UseKind::positions);
  if (!file) {
    throw DefineError(fmt::format("the program `{}` names no positions file: give it `USE POSITIONS "
                                  "\"FILE\"` or use --positions FILE",
                                  program),
                      2);
  }
  DefinitionPaths paths = options.definitions;
  paths.missing_files_empty = true;  // a positions file not written yet is an empty one
  DefinitionLoad load = load_definition_files(parsed.program, folder, paths, sources);
  std::vector<Diagnostic> diagnostics = std::move(load.diagnostics);
  const CellDefinitions cell = build_cell(load.records, diagnostics);
  if (has_errors(diagnostics)) {
    print_diagnostics(diagnostics, sources, err);
    throw DefineError("the definition files have errors; positions are defined once they load",
                      load.unreadable_file ? 2 : 1);
  }
  const std::vector<UntaughtMotion> untaught = untaught_motions(parsed.program, cell);
  PositionsDefined result;
  if (untaught.empty()) {
    dialogue.say(fmt::format("every state `{}` moves to has a taught position or is taught by it", program));
    return result;
  }
  std::vector<std::string> names;
  for (const UntaughtMotion& u : untaught) names.push_back(u.state->name());
  dialogue.say(fmt::format("`{}` has no position for {} state{} that `{}` moves to: {}", file->string(),
                           names.size(), names.size() == 1 ? "" : "s", program, fmt::join(names, ", ")));
  std::vector<TaughtPosition> taught;
  for (const std::string& name : names) {
    TaughtPosition p{name, {}};
    ask_position(dialogue, name, false, p.numbers);
    taught.push_back(std::move(p));
  }
  const std::string written = positions_file_with(*file, taught);
  dialogue.finish();
  write_definition(*file, written);
  result.file = file->string();
  result.states = names;
  return result;
}

}  // namespace slp
