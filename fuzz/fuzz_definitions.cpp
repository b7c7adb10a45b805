// Fuzz target: every definition-file parser (files.md). The first byte modulo 5 chooses the
// format, the rest is the file: `A` an actuator (`.act`), `B` a sensor (`.sen`), `C` an installed
// task (`itask`), `D` state parameters (`states`, `taskrt`), `E` taught positions (`.pos`), as
// fuzz/make_corpus writes the seeds. A file that parses is built into a cell with the lay-up
// cell's other files, as `slp check` and `slp run` would, and the simulated cell is started on it.

#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include "fuzz/fuzz_support.hpp"
#include "grammar/definition_parse.hpp"
#include "language/cell_builder.hpp"
#include "runtime/simulated_cell.hpp"

namespace {

using namespace slp;

constexpr const char* file_names[] = {"fuzz.act", "fuzz.sen", "fuzz.itask", "fuzz.states", "fuzz.pos"};

// Builds the cell and starts the simulation on it; the errors are the input's, not the target's.
void build(const DefinitionRecords& records, std::vector<Diagnostic>& diagnostics) {
  CellDefinitions cell = build_cell(records, diagnostics);
  if (has_errors(diagnostics) || !cell.task || !cell.states) return;
  try {
    SimulatedCell simulation(*cell.task, *cell.states);
  } catch (const std::exception&) {  // a size function the simulation cannot invert, ...
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fuzz::layup_cell();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return -1;  // not added to the corpus
  const fuzz::LayupCell& layup = fuzz::layup_cell();
  const int kind = data[0] % 5;  // `A` is 65
  SourceMap sources;
  const SourceFile& source =
      sources.add(file_names[kind], std::string(reinterpret_cast<const char*>(data + 1), size - 1));
  DefinitionRecords records = layup.records;
  std::vector<Diagnostic> diagnostics;
  bool parsed = false;
  switch (kind) {
    case 0: {
      auto result = parse_actuator_file(source);
      diagnostics = std::move(result.diagnostics);
      if ((parsed = result.record.has_value())) records.task->actuators.push_back(std::move(*result.record));
      break;
    }
    case 1: {
      auto result = parse_sensor_file(source);
      diagnostics = std::move(result.diagnostics);
      if ((parsed = result.record.has_value())) records.task->sensors.push_back(std::move(*result.record));
      break;
    }
    case 2: {
      auto result = parse_installed_task(source);
      diagnostics = std::move(result.diagnostics);
      if ((parsed = result.record.has_value())) records.task = std::move(result.record);
      break;
    }
    case 3: {
      auto result = parse_state_file(source);
      diagnostics = std::move(result.diagnostics);
      if ((parsed = result.record.has_value())) records.states = std::move(result.record);
      break;
    }
    default: {
      auto result = parse_positions_file(source);
      diagnostics = std::move(result.diagnostics);
      if ((parsed = result.record.has_value())) records.positions = std::move(result.record);
      break;
    }
  }
  if (parsed) build(records, diagnostics);
  fuzz::print_everything(diagnostics, sources);
  return 0;
}
