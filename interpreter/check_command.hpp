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

// The first name of the cell (an actuator, a sensor or a state) that `block` uses, in the order of
// its statements; null when it names none.
const Name* first_cell_name(const Block& block);

// A program that names devices or states but loads no definition files is checked for its syntax
// only: said as a warning at the first such name (docs/commands.md, `slp check`).
std::optional<Diagnostic> no_definitions_warning(const CheckedProgram& checked);

// Returns the exit status: 0 clean (warnings allowed), 1 errors reported, 2 a file could not be read.
int run_check(const CheckOptions& options, std::ostream& out, std::ostream& err, CheckResults& results);
int run_check(const CheckOptions& options, std::ostream& out, std::ostream& err);

}  // namespace slp
