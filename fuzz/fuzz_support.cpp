#include "fuzz/fuzz_support.hpp"

#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "grammar/ast.hpp"
#include "language/diagnostic_output.hpp"

namespace slp::fuzz {

const LayupCell& layup_cell() {
  static const LayupCell* const cell = [] {
    auto* loaded = new LayupCell;
    DefinitionLoad load = load_definition_files(Program{}, {}, layup_paths(), loaded->sources);
    std::vector<Diagnostic> diagnostics = std::move(load.diagnostics);
    loaded->records = std::move(load.records);
    loaded->cell = build_cell(loaded->records, diagnostics);
    if (!diagnostics.empty() || !loaded->cell.task || !loaded->cell.states) {
      print_diagnostics(diagnostics, loaded->sources, std::cerr);
      std::fprintf(stderr, "fuzz: the lay-up cell in %s/definitions/layup does not load\n", SLP_SOURCE_DIR);
      std::abort();
    }
    return loaded;
  }();
  return *cell;
}

void print_everything(const std::vector<Diagnostic>& diagnostics, const SourceMap& sources) {
  NullStream out;
  print_diagnostics(diagnostics, sources, out);
  out << diagnostics_json(diagnostics, sources);
}

}  // namespace slp::fuzz
