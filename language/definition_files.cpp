#include "language/definition_files.hpp"

#include <fmt/format.h>
#include <array>

#include "grammar/definition_parse.hpp"
#include "language/file_io.hpp"

namespace slp {

namespace {

std::string_view kind_word(UseKind kind) {
  switch (kind) {
    case UseKind::task:
      return "TASK";
    case UseKind::states:
      return "STATES";
    case UseKind::positions:
      return "POSITIONS";
  }
  return "TASK";
}

std::string_view file_description(UseKind kind) {
  switch (kind) {
    case UseKind::task:
      return "installed task file";
    case UseKind::states:
      return "state parameter file";
    case UseKind::positions:
      return "taught positions file";
  }
  return "file";
}

void collect_uses(const Block& block, std::array<const UseStatement*, 3>& seen,
                  std::vector<const UseStatement*>& uses, std::vector<Diagnostic>& diagnostics);

template <class Node>
void collect_body(const Node& node, std::array<const UseStatement*, 3>& seen,
                  std::vector<const UseStatement*>& uses, std::vector<Diagnostic>& diagnostics) {
  collect_uses(node.body, seen, uses, diagnostics);
}

void collect_uses(const Block& block, std::array<const UseStatement*, 3>& seen,
                  std::vector<const UseStatement*>& uses, std::vector<Diagnostic>& diagnostics) {
  for (const Statement& statement : block) {
    if (const auto* use = std::get_if<UseStatement>(&statement.node)) {
      const auto slot = static_cast<std::size_t>(use->kind);
      if (const UseStatement* first = seen[slot]) {
        Diagnostic d =
            make_error(use->path.range, fmt::format("a second `USE {}`: a program uses one {}",
                                                    kind_word(use->kind), file_description(use->kind)));
        d.notes.push_back(make_note(first->path.range, "the first is here"));
        diagnostics.push_back(std::move(d));
        continue;
      }
      seen[slot] = use;
      uses.push_back(use);
    } else if (const auto* branch = std::get_if<IfStatement>(&statement.node)) {
      for (const IfBranch& b : branch->branches) collect_uses(b.body, seen, uses, diagnostics);
      if (branch->else_body) collect_uses(*branch->else_body, seen, uses, diagnostics);
    } else if (const auto* s = std::get_if<RepeatStatement>(&statement.node)) {
      collect_body(*s, seen, uses, diagnostics);
    } else if (const auto* s = std::get_if<ForStatement>(&statement.node)) {
      collect_body(*s, seen, uses, diagnostics);
    } else if (const auto* s = std::get_if<WhileStatement>(&statement.node)) {
      collect_body(*s, seen, uses, diagnostics);
    } else if (const auto* s = std::get_if<TaskStatement>(&statement.node)) {
      collect_body(*s, seen, uses, diagnostics);
    } else if (const auto* s = std::get_if<SafetyStatement>(&statement.node)) {
      collect_body(*s, seen, uses, diagnostics);
    } else if (const auto* s = std::get_if<TryStatement>(&statement.node)) {
      collect_body(*s, seen, uses, diagnostics);
      for (const FaultHandler& h : s->handlers) collect_uses(h.body, seen, uses, diagnostics);
    }
  }
}

// Whether `path` is a state or positions file that does not exist and is to be read as an empty
// one; if so, the empty one is in `records`.
bool missing_file(UseKind kind, const std::filesystem::path& path, const DefinitionPaths& command_line,
                  DefinitionRecords& records) {
  std::error_code error;
  if (kind == UseKind::task || !command_line.missing_files_empty ||
      std::filesystem::symlink_status(path, error).type() != std::filesystem::file_type::not_found) {
    return false;
  }
  if (kind == UseKind::states) {
    records.states.emplace();
  } else {
    records.positions.emplace();
    records.positions_file = path.string();
  }
  return true;
}

// The file at `path`: an editor's text when it is open there (DefinitionPaths::open_files), else
// the disk's.
FileText read_definition_file(const std::filesystem::path& path, const DefinitionPaths& command_line) {
  if (command_line.open_files) {
    std::error_code error;
    const std::filesystem::path absolute = std::filesystem::absolute(path, error);
    const auto open = command_line.open_files->find((error ? path : absolute).lexically_normal().string());
    if (open != command_line.open_files->end()) return FileText{open->second, {}};
  }
  return read_file_text(path.string());
}

// Parses `source` as a file of `kind` into `records`; returns its diagnostics.
std::vector<Diagnostic> parse_into(UseKind kind, const SourceFile& source, DefinitionRecords& records) {
  switch (kind) {
    case UseKind::task: {
      auto result = parse_installed_task(source);
      records.task = std::move(result.record);
      return std::move(result.diagnostics);
    }
    case UseKind::states: {
      auto result = parse_state_file(source);
      records.states = std::move(result.record);
      return std::move(result.diagnostics);
    }
    case UseKind::positions: {
      auto result = parse_positions_file(source);
      records.positions = std::move(result.record);
      records.positions_file = *source.name();
      return std::move(result.diagnostics);
    }
  }
  return {};
}

}  // namespace

std::vector<const UseStatement*> use_statements(const Program& program,
                                                std::vector<Diagnostic>& diagnostics) {
  std::array<const UseStatement*, 3> seen{};
  std::vector<const UseStatement*> uses;
  collect_uses(program.statements, seen, uses, diagnostics);
  return uses;
}

DefinitionLoad load_definition_files(const Program& program, const std::filesystem::path& program_folder,
                                     const DefinitionPaths& command_line, SourceMap& sources) {
  DefinitionLoad load;
  const std::array<const std::optional<std::string>*, 3> given = {&command_line.task, &command_line.states,
                                                                  &command_line.positions};
  bool states_in_force = command_line.states.has_value();
  bool positions_in_force = command_line.positions.has_value();
  // The command line wins over USE (language.md, *Definitions in force*).
  for (const UseStatement* use : use_statements(program, load.diagnostics)) {
    states_in_force = states_in_force || use->kind == UseKind::states;
    positions_in_force = positions_in_force || use->kind == UseKind::positions;
    if (*given[static_cast<std::size_t>(use->kind)]) continue;
    std::filesystem::path path = use->path.value;
    if (path.is_relative()) path = program_folder / path;
    if (missing_file(use->kind, path, command_line, load.records)) continue;
    const FileText file = read_definition_file(path, command_line);
    if (!file.text) {
      load.diagnostics.push_back(
          make_error(use->path.range, fmt::format("cannot read the {} `{}`: {}", file_description(use->kind),
                                                  use->path.value, file.error)));
      load.unreadable_file = true;
      continue;
    }
    load.records.files.push_back(path.string());
    const SourceFile& source = sources.add(path.string(), *file.text);
    std::vector<Diagnostic> errors = parse_into(use->kind, source, load.records);
    if (errors.empty()) continue;
    Diagnostic d = make_error(
        use->path.range, fmt::format("the {} `{}` has errors", file_description(use->kind), use->path.value));
    for (Diagnostic& e : errors) {
      e.severity = Severity::note;
      d.notes.push_back(std::move(e));
    }
    load.diagnostics.push_back(std::move(d));
  }
  for (std::size_t slot = 0; slot < given.size(); ++slot) {
    if (!*given[slot]) continue;
    const std::string& path = **given[slot];
    const auto kind = static_cast<UseKind>(slot);
    if (missing_file(kind, path, command_line, load.records)) continue;
    const FileText file = read_definition_file(path, command_line);
    if (!file.text) {
      load.diagnostics.push_back(
          make_error(SourceRange{std::make_shared<const std::string>(path), {}, {}},
                     fmt::format("cannot read the {}: {}", file_description(kind), file.error)));
      load.unreadable_file = true;
      continue;
    }
    load.records.files.push_back(path);
    const SourceFile& source = sources.add(path, *file.text);
    for (Diagnostic& e : parse_into(kind, source, load.records)) load.diagnostics.push_back(std::move(e));
  }
  load.records.states_unusable = states_in_force && !load.records.states;
  load.records.positions_unusable = positions_in_force && !load.records.positions;
  return load;
}

}  // namespace slp
