#pragma once
// From the collected items of a definition file to its records, with the checks the grammar
// cannot make: counts against what follows, vector sizes, address ranges, names that are unknown
// or defined twice (files.md). Internal to grammar/; no PEGTL here. Frame orthonormality, bottom
// rows and negative variances are left to the runtime, which knows what they mean.

#include <vector>

#include "grammar/definition_collector.hpp"
#include "grammar/definition_records.hpp"
#include "grammar/diagnostic.hpp"

namespace slp {

// Each appends its errors to `diagnostics` and returns the record as far as it could be built.
// Items a syntax error cut short are left out and not checked.
SensorRecord build_sensor(const RawSensor& raw, bool in_installed_task, std::vector<Diagnostic>& diagnostics);
ActuatorRecord build_actuator(const RawActuator& raw, std::vector<Diagnostic>& diagnostics);
InstalledTaskRecord build_installed_task(const RawDefinitions& raw, std::vector<Diagnostic>& diagnostics);
StateFileRecord build_state_file(const RawDefinitions& raw, std::vector<Diagnostic>& diagnostics);
PositionsFileRecord build_positions_file(const RawDefinitions& raw, std::vector<Diagnostic>& diagnostics);

}  // namespace slp
