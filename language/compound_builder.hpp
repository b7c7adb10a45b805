#pragma once
// Builds the installed task's compound sensors (docs/definitions.md, "Compound sensors") from their
// records: each attribute's expression read with the program grammar's expression parser, reduced
// to a sum of simple sensors' attributes with constant factors (a compound of compounds expanded),
// its noise derived from its parts' (runtime/compound_sensor.hpp). Every error is reported at its
// place in the file, all of them at once: an expression that is not such a sum, an unknown sensor
// or attribute, a compound that reads itself, directly or through others.

#include <vector>

#include "grammar/definition_records.hpp"
#include "grammar/diagnostic.hpp"
#include "runtime/installed_task.hpp"

namespace slp {

// Adds the compounds to `task`, whose simple sensors and relationship blocks are built already.
void build_compounds(const std::vector<CompoundRecord>& records, InstalledTask& task,
                     std::vector<Diagnostic>& diagnostics);

}  // namespace slp
