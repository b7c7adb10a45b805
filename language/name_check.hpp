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
#include "language/resolution.hpp"

namespace slp {

// What a check found besides its diagnostics.
struct CheckResult {
  // What each name of the program was bound to, by its id (the tree is not written).
  Bindings bindings;
  // CheckContext's slots, grown by the names the program adds.
  NameSlots variable_slots;
  NameSlots task_slots;
  // The states the program's TEACH and DEFINE create that the state table has no slot for yet, in
  // the order of the slots the checks bound them to (from the table's slot_count() on). The
  // caller reserves them (StateTable::reserve, in this order) before the program runs.
  std::vector<std::string> reserved_states;
  // With CheckContext::list_unknown_states: every use of a state the state file lacks (and the
  // program does not teach), in the order of the walk, repeats included (`slp define states`).
  std::vector<const Name*> unknown_states;
  // With CheckContext::list_names: every name bound, in the order of the walk (a name bound twice,
  // `puma` of `x OF puma`, may be listed twice).
  std::vector<const Name*> bound_names;
};

// Appends the errors and warnings of `program` to `diagnostics`. Names of the cell are checked
// only against the parts of `cell` that are present (no task file: actuators and sensors are not
// checked; no state file: states are not).
CheckResult check_names(const Program& program, const CellDefinitions& cell,
                        std::vector<Diagnostic>& diagnostics, CheckContext context = {});

}  // namespace slp
