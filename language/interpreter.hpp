#pragma once
// The interpreter: one object that holds a run's cell (definitions, simulated cell, engine) and
// executes statements against it. `slp run` executes a whole program for N cycles; `slp repl`
// executes one chunk at a time and keeps the cell between them. No globals.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "grammar/ast.hpp"
#include "grammar/source.hpp"
#include "language/cell_builder.hpp"
#include "language/definition_files.hpp"
#include "language/name_check.hpp"
#include "language/remote_cell.hpp"
#include "language/run_trace.hpp"
#include "runtime/engine.hpp"
#include "runtime/file_system.hpp"
#include "runtime/kalman_pair.hpp"
#include "runtime/long_term_feedback.hpp"

namespace slp {

class SimulatedCell;
class Devices;
class SimulationControl;
class DeviceTap;
class TraceWriter;
class OutputFile;
class LearnedModelLock;
struct CheckedProgram;

struct RunOptions {
  DefinitionPaths definitions;  // --task, --states, --positions (override USE)
  int cycles = 1;               // --cycles
  std::uint64_t seed = 1;       // --seed
  Weighting weighting = Weighting::adaptive;
  std::optional<FeedbackMode> feedback;     // none: `thesis` with --weighting thesis, else `default`
  Estimator estimator = Estimator::filter;  // --estimator (adaptive weighting only)
  int iteration_limit = 100;                // per servo, and per WHILE loop
  double confidence = 0.95;                 // the stop by confidence (docs/model.md), 0 < C < 1
  std::optional<std::string> trace;         // --trace FILE.csv
  bool summary_json = false;                // --summary json
  std::optional<std::string> learned;       // --learned FILE
  bool resume = false;                      // --resume
  bool dry_run = false;
  bool step = false;
  bool verbose = false;
  bool report = true;  // the human report at the end of `run` (with a reporter)
  // Prints that report (or, with summary_json, the summary): the front end's
  // (interpreter/run_report.hpp). None: no report.
  RunReporter reporter;
  // PRINT's numbers: 0 the shortest form that reads back exactly (`slp run`, language.md), else
  // this many significant digits (the REPL's 6, docs/repl.md).
  int print_digits = 0;
  // --devices dds: the cell's slaves on the bus (docs/devices.md; the front end's
  // interpreter/bus_cell.hpp); none: the in-process simulated cell.
  std::optional<RemoteCell> remote;
  int jobs = 1;             // --jobs: seeds run at the same time by `--seeds`
  bool keep_going = false;  // --keep-going: a failing seed of `--seeds` is counted, not the end
  // Signals (cli.cpp, the REPL; signal_stop.hpp): asked at every statement and, through the
  // engine, at every device command. Null: nothing stops a run from outside.
  const StopRequest* stop = nullptr;

  // Statements, loop rounds and straight-line steps one execution (a cycle, a REPL chunk) may
  // take; 0 is no limit. Not a command-line option: it keeps each input of the REPL's fuzz
  // target (fuzz/) short, whatever loop the input writes.
  std::uint64_t work_limit = 0;

  // The estimator the engine uses: `thesis` weighting is the published equations.
  Estimator effective_estimator() const {
    return weighting == Weighting::thesis ? Estimator::published : estimator;
  }
  // "adaptive", or "adaptive (published estimator)" when not the default (filter): for reports.
  std::string describe_weighting() const;
  FeedbackMode effective_feedback() const {
    return feedback.value_or(weighting == Weighting::thesis ? FeedbackMode::thesis
                                                            : FeedbackMode::default_mode);
  }
};

// The first output of a run (--learned, --trace, a standard output redirected to a file) that is
// one of its inputs (the program, `definition_files`, the model of --resume, which --learned may
// rewrite) or another output, as a message `file: error: ...`; none when each output is a file of
// its own (docs/commands.md, *Files*).
std::optional<std::string> run_output_clash(const std::string& program,
                                            const std::vector<std::string>& definition_files,
                                            const RunOptions& options);

class Interpreter {
 public:
  Interpreter(RunOptions options, std::ostream& out, std::ostream& err, std::istream& in);
  ~Interpreter();
  Interpreter(const Interpreter&) = delete;
  Interpreter& operator=(const Interpreter&) = delete;

  // `slp run FILE`: check, then execute the program options.cycles times. Returns the exit status
  // (0; 1 errors or a runtime error, reported; 2 the file cannot be read). `read`: the file as
  // read already (standard input, which a seed study reads once for all its seeds), else null.
  int run_file(const std::string& path, const FileText* read = nullptr);

  // The REPL: parse `text` as the next chunk of a session named `name`, check it against the cell
  // as it is, and execute it. USE statements replace the definitions (and start a new cell).
  // Returns false when something was reported as an error. A relative `USE` path is relative to
  // `folder` (`:load`: the file's own folder; empty: the working folder). `cycle`, when given, runs
  // the chunk as that program cycle (`:run N`): `cycle` is its value, and the engine's program
  // cycle begins before it and ends after it (long-term feedback); otherwise the chunk runs in the
  // cycle the session is in (`cycle` is the cycles completed plus one).
  bool execute(const std::string& text, const std::string& name, const std::filesystem::path& folder = {},
               std::optional<int> cycle = std::nullopt);
  // Called after each statement that ran to its end without an error (the REPL's `:verbose on`).
  void after_each_statement(std::function<void(const Statement&)> observer) {
    after_statement_ = std::move(observer);
  }
  // Trace rows go to `trace` (already headed) instead of options.trace: `--seeds` runs one
  // interpreter per seed into one file. Call before run_file.
  void use_trace(std::ostream* trace) { external_trace_ = trace; }
  // What stops the statements from outside from here on (RunOptions::stop): the REPL's signals.
  void use_stop(const StopRequest* stop) { options_.stop = stop; }
  // After run_file or execute: the exit status of a run that a stop ended (128 + the signal; 1 a
  // stop at the `--step` prompt), 0 when none did.
  int stop_status() const { return stop_status_; }
  // The REPL on the bus: the cell outside the process is reached at the first statement that needs
  // it (docs/devices.md); true once it could not be, which ends the session (reported already).
  bool cell_unreachable() const { return cell_unreachable_; }

  // `:reset`: forget variables, tasks and what the cell has learned; keep the definition files.
  void reset();

  // What the REPL's `:` commands and completion show.
  const CellDefinitions& cell() const { return cell_; }
  const Engine* engine() const { return engine_.get(); }
  // Program cycles `run_file` completed (the cycle it failed in is this plus one).
  int cycles_completed() const { return cycles_completed_; }
  std::vector<std::string> variable_names() const;
  std::vector<std::string> task_names() const;
  const SourceMap& sources() const { return sources_; }
  // How many times a name has been searched for, the checks' searches included: in the cell's
  // tables of actuators, sensors, I/O channels and states, and among the variables and tasks. A
  // checked program's run adds none (tests/language/interpreter_test.cpp).
  std::size_t name_lookups() const;

 private:
  class Evaluator;

  // Builds the simulated cell, the device tap and the engine for the current definitions.
  void start_cell();
  // start_cell and the program cycle, when there is no engine yet; false after reporting why not.
  bool ensure_cell();
  bool cell_unreachable_ = false;
  // Where the program's PRINTs and the device tap's lines go: standard output, or standard error
  // with --summary json, which leaves standard output one JSON document (docs/commands.md).
  std::ostream& program_out() { return options_.summary_json ? err_ : out_; }
  // Executes `block`; returns false after reporting a runtime error (the actuators are halted).
  bool execute_block(const Block& block, int cycle);
  void report_runtime_error(const SourceRange& where, const std::string& message);
  // Between statements: when options_.stop asks, halts every actuator and throws StopError.
  void check_stop();
  // Before anything moves: refuses an output that is an input or another output, takes the
  // model's lock, opens the trace. 0, or the exit status after reporting why not (2).
  int prepare_outputs(const std::string& program, const CheckedProgram& checked);
  // After the run: closes the trace; 0, or 2 after reporting a failed write.
  int finish_outputs();

  RunOptions options_;
  std::ostream& out_;
  std::ostream& err_;
  std::istream& in_;
  SourceMap sources_;
  DefinitionPaths definition_paths_;  // what the REPL's USE statements have set
  CellDefinitions cell_;
  InstalledTask empty_task_;                     // when no task file is in force
  StateTable empty_states_;                      // when no state file is in force
  std::unique_ptr<SimulatedCell> simulation_;    // the in-process cell, or
  std::unique_ptr<CellConnection> remote_cell_;  // the cell outside the process (--devices dds)
  Devices* devices_ = nullptr;                   // whichever of the two is in use
  SimulationControl* control_ = nullptr;
  // A real cell on the bus: its slaves serve the device topics only, no simulator's side channel.
  bool real_bus_cell() const { return remote_cell_ != nullptr && control_ == nullptr; }
  std::unique_ptr<DeviceTap> tap_;
  std::unique_ptr<TraceWriter> trace_writer_;
  std::unique_ptr<OutputFile> trace_file_;          // --trace, open from before the first motion
  std::unique_ptr<LearnedModelLock> learned_lock_;  // --learned, held for the run
  std::ostream* external_trace_ = nullptr;
  int cycles_completed_ = 0;
  int stop_status_ = 0;          // see stop_status()
  bool stop_emergency_ = false;  // the stop was an emergency: no report
  std::unique_ptr<Engine> engine_;
  // The variables by the slots the checks bound them to (language.md, *TASK*: one slot per name,
  // a task's parameters saved and restored around each PERFORM), each with or without a value.
  NameSlots variable_slots_;
  std::vector<double> variable_values_;
  std::vector<char> variable_assigned_;
  // The tasks by slot, null for a slot whose task is not defined (yet).
  NameSlots task_slots_;
  std::vector<const TaskStatement*> task_nodes_;
  // Sizes the vectors above to their slots (after a check has added some).
  void size_slots();
  // Takes the tasks `program` defines (the checks have bound their names to slots).
  void define_tasks(const Program& program);
  std::vector<std::unique_ptr<Program>> kept_programs_;  // REPL chunks whose tasks stay callable
  std::function<void(const Statement&)> after_statement_;
};

}  // namespace slp
