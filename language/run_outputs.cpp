#include "language/run_outputs.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include <iterator>
#include <ostream>
#include <stdexcept>

#include "language/cell_record.hpp"
#include "language/file_io.hpp"
#include "language/json.hpp"
#include "language/number_text.hpp"
#include "language/run_events.hpp"
#include "language/run_history.hpp"
#include "language/run_mcap.hpp"
#include "language/run_trace.hpp"
#include "runtime/learned_model.hpp"
#include "runtime/vector6.hpp"

namespace slp {

std::optional<std::string> run_output_clash(const std::string& program,
                                            const std::vector<std::string>& definition_files,
                                            const RunOptions& options) {
  std::vector<RunFile> inputs{{"the program", program}};
  for (const std::string& file : definition_files) inputs.push_back({"a definition file", file});
  if (options.learned && options.resume) inputs.push_back({"the learned model", *options.learned});
  if (options.replay) inputs.push_back({"the record of --replay", options.replay_path});
  if (options.remote) {
    for (const auto& [role, path] : options.remote->files) inputs.push_back({role, path});
  }
  std::vector<RunFile> outputs;
  if (options.learned) outputs.push_back({"--learned", *options.learned});
  if (options.trace) outputs.push_back({"--trace", *options.trace});
  if (options.record) outputs.push_back({"--record", *options.record});
  if (options.mcap) outputs.push_back({"--mcap", *options.mcap});
  if (options.events) outputs.push_back({"--events", *options.events});
  if (options.report_page) outputs.push_back({"--report", *options.report_page});
  // Standard output redirected to a file (`> p.slp` has emptied it already; `>> p.slp` has not).
  struct stat out {};
  if (::fstat(STDOUT_FILENO, &out) == 0 && S_ISREG(out.st_mode)) {
    outputs.push_back({"the standard output", "/dev/stdout"});
  }
  return output_clash(inputs, outputs, {{"--learned", "the learned model"}});
}

// Writes each event as a JSON line with the run's seed first (docs/commands.md, *Events*), and
// counts them by kind.
class RunOutputs::EventsWriter final : public EventSink {
 public:
  EventsWriter(std::ostream* out, std::uint64_t seed, std::vector<long long>& counts)
      : out_(out), seed_(fmt::format("{{\"seed\":{},", seed)), counts_(counts) {}
  void event(const RunEvent& event) override {
    count(event.kind);
    if (!out_) return;
    line_.assign(seed_);
    append_event_members(line_, event);
    line_ += "}\n";
    out_->write(line_.data(), static_cast<std::streamsize>(line_.size()));
  }
  void count(EventKind kind) override { ++counts_[static_cast<std::size_t>(kind)]; }
  // Whether the events are written (not only counted).
  bool writing() const { return out_ != nullptr; }

 private:
  std::ostream* out_;
  std::string line_;  // the line being written, its capacity kept
  std::string seed_;
  std::vector<long long>& counts_;
};

// An observer of the engine (one of RunObservers, after the trace's and the MCAP file's writers)
// and the evaluator's one sink, told to each that listens: the events' writer, the report's
// history. Each servo record is an event too, the end of a servo (docs/commands.md, *Events*),
// told at the statement of the last event that named one (its servo_begin), and so is each alarm.
class RunOutputs::Fan final : public EngineObserver, public EventSink {
 public:
  Fan(EventsWriter& events, RunHistory* history, std::uint64_t seed)
      : events_(events), history_(history), seed_(fmt::format("{{\"seed\":{},", seed)) {}
  // The MCAP file whose topic `/events` has each event as the events' file has its line, or null.
  void use_mcap(McapTrace* mcap) { mcap_ = mcap; }
  void set_clock(std::function<std::optional<double>()> clock) { clock_ = std::move(clock); }
  void servo_cycle(const ServoRecord& r) override {
    if (history_) history_->servo_cycle(r, time(), site_);
    // The report's history has the servo's end in its row: only the events' file (and the MCAP
    // file's topic) needs the event.
    if (!events_.writing() && !mcap_) {
      events_.count(EventKind::servo_end);
      return;
    }
    // One event whose text keeps its capacity from servo to servo, the pair's names quoted once.
    const void* pair_key = r.state ? static_cast<const void*>(r.state) : static_cast<const void*>(r.actuator);
    if (pair_key != last_pair_ || r.sensor != last_sensor_) {
      last_pair_ = pair_key;
      last_sensor_ = r.sensor;
      state_ = r.state ? r.state->name() : (r.actuator ? r.actuator->name() : "");
      sensor_ = r.sensor ? r.sensor->name() : "";
      pair_json_ =
          fmt::format("\"pair\":{{\"state\":{},\"sensor\":{}}}", json_string(state_), json_string(sensor_));
    }
    RunEvent& e = servo_end_;
    e.kind = EventKind::servo_end;
    e.cycle = r.program_cycle;
    e.time_s = time();
    e.site = site_;
    std::string& what = e.what;
    what.assign("servo of (");
    what += state_;
    what += ", ";
    what += sensor_;
    what += ") ended: ";
    append_json_integer(what, r.readings);
    what += r.readings == 1 ? " reading, " : " readings, ";
    append_json_integer(what, r.iterations);
    what += r.iterations == 1 ? " move" : " moves";
    if (r.confidence) {
      what += ", confidence ";
      append_general(what, *r.confidence, 3);
    }
    std::string& f = e.fields;
    f.assign(pair_json_);
    f += ",\"readings\":";
    append_json_integer(f, r.readings);
    f += ",\"moves\":";
    append_json_integer(f, r.iterations);
    f += ",\"servo_time_s\":";
    append_json_number(f, r.servo_time_s);
    f += ",\"confidence\":";
    if (r.confidence) {
      append_json_number(f, *r.confidence);
    } else {
      f += "null";
    }
    f += r.within_tolerance
             ? (*r.within_tolerance ? ",\"within_tolerance\":true" : ",\"within_tolerance\":false")
             : ",\"within_tolerance\":null";
    events_.event(e);
    publish(e);
  }
  void alarm(const Alarm& alarm) override {
    if (history_) history_->alarm(alarm);
    RunEvent& e = alarm_;
    e.kind = EventKind::alarm;
    e.cycle = alarm.program_cycle;
    e.time_s = time();
    e.what = alarm.message();
    e.fields.clear();
    if (keeps_fields()) {
      std::string& f = e.fields;
      f += "\"alarm\":{\"kind\":";
      append_json_string(f, to_string(alarm.kind));
      f += ",\"name\":";
      append_json_string(f, alarm.name);
      f += ",\"component\":";
      append_json_string(f, component_names[static_cast<std::size_t>(alarm.component)]);
      f += ",\"value\":";
      append_json_number(f, alarm.value);
      f += ",\"initial\":";
      append_json_number(f, alarm.initial);
      f += '}';
    }
    tell(e);
  }
  void event(const RunEvent& event) override {
    if (event.kind == EventKind::servo_begin) site_ = event.site;
    tell(event);
  }
  bool keeps_events() const override {
    return events_.writing() || mcap_ || (history_ && history_->keeps_events());
  }
  // The report's history draws an event from its words: its fields only for the events' file and
  // the MCAP file.
  bool keeps_fields() const override { return events_.writing() || mcap_; }
  void count(EventKind kind) override { events_.count(kind); }

 private:
  void tell(const RunEvent& event) {
    events_.event(event);
    if (history_ && history_->keeps_events()) history_->event(event);
    publish(event);
  }
  void publish(const RunEvent& event) {
    if (!mcap_) return;
    if (!mcap_topic_) mcap_topic_ = mcap_->add_topic("/events", "slp.Event", event_schema());
    line_.assign(seed_);
    append_event_members(line_, event);
    line_ += '}';
    mcap_->publish(*mcap_topic_, event.time_s ? *event.time_s : mcap_->now_s(), line_);
  }
  // The JSON Schema of an event's message: its line's members (docs/commands.md, *Events*), the
  // kind's own after these.
  static std::string event_schema() {
    return R"({"$schema": "https://json-schema.org/draft/2020-12/schema", "title": "slp event", )"
           R"("description": "One event of the run, as a line of --events in docs/commands.md, Events", )"
           R"("type": "object", "properties": {"seed": {"type": "integer"}, "kind": {"type": "string"}, )"
           R"("cycle": {"type": "integer"}, "time_s": {"type": ["number", "null"]}, )"
           R"("site": {"type": ["string", "null"]}, "what": {"type": "string"}}})";
  }
  std::optional<double> time() const { return clock_ ? clock_() : std::nullopt; }

  EventsWriter& events_;
  RunHistory* history_;
  std::function<std::optional<double>()> clock_;  // the engine's simulated time
  std::string site_;                              // the statement of the servo under way
  RunEvent servo_end_;
  RunEvent alarm_;
  const void* last_pair_ = nullptr;  // the state (or actuator) and sensor of the last servo's end
  const Sensor* last_sensor_ = nullptr;
  std::string state_, sensor_, pair_json_;  // their names, and as the event's `pair`
  std::string seed_;                        // `{"seed":N,`, the start of an event's message
  McapTrace* mcap_ = nullptr;
  std::optional<std::uint16_t> mcap_topic_;
  std::string line_;  // the message being written, its capacity kept
};

std::string report_page_error(const std::string& path) {
  const std::filesystem::path target = resolve_symlinks(path);
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(target, error);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    return fmt::format("it is {}, not a regular file (the page is written whole at the end, by rename)",
                       describe_file_type(status));
  }
  const std::filesystem::path folder = target.parent_path();
  if (!folder.empty() && !std::filesystem::is_directory(folder, error)) {
    return fmt::format("the folder `{}` does not exist", folder.string());
  }
  return {};
}

RunOutputs::RunOutputs() : event_counts_(event_kind_count, 0) {}
RunOutputs::~RunOutputs() {
  // A run that did not reach its end (its cell could not start) still ends its record.
  if (record_file_) {
    record_writer_->end();
    (void)record_file_->close();
  }
}

int RunOutputs::prepare(const std::string& program, const std::vector<std::string>& definition_files,
                        const RunOptions& options, std::ostream& err) {
  if (const auto clash = run_output_clash(program, definition_files, options)) {
    err << *clash << '\n';
    return 2;
  }
  if (options.learned) {
    try {
      learned_lock_ = std::make_unique<LearnedModelLock>(*options.learned);
    } catch (const LearnedModelError& e) {
      err << fmt::format("{}: error: --learned: {}\n", *options.learned, e.what());
      return 2;
    }
  }
  if (options.learned && options.resume) {
    // The model to start from is read before anything moves (once the lock has refused what is no
    // regular file): one that cannot be read is a file like the program, exit status 2.
    if (const FileText model = read_file_text(*options.learned); !model.text) {
      err << fmt::format("{}: error: --resume: cannot read the learned model: {}\n", *options.learned,
                         model.error);
      return 2;
    }
  }
  if (options.trace && !external_trace_) {
    trace_file_ = std::make_unique<OutputFile>();
    if (const std::string error = trace_file_->open(*options.trace); !error.empty()) {
      err << fmt::format("{}: error: --trace: cannot write: {}\n", *options.trace, error);
      return 2;
    }
    if (options.trace_format == TraceFormat::long_rows)
      trace_file_->stream() << TraceWriter::header() << '\n';
  }
  if (options.mcap) {
    mcap_file_ = std::make_unique<OutputFile>();
    if (const std::string error = mcap_file_->open(*options.mcap); !error.empty()) {
      err << fmt::format("{}: error: --mcap: cannot write: {}\n", *options.mcap, error);
      return 2;
    }
    mcap_ = std::make_unique<McapTrace>(mcap_file_->stream());
  }
  if (options.record) {
    record_file_ = std::make_unique<OutputFile>();
    if (const std::string error = record_file_->open(*options.record); !error.empty()) {
      err << fmt::format("{}: error: --record: cannot write: {}\n", *options.record, error);
      return 2;
    }
    CellRecordHeader header;
    header.slp_version = options.slp_version;
    header.program = program;
    header.seed = options.seed;
    header.cycles = options.cycles;
    header.weighting = options.describe_weighting();
    record_writer_ = std::make_unique<CellRecordWriter>(record_file_->stream(), std::move(header));
  }
  if (options.events && !external_events_) {
    events_file_ = std::make_unique<OutputFile>();
    if (const std::string error = events_file_->open(*options.events); !error.empty()) {
      err << fmt::format("{}: error: --events: cannot write: {}\n", *options.events, error);
      return 2;
    }
  }
  if (options.report_page) {
    if (const std::string error = report_page_error(*options.report_page); !error.empty()) {
      err << fmt::format("{}: error: --report: cannot write: {}\n", *options.report_page, error);
      return 2;
    }
  }
  return 0;
}

TraceWriter& RunOutputs::trace_writer(const RunOptions& options, std::ostream& err) {
  if (trace_writer_) return *trace_writer_;
  if (external_trace_) {
    trace_writer_ = std::make_unique<TraceWriter>(external_trace_, options.seed, err);
  } else if (options.trace && !trace_file_) {
    trace_file_ = std::make_unique<OutputFile>();
    if (const std::string error = trace_file_->open(*options.trace); !error.empty())
      throw std::runtime_error(fmt::format("cannot write the trace file `{}`: {}", *options.trace, error));
    if (options.trace_format == TraceFormat::long_rows)
      trace_file_->stream() << TraceWriter::header() << '\n';
  }
  if (!trace_writer_) {
    trace_writer_ = std::make_unique<TraceWriter>(trace_file_ ? &trace_file_->stream() : nullptr,
                                                  options.seed, err, options.trace_format);
  }
  return *trace_writer_;
}

EngineObserver& RunOutputs::observer(const RunOptions& options, std::ostream& err) {
  TraceWriter& trace = trace_writer(options, err);
  if (!fan_) {
    std::ostream* events = external_events_ ? external_events_
                           : events_file_   ? &events_file_->stream()
                                            : nullptr;
    events_writer_ = std::make_unique<EventsWriter>(events, options.seed, event_counts_);
    if (options.report_page) history_ = std::make_unique<RunHistory>(options.seed, options.report_events);
    fan_ = std::make_unique<Fan>(*events_writer_, history_.get(), options.seed);
  }
  observers_.observers = {&trace};
  if (mcap_) observers_.observers.push_back(mcap_.get());
  fan_->use_mcap(mcap_.get());
  observers_.observers.push_back(fan_.get());
  return observers_;
}

EventSink* RunOutputs::events() const { return fan_.get(); }

std::unique_ptr<RunHistory> RunOutputs::take_history() { return std::move(history_); }

bool RunOutputs::wants_clock(const RunOptions& options) const {
  return mcap_ || (options.trace && options.trace_format == TraceFormat::wide) || options.events ||
         options.report_page;
}

void RunOutputs::set_clock(const std::function<std::optional<double>()>& clock) {
  if (trace_writer_) trace_writer_->set_clock(clock);
  if (mcap_) mcap_->set_clock(clock);
  if (fan_) fan_->set_clock(clock);
}

int RunOutputs::finish(const RunOptions& options, std::ostream& err) {
  int status = 0;
  if (mcap_) {
    if (fan_) fan_->use_mcap(nullptr);
    mcap_->finish();
    if (const std::string error = mcap_file_->close(); !error.empty()) {
      err << fmt::format("{}: error: --mcap: cannot write: {}\n", *options.mcap, error);
      status = 2;
    }
    mcap_.reset();
    mcap_file_.reset();
  }
  if (trace_writer_) trace_writer_->finish();  // a wide trace is written now
  if (trace_file_) {
    if (const std::string error = trace_file_->close(); !error.empty()) {
      err << fmt::format("{}: error: --trace: cannot write: {}\n", *options.trace, error);
      status = 2;
    }
  }
  if (events_file_) {
    if (const std::string error = events_file_->close(); !error.empty()) {
      err << fmt::format("{}: error: --events: cannot write: {}\n", *options.events, error);
      status = 2;
    }
  }
  return status;
}

int RunOutputs::finish_record(const RunOptions& options, std::ostream& err) {
  if (!record_file_) return 0;
  record_writer_->end();
  const std::string error = record_file_->close();
  record_file_.reset();
  if (error.empty()) return 0;
  err << fmt::format("{}: error: --record: cannot write: {}\n", *options.record, error);
  return 2;
}

}  // namespace slp
