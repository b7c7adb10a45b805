#pragma once
// The checks `slp check` makes before anything moves (language.md, *Errors a program can
// contain*): every name resolved against the definitions in force, with "did you mean"
// suggestions; variables assigned somewhere; tasks defined once; vectors of six; constant speeds
// and loop counts in range; numbers where numbers are wanted and tests where tests are.

#include <vector>

#include "grammar/ast.hpp"
#include "grammar/diagnostic.hpp"
#include "interpreter/cell_builder.hpp"

namespace slp {

// Appends the errors and warnings of `program` to `diagnostics`. Names of the cell are checked
// only against the parts of `cell` that are present (no task file: actuators and sensors are not
// checked; no state file: states are not).
void check_names(const Program& program, const CellDefinitions& cell, std::vector<Diagnostic>& diagnostics);

}  // namespace slp
