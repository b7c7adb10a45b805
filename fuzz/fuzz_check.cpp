// Fuzz target: a program as `slp check` sees it with the lay-up cell's definitions loaded: the
// parser, the USE statements (the command line's definitions win, so no file is read), the name
// and program checks, and the diagnostics printed as text and as JSON.

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_support.hpp"
#include "grammar/parse.hpp"
#include "language/definition_files.hpp"
#include "language/name_check.hpp"
#include "language/program_check.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  slp::fuzz::layup_cell();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace slp;
  const fuzz::LayupCell& layup = fuzz::layup_cell();
  SourceMap sources;
  const SourceFile& source = sources.add("fuzz.slp", std::string(reinterpret_cast<const char*>(data), size));
  ParseResult parsed = parse(source);
  std::vector<Diagnostic> diagnostics = std::move(parsed.diagnostics);
  (void)count_statements(parsed.program.statements);
  (void)use_statements(parsed.program, diagnostics);
  check_names(parsed.program, layup.cell, diagnostics);
  fuzz::print_everything(diagnostics, sources);
  return 0;
}
