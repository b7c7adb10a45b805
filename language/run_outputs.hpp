#pragma once
// What a run writes besides standard output (docs/commands.md, *Files*): the trace, the events,
// what the report page is made of, the learned model's lock held for the run, and the refusal of an
// output that is one of the run's inputs or another output. The session opens them before anything
// moves and closes them after the run.

#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "language/run_options.hpp"
#include "runtime/engine.hpp"

namespace slp {

class TraceWriter;
class OutputFile;
class CellRecordWriter;
class McapTrace;

// What observes the engine for a run's outputs: each of them in turn (the trace, the MCAP file, the
// events and the report's history).
class RunObservers final : public EngineObserver {
 public:
  void servo_cycle(const ServoRecord& record) override {
    for (EngineObserver* o : observers) o->servo_cycle(record);
  }
  void alarm(const Alarm& alarm) override {
    for (EngineObserver* o : observers) o->alarm(alarm);
  }
  std::vector<EngineObserver*> observers;
};
class LearnedModelLock;
class RunHistory;
class EventSink;

// The first output of a run (--learned, --trace, --events, --report, a standard output redirected to a file)
// that is one of its inputs (the program, `definition_files`, the model of --resume, which --learned may
// rewrite) or another output, as a message `file: error: ...`; none when each output is a file of
// its own (docs/commands.md, *Files*).
std::optional<std::string> run_output_clash(const std::string& program,
                                            const std::vector<std::string>& definition_files,
                                            const RunOptions& options);

// Why the page of --report cannot be written by rename at the end of a run, or empty: the file
// `path` names must be a regular file or not exist yet, in a folder that exists.
std::string report_page_error(const std::string& path);

class RunOutputs {
 public:
  RunOutputs();
  ~RunOutputs();
  RunOutputs(const RunOutputs&) = delete;
  RunOutputs& operator=(const RunOutputs&) = delete;

  // Trace rows go to `trace` (already headed) instead of options.trace (`--seeds`: one session per
  // seed into one file).
  void use_trace(std::ostream* trace) { external_trace_ = trace; }
  // The same for the events' lines.
  void use_events(std::ostream* events) { external_events_ = events; }

  // Before anything moves: refuses an output that is an input or another output (and a report page
  // that cannot be written by rename), takes the model's lock, opens the trace and the events. 0,
  // or the exit status after reporting why not on `err` (2).
  int prepare(const std::string& program, const std::vector<std::string>& definition_files,
              const RunOptions& options, std::ostream& err);
  // The trace's writer, made for the first cell (opening options.trace when `prepare` has not: the
  // REPL's). Throws std::runtime_error when the trace file cannot be written.
  TraceWriter& trace_writer(const RunOptions& options, std::ostream& err);
  // What observes the engine of every cell of the run: the trace's writer, the MCAP file's, and the
  // report's history and the events' writer (a servo's end and an alarm are events, told at the
  // engine's simulated time: set_clock). Throws as trace_writer.
  EngineObserver& observer(const RunOptions& options, std::ostream& err);
  // What the evaluator tells the run's events (the events file, the report's history). Valid
  // after `observer`.
  EventSink* events() const;
  // The clock of the outputs whose rows are moments (the wide trace, the MCAP file, the events and
  // the report's history), if any asks.
  bool wants_clock(const RunOptions& options) const;
  void set_clock(const std::function<std::optional<double>()>& clock);
  // The writer of --record (open from `prepare`), or null.
  CellRecordWriter* record_writer() const { return record_writer_.get(); }
  // After the run: closes the trace, the MCAP file and the events; 0, or 2 after reporting a failed
  // write on `err`.
  int finish(const RunOptions& options, std::ostream& err);
  // After the report (whose simulated time is an exchange with the cell too): ends and closes the
  // record; 0, or 2 after reporting a failed write on `err`.
  int finish_record(const RunOptions& options, std::ostream& err);
  // The run's history for the report page (options.report_page), once it has ended; null without.
  std::unique_ptr<RunHistory> take_history();
  // How many events of each kind the run had (the summary's `events`), by EventKind.
  const std::vector<long long>& event_counts() const { return event_counts_; }

 private:
  std::unique_ptr<TraceWriter> trace_writer_;
  std::unique_ptr<OutputFile> trace_file_;          // --trace, open from before the first motion
  std::unique_ptr<LearnedModelLock> learned_lock_;  // --learned, held for the run
  std::unique_ptr<OutputFile> record_file_;         // --record, open from before the first motion
  std::unique_ptr<CellRecordWriter> record_writer_;
  std::unique_ptr<OutputFile> mcap_file_;  // --mcap, open from before the first motion
  std::unique_ptr<McapTrace> mcap_;
  std::ostream* external_trace_ = nullptr;
  class Fan;
  class EventsWriter;
  std::unique_ptr<RunHistory> history_;      // --report
  std::unique_ptr<OutputFile> events_file_;  // --events
  std::unique_ptr<EventsWriter> events_writer_;
  std::unique_ptr<Fan> fan_;  // the history's and the events' observer, and the evaluator's sink
  RunObservers observers_;    // the trace's writer, the MCAP file's, fan_
  std::ostream* external_events_ = nullptr;
  std::vector<long long> event_counts_;
};

}  // namespace slp
