#pragma once
// The parsers of the definition files (files.md): sensor (`.sen`), actuator (`.act`), installed
// task (`itask`), state parameters (`taskrt`, `states`) and taught positions (`.pos`).
// docs/definitions.md describes the formats as accepted here, including comments and the
// extension lines. No state survives a call.

#include <optional>
#include <vector>

#include "grammar/definition_records.hpp"
#include "grammar/diagnostic.hpp"
#include "grammar/source.hpp"

namespace slp {

// `record` is present exactly when `diagnostics` holds no error. The diagnostics list every error
// the parser found, in source order: after a syntax error it resumes at the next state, position,
// relationship block, actuator, sensor or extension line where it can.
template <class Record>
struct DefinitionResult {
  std::optional<Record> record;
  std::vector<Diagnostic> diagnostics;
};

DefinitionResult<SensorRecord> parse_sensor_file(const SourceFile& source);
DefinitionResult<ActuatorRecord> parse_actuator_file(const SourceFile& source);
DefinitionResult<InstalledTaskRecord> parse_installed_task(const SourceFile& source);
DefinitionResult<StateFileRecord> parse_state_file(const SourceFile& source);
DefinitionResult<PositionsFileRecord> parse_positions_file(const SourceFile& source);

}  // namespace slp
