#pragma once
// The checks `slp check` makes before anything moves (language.md, *Errors a program can
// contain*): every name resolved against the definitions in force, with "did you mean"
// suggestions; variables assigned somewhere; tasks defined once; vectors of six; constant speeds
// and loop counts in range; numbers where numbers are wanted and tests where tests are.

#include <string>
#include <vector>

#include "grammar/ast.hpp"
#include "grammar/diagnostic.hpp"
#include "grammar/source.hpp"
#include "language/cell_builder.hpp"

namespace slp {

// Appends the errors and warnings of `program` to `diagnostics`. Names of the cell are checked
// only against the parts of `cell` that are present (no task file: actuators and sensors are not
// checked; no state file: states are not).
// What an earlier part of a session has defined (the REPL): lower-case keys.
struct CheckContext {
  std::vector<std::string> variables;
  std::vector<std::string> tasks;
  const SourceMap* sources = nullptr;  // the program's text, for a constant quoted as written
  // When set: every use of a state the state file lacks (and the program does not teach), in the
  // order of the walk, repeats included (`slp define states`).
  std::vector<const Name*>* unknown_states = nullptr;
};

void check_names(const Program& program, const CellDefinitions& cell, std::vector<Diagnostic>& diagnostics,
                 const CheckContext& context = {});

}  // namespace slp
