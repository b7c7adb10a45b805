#pragma once
// The evaluator: executes a checked program's statements against the live cell (language.md). It
// is handed what it may touch: the definitions in force, the live cell, the variables (their
// values by slot) and the tasks defined; it reports a runtime error at the statement, reading or
// fault site it happened at. The session (language/session.hpp) checks each chunk and hands it
// here.

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "grammar/ast.hpp"
#include "grammar/source.hpp"
#include "language/cell_builder.hpp"
#include "language/live_cell.hpp"
#include "language/resolution.hpp"
#include "language/run_events.hpp"
#include "language/run_options.hpp"
#include "language/variables.hpp"

namespace slp {

// What one execution (a cycle of `slp run`, a REPL chunk) may touch.
struct EvaluatorContext {
  const CellDefinitions& definitions;
  const InstalledTask& task;  // the definitions' task, or an empty one
  StateTable& states;         // the definitions' states, or an empty table
  // The live cell; empty until `start_cell` starts it (a cell on the bus is reached at the first
  // statement that needs it, docs/devices.md).
  std::optional<LiveCell>& cell;
  // Starts `cell` for the definitions in force; false after reporting why it could not.
  const std::function<bool()>& start_cell;
  Variables& variables;
  const Tasks& tasks;
  const Bindings& bindings;  // what the checks bound the names of the statements to
  const RunOptions& options;
  const SourceMap& sources;  // for messages that quote the program
  std::ostream& out;         // PRINT's lines
  std::ostream& err;         // the runtime error's diagnostic
  // Called after each statement that ran to its end without an error (the REPL's `:verbose on`).
  const std::function<void(const Statement&)>& after_statement;
  // Told what happens (a servo's start, a guard's stop, a fault, ...: run_events.hpp); null: none.
  EventSink* events = nullptr;
};

// How an execution ended.
struct ExecutionOutcome {
  bool ok = true;
  // A run that a stop ended: 128 + the signal, 1 a stop at the `--step` prompt; 0 when none did.
  int stop_status = 0;
  bool stop_emergency = false;  // the stop was an emergency: no report
};

// Executes `block` as program cycle `cycle` (the value of `cycle`). A runtime error is reported on
// context.err (the actuators are halted) and ends the execution: `ok` is false; so does a cell
// that could not be started (reported by start_cell).
ExecutionOutcome execute_block(const Block& block, int cycle, EvaluatorContext& context);

}  // namespace slp
