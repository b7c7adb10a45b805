// `slp define states PROGRAM` (docs/commands.md): the dialogue that adds the states a program
// names to its state file, and the offer of `slp run` and the REPL's `:load` to do so.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <set>

#include "grammar/parse.hpp"
#include "interpreter/define_command.hpp"
#include "interpreter/define_drafts.hpp"
#include "language/cell_builder.hpp"
#include "language/diagnostic_output.hpp"
#include "language/file_io.hpp"
#include "language/name_check.hpp"
#include "names/names.hpp"
#include "runtime/named_table.hpp"

namespace slp {

namespace fs = std::filesystem;
using namespace drafts;

namespace {

struct MissingStates {
  std::optional<fs::path> file;            // the state file in force
  std::vector<std::string> states;         // as the program first spells them
  std::optional<fs::path> positions_file;  // the positions file in force, if any
  std::set<std::string> positioned;        // keys of the states it gives a position
};

// The states `program` names that its state file lacks, found by the checks of `slp check`. Throws
// DefineError after printing the errors of the program or of its definition files.
MissingStates missing_states(const std::string& program, const DefinitionPaths& given, std::ostream& err,
                             bool program_use_wins = false) {
  const std::string name = program == "-" ? "<stdin>" : program;
  const FileText text = read_file_text(program);
  if (!text.text) throw DefineError(fmt::format("cannot read the program `{}`: {}", program, text.error), 2);
  SourceMap sources;
  const SourceFile& source = sources.add(name, *text.text);
  ParseResult parsed = parse(source);
  if (has_errors(parsed.diagnostics)) {
    print_diagnostics(parsed.diagnostics, sources, err);
    throw DefineError(
        fmt::format("the program `{}` has errors; its states are defined once it parses", program), 1);
  }
  const fs::path folder = program == "-" ? fs::current_path() : fs::path(program).parent_path();
  // In a REPL session a program's USE replaces the session's file of that kind (docs/repl.md).
  DefinitionPaths definitions = given;
  if (program_use_wins) {
    std::vector<Diagnostic> ignored;
    for (const UseStatement* use : use_statements(parsed.program, ignored)) {
      if (use->kind == UseKind::task) definitions.task.reset();
      if (use->kind == UseKind::states) definitions.states.reset();
      if (use->kind == UseKind::positions) definitions.positions.reset();
    }
  }
  MissingStates missing;
  missing.file = definition_file_of(parsed.program, folder, definitions, UseKind::states);
  if (!missing.file) return missing;
  missing.positions_file = definition_file_of(parsed.program, folder, definitions, UseKind::positions);
  DefinitionPaths paths = definitions;
  paths.missing_files_empty = true;
  DefinitionLoad load = load_definition_files(parsed.program, folder, paths, sources);
  std::vector<Diagnostic> diagnostics = std::move(load.diagnostics);
  // The taught positions name the states the file is about to get: not an error here.
  if (load.records.positions) {
    for (const PositionRecord& p : load.records.positions->positions) missing.positioned.insert(p.name.key);
  }
  load.records.positions.reset();
  const CellDefinitions cell = build_cell(load.records, diagnostics);
  if (has_errors(diagnostics)) {
    print_diagnostics(diagnostics, sources, err);
    throw DefineError("the definition files have errors; states are defined once they load",
                      load.unreadable_file ? 2 : 1);
  }
  CheckContext context;
  context.sources = &sources;
  context.list_unknown_states = true;
  std::vector<Diagnostic> ignored;
  const CheckResult checked = check_names(parsed.program, cell, ignored, std::move(context));
  // A state named like a device of the cell is not missing but a second thing of one name
  // (`` `feeder` is an I/O device, not a state ``): said, not skipped (issue 24).
  std::erase_if(ignored, [](const Diagnostic& d) { return !d.message.ends_with(", not a state"); });
  if (!ignored.empty()) {
    print_diagnostics(ignored, sources, err);
    throw DefineError("one name is one thing in a cell: a state cannot be named like a device; rename it", 1);
  }
  std::set<std::string> seen;
  for (const Name* use : checked.unknown_states) {
    if (seen.insert(use->key).second) missing.states.push_back(use->spelling);
  }
  return missing;
}

struct StateDraft {
  std::string name;
  std::string departure = "(0, 0, 0, 0, 0, 0)";
  std::string system_noise = "(0, 0, 0, 0, 0, 0)";
  std::string tolerance = "(0, 0, 0, 0, 0, 0)";
  std::string text() const {
    return fmt::format("{} {}\n{}\n{}\n", name, departure, system_noise, tolerance);
  }
};

std::string states_text(const std::string& existing, const std::vector<StateDraft>& states) {
  std::string text = ending_line(existing);
  for (const StateDraft& s : states) {
    if (!text.empty()) text += '\n';
    text += s.text();
  }
  return text;
}

StatesDefined ask_states(Dialogue& dialogue, const MissingStates& missing) {
  StatesDefined result;
  const fs::path& path = *missing.file;
  std::string existing;
  std::error_code error;
  if (fs::symlink_status(path, error).type() != fs::file_type::not_found) {
    const FileText text = read_file_text(path.string());
    if (!text.text)
      throw DefineError(fmt::format("cannot read the state file `{}`: {}", path.string(), text.error), 2);
    existing = *text.text;
  }
  std::vector<StateDraft> drafts;
  std::vector<TaughtPosition> positions;
  for (const std::string& name : missing.states) {
    drafts.push_back({name});
    StateDraft& draft = drafts.back();
    const auto vector = [&](std::string StateDraft::*member) {
      return [&, member](const std::string& answer) -> std::optional<std::string> {
        const VectorAnswer v = vector_answer(answer);
        if (v.error) return v.error;
        std::vector<StateDraft> trial = drafts;
        trial.back().*member = v.text();
        return state_file_error(states_text(existing, trial));
      };
    };
    draft.departure =
        vector_answer(
            dialogue.ask(
                {fmt::format("the departure of `{}` (x y z o a t, mm and degrees)", name), "0 0 0 0 0 0", {}},
                vector(&StateDraft::departure)))
            .text();
    draft.system_noise =
        vector_answer(
            dialogue.ask(
                {fmt::format("the system noise of `{}` (x y z o a t, variance per cycle)", name), {}, {}},
                vector(&StateDraft::system_noise)))
            .text();
    draft.tolerance =
        vector_answer(
            dialogue.ask({fmt::format("the tolerance of `{}` (x y z o a t, mm and degrees)", name), {}, {}},
                         vector(&StateDraft::tolerance)))
            .text();
    // Where it stands, when the positions file in force gives it none (Enter: none, as TEACH or
    // `:teach` may give it later).
    if (missing.positions_file && !missing.positioned.count(fold_case(name))) {
      TaughtPosition p{name, {}};
      ask_position(dialogue, name, true, p.numbers);
      if (!p.numbers.empty()) positions.push_back(std::move(p));
    }
  }
  const std::string text = states_text(existing, drafts);
  if (auto e = state_file_error(text))
    throw DefineError(fmt::format("the state file is not valid: {}", *e), 1);
  const std::string positions_text =
      positions.empty() ? std::string() : positions_file_with(*missing.positions_file, positions);
  dialogue.finish();
  write_definition(path, text);
  result.file = path.string();
  if (!positions.empty()) {
    write_definition(*missing.positions_file, positions_text);
    result.positions_file = missing.positions_file->string();
  }
  result.states = missing.states;
  return result;
}

}  // namespace

StatesDefined define_states(Dialogue& dialogue, const DefineOptions& options, std::ostream& err) {
  const MissingStates missing = missing_states(options.program, options.definitions, err);
  if (!missing.file) {
    throw DefineError(
        fmt::format("the program `{}` names no state file: give it `USE STATES \"FILE\"` or use "
                    "--states FILE",
                    options.program),
        2);
  }
  if (missing.states.empty()) {
    dialogue.say(fmt::format("every state `{}` names is in `{}`", options.program, missing.file->string()));
    return {};
  }
  dialogue.say(fmt::format("`{}` lacks {} state{} that `{}` names: {}", missing.file->string(),
                           missing.states.size(), missing.states.size() == 1 ? "" : "s", options.program,
                           fmt::join(missing.states, ", ")));
  return ask_states(dialogue, missing);
}

bool offer_missing_states(const std::string& program, const DefinitionPaths& definitions,
                          AnswerSource& answers, std::ostream& out, std::ostream& err,
                          bool program_use_wins) {
  std::ostringstream quiet;  // the program's errors are the run's to report
  MissingStates missing;
  try {
    missing = missing_states(program, definitions, quiet, program_use_wins);
  } catch (const DefineError&) {
    return false;
  }
  if (!missing.file || missing.states.empty()) return false;
  Dialogue dialogue(answers, out);
  return reported_in_session(err, [&] {
    if (!dialogue.confirm(
            {fmt::format("`{}` lacks state{} {} that `{}` names; define {} now?", missing.file->string(),
                         missing.states.size() == 1 ? "" : "s", fmt::join(missing.states, ", "), program,
                         missing.states.size() == 1 ? "it" : "them"),
             "y",
             {}})) {
      return false;
    }
    const StatesDefined defined = ask_states(dialogue, missing);
    dialogue.say(defined.positions_file
                     ? fmt::format("wrote `{}` and `{}`", *defined.file, *defined.positions_file)
                     : fmt::format("wrote `{}`", *defined.file));
    return true;
  });
}

}  // namespace slp
