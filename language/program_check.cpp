#include "language/program_check.hpp"

#include <algorithm>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "grammar/parse.hpp"
#include "language/cell_builder.hpp"
#include "language/name_check.hpp"

namespace slp {

std::size_t count_statements(const Block& block) {
  std::size_t n = 0;
  for (const Statement& s : block) {
    ++n;
    std::visit(
        [&n](const auto& node) {
          using Node = std::decay_t<decltype(node)>;
          if constexpr (std::is_same_v<Node, IfStatement>) {
            for (const IfBranch& b : node.branches) n += count_statements(b.body);
            if (node.else_body) n += count_statements(*node.else_body);
          } else if constexpr (requires { node.body; }) {
            n += count_statements(node.body);
          }
        },
        s.node);
  }
  return n;
}

namespace {

// What the warning on untaught states needs from a program: the states it moves to, each with the
// motion statement, and the states it teaches (TEACH, DEFINE) anywhere.
struct Motions {
  std::vector<std::pair<const Name*, const SourceRange*>> targets;  // in source order
  std::set<std::string> taught;                                     // keys
};

void collect_motions(const Block& block, Motions& motions) {
  for (const Statement& s : block) {
    std::visit(
        [&](const auto& node) {
          using Node = std::decay_t<decltype(node)>;
          if constexpr (std::is_same_v<Node, MoveStatement>) {
            if (node.target) motions.targets.emplace_back(&*node.target, &s.range);
          } else if constexpr (std::is_same_v<Node, TeachStatement> ||
                               std::is_same_v<Node, DefineStatement>) {
            motions.taught.insert(node.state.key);
          } else if constexpr (std::is_same_v<Node, IfStatement>) {
            for (const IfBranch& b : node.branches) collect_motions(b.body, motions);
            if (node.else_body) collect_motions(*node.else_body, motions);
          } else if constexpr (requires { node.body; }) {
            collect_motions(node.body, motions);
          }
        },
        s.node);
  }
}

// language.md, MOVE: a state moved to that has no taught position and that the program never
// teaches would stop the run at its first motion; warned about once, at that motion.
void warn_untaught_states(const Program& program, const CellDefinitions& cell,
                          std::vector<Diagnostic>& diagnostics) {
  if (!cell.states || cell.positions_unusable) return;  // a positions file with errors: reported there
  Motions motions;
  collect_motions(program.statements, motions);
  std::set<std::string> warned;
  for (const auto& [target, motion] : motions.targets) {
    const State* state = cell.states->find(target->key);
    if (!state || state->has_position() || motions.taught.count(target->key)) continue;
    if (!warned.insert(target->key).second) continue;
    diagnostics.push_back(make_warning(
        *motion, fmt::format("state `{}` has no taught position: {}, and the program never teaches it (TEACH "
                             "or DEFINE), so this motion would stop the run",
                             state->name(), missing_position_reason(cell))));
  }
}

}  // namespace

CheckedProgram check_program_file(const SourceFile& source, const std::filesystem::path& folder,
                                  const DefinitionPaths& command_line, SourceMap& sources) {
  CheckedProgram checked;
  ParseResult parsed = parse(source);
  checked.program = std::move(parsed.program);
  checked.diagnostics = std::move(parsed.diagnostics);
  checked.statement_count = count_statements(checked.program.statements);

  DefinitionLoad load = load_definition_files(checked.program, folder, command_line, sources);
  checked.unreadable_definition_file = load.unreadable_file;
  checked.records = std::move(load.records);
  for (Diagnostic& d : load.diagnostics) checked.diagnostics.push_back(std::move(d));
  if (checked.records.any()) {
    checked.cell = build_cell(checked.records, checked.diagnostics);
    checked.definitions_checked = true;
  }
  CheckContext context;
  context.sources = &sources;
  CheckResult names = check_names(checked.program, checked.cell, checked.diagnostics, std::move(context));
  checked.variable_slots = std::move(names.variable_slots);
  checked.task_slots = std::move(names.task_slots);
  warn_untaught_states(checked.program, checked.cell, checked.diagnostics);
  // The slots the checks bound the states the program teaches to (CheckResult::reserved_states).
  if (checked.cell.states) {
    for (const std::string& name : names.reserved_states) checked.cell.states->reserve(name);
  }
  // The program's own diagnostics in source order; those in other files (command-line definition
  // files) first, as they were found.
  const std::string& program_name = *source.name();
  std::stable_sort(checked.diagnostics.begin(), checked.diagnostics.end(),
                   [&program_name](const Diagnostic& a, const Diagnostic& b) {
                     const bool a_here = a.range.file && *a.range.file == program_name;
                     const bool b_here = b.range.file && *b.range.file == program_name;
                     if (a_here != b_here) return b_here;
                     if (!a_here) return false;
                     return std::pair(a.range.begin.line, a.range.begin.column) <
                            std::pair(b.range.begin.line, b.range.begin.column);
                   });
  return checked;
}

}  // namespace slp
