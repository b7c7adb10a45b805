#pragma once
// `slp check FILE...` (cli.md): parse each program and, when definitions are available, check it
// against them. Nothing runs and nothing moves.

#include <iosfwd>
#include <string>
#include <vector>

#include "interpreter/definition_files.hpp"

namespace slp {

enum class DiagnosticFormat { text, json };

struct CheckOptions {
  std::vector<std::string> files;  // `-` is standard input
  DefinitionPaths definitions;     // --task, --states, --positions (override USE)
  DiagnosticFormat format = DiagnosticFormat::text;
  bool verbose = false;
};

// Returns the exit status: 0 clean (warnings allowed), 1 errors reported, 2 a file could not be read.
int run_check(const CheckOptions& options, std::ostream& out, std::ostream& err);

}  // namespace slp
