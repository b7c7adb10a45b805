#pragma once
// `slp check FILE...` (cli.md): parse each program and, when definitions are available, check it
// against them. Nothing runs and nothing moves.

#include <deque>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "grammar/source.hpp"
#include "language/definition_files.hpp"
#include "language/program_check.hpp"

namespace slp {

enum class DiagnosticFormat { text, json };

struct CheckOptions {
  std::vector<std::string> files;  // `-` is standard input
  DefinitionPaths definitions;     // --task, --states, --positions (override USE)
  DiagnosticFormat format = DiagnosticFormat::text;
  bool verbose = false;
};

// What a check has read and built: the sources and every program with its cell. Owned by the caller
// so that `slp check` can exit without tearing down the trees of a large program.
struct CheckResults {
  SourceMap sources;
  std::deque<CheckedProgram> programs;  // a deque: programs are moved in, never relocated
};

// Returns the exit status: 0 clean (warnings allowed), 1 errors reported, 2 a file could not be read.
int run_check(const CheckOptions& options, std::ostream& out, std::ostream& err, CheckResults& results);
int run_check(const CheckOptions& options, std::ostream& out, std::ostream& err);

}  // namespace slp
