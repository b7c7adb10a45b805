#pragma once
// How a program runs (`slp run`'s options, the REPL's): what the session, the live cell, the
// evaluator and the run's outputs read; none of them writes it.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "language/cell_record.hpp"
#include "language/definition_files.hpp"
#include "language/remote_cell.hpp"
#include "language/run_trace.hpp"
#include "runtime/engine.hpp"
#include "runtime/long_term_feedback.hpp"
#include "runtime/stop_request.hpp"

namespace slp {

struct RunOptions {
  DefinitionPaths definitions;  // --task, --states, --positions (override USE)
  int cycles = 1;               // --cycles
  std::uint64_t seed = 1;       // --seed
  Weighting weighting = Weighting::adaptive;
  std::optional<FeedbackMode> feedback;     // none: `thesis` with --weighting thesis, else `default`
  Estimator estimator = Estimator::filter;  // --estimator (adaptive weighting only)
  int iteration_limit = 100;                // per servo, and per WHILE loop
  double confidence = default_confidence;   // the stop by confidence (docs/model.md), 0 < C < 1
  std::optional<std::string> trace;         // --trace FILE.csv
  TraceFormat trace_format = TraceFormat::long_rows;  // --trace-format
  std::optional<std::string> record;                  // --record FILE: every exchange with the cell
  std::optional<std::string> mcap;  // --mcap FILE: the servo cycles, for Foxglove, PlotJuggler
  // --replay FILE: the record as the front end read it (before anything moves), its path as given,
  // and how it is matched (--replay-match). Null: no replay.
  std::shared_ptr<const CellRecord> replay;
  std::string replay_path;
  ReplayMatch replay_match = ReplayMatch::exact;
  std::string slp_version;                 // the front end's, for the record's header
  std::optional<std::string> events;       // --events FILE.jsonl: one JSON line per event
  std::optional<std::string> report_page;  // --report FILE.html: the run's page, written at its end
  // With report_page: whether the page shows this run's events (false for a study's seeds after the
  // first: its page draws their rows, and the first seed's events alone).
  bool report_events = true;
  bool summary_json = false;           // --summary json
  std::optional<std::string> learned;  // --learned FILE
  bool resume = false;                 // --resume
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

}  // namespace slp
