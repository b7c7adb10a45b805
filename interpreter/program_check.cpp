#include "interpreter/program_check.hpp"

#include <algorithm>

#include "grammar/parse.hpp"
#include "interpreter/cell_builder.hpp"
#include "interpreter/name_check.hpp"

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

CheckedProgram check_program_file(const SourceFile& source, const std::filesystem::path& folder,
                                  const DefinitionPaths& command_line, SourceMap& sources) {
  CheckedProgram checked;
  ParseResult parsed = parse(source);
  checked.program = std::move(parsed.program);
  checked.diagnostics = std::move(parsed.diagnostics);
  checked.statement_count = count_statements(checked.program.statements);

  DefinitionLoad load = load_definition_files(checked.program, folder, command_line, sources);
  checked.unreadable_definition_file = load.unreadable_command_line_file;
  checked.records = std::move(load.records);
  for (Diagnostic& d : load.diagnostics) checked.diagnostics.push_back(std::move(d));
  if (checked.records.any()) {
    checked.cell = build_cell(checked.records, checked.diagnostics);
    checked.definitions_checked = true;
  }
  check_names(checked.program, checked.cell, checked.diagnostics);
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
