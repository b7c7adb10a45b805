#pragma once
// A session: one object that holds a run's cell (definitions, live cell, the variables and tasks
// of its program) and takes each chunk of source through one way, check then run (clox's
// `interpret(source)`). `slp run` hands it a whole program for N cycles; `slp repl` one chunk at a
// time, the cell kept between them. The checks are language/program_check.hpp's and
// name_check.hpp's, the execution language/evaluator.hpp's, the run's files run_outputs.hpp's. No
// globals.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "grammar/ast.hpp"
#include "grammar/source.hpp"
#include "language/cell_builder.hpp"
#include "language/definition_files.hpp"
#include "language/file_io.hpp"
#include "language/live_cell.hpp"
#include "language/resolution.hpp"
#include "language/run_history.hpp"
#include "language/run_options.hpp"
#include "language/run_outputs.hpp"
#include "language/variables.hpp"
#include "runtime/engine.hpp"

namespace slp {

struct CheckedProgram;
struct CertainStop;

class Session {
 public:
  Session(RunOptions options, std::ostream& out, std::ostream& err, std::istream& in);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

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
  // session per seed into one file. Call before run_file.
  void use_trace(std::ostream* trace) { outputs_.use_trace(trace); }
  // The events' lines go to `events` instead of options.events (`--seeds`, as use_trace).
  void use_events(std::ostream* events) { outputs_.use_events(events); }
  // After run_file: what the run did, for the report page (options.report_page); null without one,
  // or when the run never started.
  std::unique_ptr<RunHistory> take_history() { return outputs_.take_history(); }
  // After run_file: the run's events by kind (EventKind), as the summary counts them.
  const std::vector<long long>& event_counts() const { return outputs_.event_counts(); }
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
  const CellDefinitions& cell() const { return definitions_; }
  // The definition files in force: the command line's, as the chunks' USE statements replaced them.
  const DefinitionPaths& definition_paths() const { return definition_paths_; }
  const Engine* engine() const { return live_ ? &live_->engine() : nullptr; }
  // Program cycles `run_file` completed (the cycle it failed in is this plus one).
  int cycles_completed() const { return cycles_completed_; }
  std::vector<std::string> variable_names() const { return variables_.assigned_keys(); }
  std::vector<std::string> task_names() const { return tasks_.defined_spellings(); }
  const SourceMap& sources() const { return sources_; }
  // How many times a name has been searched for, the checks' searches included: in the cell's
  // tables of actuators, sensors, I/O channels and states, and among the variables and tasks. A
  // checked program's run adds none (tests/language/session_test.cpp).
  std::size_t name_lookups() const;

 private:
  // A chunk of source on its way through: a whole program (`slp run`) or a REPL chunk.
  struct Chunk {
    const SourceFile& source;
    std::filesystem::path folder;  // where a relative USE path starts
    bool whole_program = false;
    std::string path;                               // a whole program's, as given ("-": standard input)
    std::string name;                               // in messages: the path, `<stdin>`, the REPL's chunk name
    std::optional<int> cycle;                       // a REPL chunk run as this program cycle (`:run N`)
    std::chrono::steady_clock::time_point started;  // a whole program's, for the report's wall time
  };

  // The one way through: check the chunk, report what the checks found, adopt it, start the cell
  // if none is live, run. Returns the exit status (0; 1 errors; 2 a file; a stop's).
  int interpret(const Chunk& chunk);
  // The checks: a whole program against the definition files it and the command line name; a REPL
  // chunk against the cell as it is (its USE statements replace definition files first, and the
  // names it adds get slots).
  CheckedProgram check_program(const Chunk& chunk);
  // Prints the errors of the motions every run reaches to a state that still has no position once
  // the cell has started; returns whether there were any (the run then does not start).
  bool refuse_certain_stops(const std::vector<CertainStop>& stops);
  CheckedProgram check_chunk(const Chunk& chunk);
  // Starts the live cell for the definitions in force (a REPL chunk's in the cycle the session is
  // in); 0, or 1 after reporting why it could not (a REPL's cell is then none, and one on the bus
  // unreachable).
  int start_cell(bool whole_program);
  // Ends the live cell, whatever it holds (before its definitions are replaced).
  void end_cell() { live_.reset(); }
  // Runs a whole program options.cycles times and reports the run; the exit status.
  int run_cycles(const Program& program, const Chunk& chunk);
  // Runs a REPL chunk in the cycle the session is in, or as chunk.cycle; 0 or 1.
  int run_chunk(const Program& program, const Chunk& chunk);
  // Where the program's PRINTs and the device tap's lines go: standard output, or standard error
  // with --summary json, which leaves standard output one JSON document (docs/commands.md).
  std::ostream& program_out() { return options_.summary_json ? err_ : out_; }
  const InstalledTask& task() const { return definitions_.task ? *definitions_.task : empty_task_; }
  StateTable& states() { return definitions_.states ? *definitions_.states : empty_states_; }
  // Executes `block` as `cycle`; false after reporting a runtime error (the actuators are halted).
  bool execute_block(const Block& block, int cycle);

  RunOptions options_;
  std::ostream& out_;
  std::ostream& err_;
  std::istream& in_;
  SourceMap sources_;
  DefinitionPaths definition_paths_;  // what the REPL's USE statements have set
  CellDefinitions definitions_;
  InstalledTask empty_task_;      // when no task file is in force
  StateTable empty_states_;       // when no state file is in force
  RunOutputs outputs_;            // the trace, the learned model's lock
  std::optional<LiveCell> live_;  // none until the first chunk runs, and after its definitions change
  int cycles_completed_ = 0;
  int stop_status_ = 0;            // see stop_status()
  bool stop_emergency_ = false;    // the stop was an emergency: no report
  bool cell_unreachable_ = false;  // see cell_unreachable()
  Variables variables_;
  Tasks tasks_;
  // What the checks bound the names of the program, or of every chunk kept, to (by Name::id).
  Bindings bindings_;
  std::uint32_t next_name_id_ = 0;                       // the first id of the next chunk's names
  std::vector<std::unique_ptr<Program>> kept_programs_;  // chunks whose tasks stay callable
  std::function<void(const Statement&)> after_statement_;
};

}  // namespace slp
