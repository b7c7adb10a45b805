#pragma once
// Builds the runtime's cell definitions from the parsed definition records: sensors with their
// compiled size functions, actuators, relationships, states and taught positions. Every error the
// runtime's validation finds is reported at the record it came from.

#include <optional>
#include <vector>

#include "grammar/diagnostic.hpp"
#include "grammar/source.hpp"
#include "interpreter/definition_files.hpp"
#include "runtime/installed_task.hpp"
#include "runtime/state.hpp"

namespace slp {

struct CellDefinitions {
  std::optional<InstalledTask> task;  // none without a task file
  std::optional<StateTable> states;   // none without a state file
};

CellDefinitions build_cell(const DefinitionRecords& records, std::vector<Diagnostic>& diagnostics);

// Compiles a size function's text (an expression in `error`, files.md). Reports errors at the
// expression's place in its file and returns an empty function.
SizeFunction compile_size_function(const SizeFunctionRecord& record, std::vector<Diagnostic>& diagnostics);

}  // namespace slp
