#include "language/run_outputs.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include <ostream>
#include <stdexcept>

#include "language/cell_record.hpp"
#include "language/file_io.hpp"
#include "language/run_mcap.hpp"
#include "language/run_trace.hpp"
#include "runtime/learned_model.hpp"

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
  // Standard output redirected to a file (`> p.slp` has emptied it already; `>> p.slp` has not).
  struct stat out {};
  if (::fstat(STDOUT_FILENO, &out) == 0 && S_ISREG(out.st_mode)) {
    outputs.push_back({"the standard output", "/dev/stdout"});
  }
  return output_clash(inputs, outputs, {{"--learned", "the learned model"}});
}

RunOutputs::RunOutputs() = default;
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
  observers_.observers = {&trace};
  if (mcap_) observers_.observers.push_back(mcap_.get());
  return observers_;
}

bool RunOutputs::wants_clock(const RunOptions& options) const {
  return mcap_ || (options.trace && options.trace_format == TraceFormat::wide);
}

void RunOutputs::set_clock(const std::function<std::optional<double>()>& clock) {
  if (trace_writer_) trace_writer_->set_clock(clock);
  if (mcap_) mcap_->set_clock(clock);
}

int RunOutputs::finish(const RunOptions& options, std::ostream& err) {
  int status = 0;
  if (mcap_) {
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
