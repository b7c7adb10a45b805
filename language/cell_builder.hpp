#pragma once
// Builds the runtime's cell definitions from the parsed definition records: sensors with their
// compiled size functions, actuators, relationships, states and taught positions. Every error the
// runtime's validation finds is reported at the record it came from.

#include <iosfwd>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "grammar/diagnostic.hpp"
#include "grammar/source.hpp"
#include "language/definition_files.hpp"
#include "runtime/installed_task.hpp"
#include "runtime/state.hpp"

namespace slp {

// docs/definitions.md, *Numbers*: every number of a definition other than a count, an address or an
// activation is at most this in magnitude (mm, degrees, variances, sensor units): far beyond any
// cell, and small enough that nothing the engine derives from the definitions (a speed, a frame, a
// gain) overflows. A larger one is an error at the number's vector or line.
inline constexpr double definition_value_limit = 1e9;

struct CellDefinitions {
  std::optional<InstalledTask> task;          // none without a task file
  std::optional<StateTable> states;           // none without a state file
  std::optional<std::string> positions_file;  // the taught positions' file, as named; none without one
  // Reported at the file already, so not again at each use (one mistake, one error): a positions
  // file in force that has errors (no position is known), and the keys of the states a position
  // names that the state file does not define.
  bool positions_unusable = false;
  std::set<std::string> positions_without_state;
};

CellDefinitions build_cell(const DefinitionRecords& records, std::vector<Diagnostic>& diagnostics);

// The definition files of the command line alone (no program: `slp config`, `slp slave`), read
// into `load` and, without errors, built into `cell`; the diagnostics printed on `err`. Returns 0,
// 1 (errors) or 2 (a file could not be read).
int load_command_line_cell(const DefinitionPaths& paths, SourceMap& sources, DefinitionLoad& load,
                           CellDefinitions& cell, std::ostream& err);

// Why a state of `cell` has no taught position: "the positions file `layup.pos` gives none", or "no
// positions file is in force (USE POSITIONS or --positions)".
std::string missing_position_reason(const CellDefinitions& cell);

// A diagnostic of an expression parsed on its own (one line of a definition file), moved to where
// the expression stands: `at` is its first character.
Diagnostic placed_in_line(Diagnostic d, SourcePosition at);

// A sensor's `size`, `range`, `met` and `free` lines (simple or compound), each error reported at its
// line; the free-space readings after the ranges they must lie in.
void apply_extension_lines(Sensor& sensor, const std::vector<SizeFunctionRecord>& size_functions,
                           const std::vector<RangeRecord>& ranges, const std::vector<MetRecord>& met_bands,
                           const std::vector<FreeReadingRecord>& free_readings,
                           std::vector<Diagnostic>& diagnostics);
// The `mask` lines (docs/definitions.md, "Extension lines"), checked by the record builder; an
// error at its line for one the sensor refuses.
void apply_masks(Sensor& sensor, const std::vector<MaskRecord>& masks, std::vector<Diagnostic>& diagnostics);

// Compiles a size function's text (an expression in `error`, files.md). Reports errors at the
// expression's place in its file and returns an empty function.
SizeFunction compile_size_function(const SizeFunctionRecord& record, std::vector<Diagnostic>& diagnostics);

}  // namespace slp
