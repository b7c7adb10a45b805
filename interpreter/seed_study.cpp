#include "interpreter/seed_study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <istream>
#include <map>
#include <mutex>
#include <optional>
#include <ostream>
#include <sstream>
#include <thread>
#include <tuple>
#include <vector>

#include "interpreter/report_page.hpp"
#include "interpreter/run_report.hpp"
#include "language/file_io.hpp"
#include "language/json.hpp"
#include "language/program_check.hpp"
#include "language/session.hpp"

namespace slp {

namespace {

std::optional<std::uint64_t> parse_seed(std::string_view text) {
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return value;
}

// What one seed's run left of a pair: the engine dies with its session, so names are copied.
struct SeedPair {
  std::string state;
  std::string sensor;
  PairStatistics statistics;
  KalmanPair filter;
};

// One seed's run, kept until the seeds before it are reported (so the output is in seed order
// whatever order the workers finish in).
struct SeedRun {
  int status = -1;       // -1: not run (a lower seed failed first)
  int failed_cycle = 0;  // the program cycle a failed run stopped in
  int stop_status = 0;   // a signal stopped it (or it never started): 128 + the signal
  std::string out;       // the program's PRINTs
  std::string err;       // warnings and errors
  std::string trace;
  std::string events;                   // the events' lines (--events)
  std::unique_ptr<RunHistory> history;  // for the report page (--report)
  std::vector<long long> event_counts;  // by EventKind
  std::vector<SeedPair> pairs;
  std::vector<Alarm> alarms;
  double simulated_time_s = 0.0;
};

SeedRun run_one_seed(const std::string& path, const FileText* read, const RunOptions& options,
                     std::uint64_t seed, bool first, bool tracing, bool eventing) {
  RunOptions run = options;
  run.seed = seed;
  run.report_events = first;  // the page shows the first seed's events only
  run.summary_json = false;
  run.report = false;
  std::ostringstream out, err, trace, events;
  std::istringstream no_input;
  SeedRun result;
  if (options.stop && options.stop->requested() != 0) {  // the study is being stopped
    result.status = result.stop_status = 128 + options.stop->requested();
    return result;
  }
  {
    Session session(run, out, err, no_input);
    if (tracing) session.use_trace(&trace);
    if (eventing) session.use_events(&events);
    result.status = session.run_file(path, read);
    result.history = session.take_history();
    result.event_counts = session.event_counts();
    result.failed_cycle = result.status == 0 ? 0 : session.cycles_completed() + 1;
    result.stop_status = session.stop_status();
    // A failed run's pairs count with --keep-going: the cycles before the failure are real data.
    if ((result.status == 0 || options.keep_going) && session.engine()) {
      const Engine& engine = *session.engine();
      for (const ServoPair* pair : engine.pairs()) {
        result.pairs.push_back({pair->state      ? pair->state->name()
                                : pair->actuator ? pair->actuator->name()
                                                 : "",
                                pair->sensor ? pair->sensor->name() : "", pair->statistics, pair->filter});
      }
      result.alarms = engine.alarms();
      result.simulated_time_s = engine.simulated_time_s().value_or(0.0);
    }
  }
  result.out = std::move(out).str();
  result.err = std::move(err).str();
  result.trace = std::move(trace).str();
  result.events = std::move(events).str();
  return result;
}

// One pair's figures, summed over the seeds in the order the pairs were first used.
struct PairAggregate {
  std::string state;
  std::string sensor;
  int cycles = 0;
  long long iterations_total = 0;
  int iterations_max = 0;
  double servo_time_total_s = 0.0;
  double servo_time_max_s = 0.0;
  int error_samples = 0;
  Vector6 error_sum_squares = Vector6::Zero();
  Vector6 error_max_abs = Vector6::Zero();
  std::vector<Vector6> seed_rms;  // each seed's final-error RMS
  int seeds = 0;
  Vector6 K = Vector6::Zero(), P = Vector6::Zero(), v = Vector6::Zero(), u = Vector6::Zero();  // sums
  Vector6 H = Vector6::Zero();  // the components the sensor measures
  PairStatistics promise;       // readings, ends within tolerance, confidence (run_report.hpp)

  void add(const SeedPair& pair) {
    const PairStatistics& s = pair.statistics;
    add_promise(promise, s);
    cycles += s.cycles;
    iterations_total += s.iterations_total;
    iterations_max = std::max(iterations_max, s.iterations_max);
    servo_time_total_s += s.servo_time_total_s;
    servo_time_max_s = std::max(servo_time_max_s, s.servo_time_max_s);
    error_samples += s.error_samples;
    error_sum_squares += s.error_sum_squares;
    error_max_abs = error_max_abs.cwiseMax(s.error_max_abs);
    if (s.error_samples > 0) seed_rms.push_back(s.error_rms());
    ++seeds;
    K += pair.filter.gain();
    P += pair.filter.reported_covariance();
    v += pair.filter.measurement_noise();
    u += pair.filter.system_noise();
    H = H.cwiseMax(pair.filter.measurement_matrix());
  }

  Vector6 rms() const {
    return error_samples ? Vector6((error_sum_squares / error_samples).cwiseSqrt()) : Vector6::Zero();
  }
  Vector6 spread() const {
    if (seed_rms.size() < 2) return Vector6::Zero();
    Vector6 mean = Vector6::Zero();
    for (const Vector6& r : seed_rms) mean += r;
    mean /= static_cast<double>(seed_rms.size());
    Vector6 sum = Vector6::Zero();
    for (const Vector6& r : seed_rms) sum += (r - mean).cwiseAbs2();
    return (sum / static_cast<double>(seed_rms.size() - 1)).cwiseSqrt();
  }

  // The means over the seeds, for the summary.
  PairSummary summary() const {
    const double n = seeds ? seeds : 1;
    PairSummary p;
    p.state = state;
    p.sensor = sensor;
    p.cycles = cycles;
    p.iterations_mean = cycles ? double(iterations_total) / cycles : 0.0;
    p.iterations_max = iterations_max;
    p.servo_time_mean_s = cycles ? servo_time_total_s / cycles : 0.0;
    p.servo_time_max_s = servo_time_max_s;
    p.K = K / n;
    p.P = P / n;
    p.v = v / n;
    p.u = u / n;
    p.has_error = error_samples > 0;
    p.error_rms = rms();
    p.error_max_abs = error_max_abs;
    p.rms_spread_over_seeds = spread();
    p.promise = promise;
    return p;
  }
};

// The trace and the events of a study, one file each for every seed's lines, and its report page:
// checked before anything is emptied (none may be the program or a definition file; the page must be
// writable by rename), the trace and the events opened, the trace headed. 0, or 2 after reporting
// why not.
int open_study_outputs(const std::string& path, const FileText* read, const RunOptions& options,
                       OutputFile& trace_file, OutputFile& events_file, std::ostream& err) {
  std::vector<std::string> definition_files;
  if (const FileText file = read ? *read : read_file_text(path); file.text) {
    SourceMap sources;
    const SourceFile& source = sources.add(path, *file.text);
    definition_files =
        check_program_file(source, std::filesystem::path(path).parent_path(), options.definitions, sources)
            .records.files;
  }
  if (const auto clash = run_output_clash(path, definition_files, options)) {
    err << *clash << '\n';
    return 2;
  }
  if (options.report_page) {
    if (const std::string error = report_page_error(*options.report_page); !error.empty()) {
      err << fmt::format("{}: error: --report: cannot write: {}\n", *options.report_page, error);
      return 2;
    }
  }
  if (options.trace) {
    if (const std::string error = trace_file.open(*options.trace); !error.empty()) {
      err << fmt::format("{}: error: --trace: cannot write: {}\n", *options.trace, error);
      return 2;
    }
    trace_file.stream() << TraceWriter::header() << '\n';
  }
  if (options.events) {
    if (const std::string error = events_file.open(*options.events); !error.empty()) {
      err << fmt::format("{}: error: --events: cannot write: {}\n", *options.events, error);
      return 2;
    }
  }
  return 0;
}

// The seeds are independent runs: `jobs` workers take the next seed until none is left or one
// fails, and the study takes each seed's run as soon as those before it are taken, so the output
// does not depend on `jobs` and at most about `jobs` runs wait in memory.
class SeedPool {
 public:
  SeedPool(const std::string& path, const FileText* read, const RunOptions& options, SeedRange seeds,
           bool tracing, bool eventing)
      : path_(path),
        read_(read),
        options_(options),
        seeds_(seeds),
        tracing_(tracing),
        eventing_(eventing),
        count_(seeds.last - seeds.first + 1),
        first_failure_(count_) {
    const std::uint64_t jobs = std::clamp<std::uint64_t>(options.jobs, 1, count_);
    for (std::uint64_t j = 0; j < jobs; ++j) workers_.emplace_back([this] { work(); });
  }

  std::uint64_t count() const { return count_; }
  // Seed i's run (seeds.first + i), once it has finished.
  SeedRun take(std::uint64_t i) {
    std::unique_lock lock(mutex_);
    ready_.wait(lock, [&] { return finished_.count(i) > 0; });
    SeedRun run = std::move(finished_.at(i));
    finished_.erase(i);
    return run;
  }

 private:
  void work() {
    for (;;) {
      const std::uint64_t i = next_.fetch_add(1);
      if (i >= count_ || i > first_failure_.load()) return;
      SeedRun run = run_one_seed(path_, read_, options_, seeds_.first + i, i == 0, tracing_, eventing_);
      // A signal ends the study even with --keep-going: no seed after this one starts.
      if (run.stop_status != 0 || (run.status != 0 && !options_.keep_going)) {
        std::uint64_t seen = first_failure_.load();
        while (i < seen && !first_failure_.compare_exchange_weak(seen, i)) {
        }
      }
      {
        const std::lock_guard lock(mutex_);
        finished_.emplace(i, std::move(run));
      }
      ready_.notify_all();
    }
  }

  const std::string& path_;
  const FileText* read_;
  const RunOptions& options_;
  SeedRange seeds_;
  bool tracing_;
  bool eventing_;
  std::uint64_t count_;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::map<std::uint64_t, SeedRun> finished_;  // done, not yet taken
  std::atomic<std::uint64_t> next_{0};
  std::atomic<std::uint64_t> first_failure_;
  std::vector<std::jthread> workers_;  // joined before `finished_` and the rest go
};

// What the study's report sums over the seeds taken.
struct StudyTotals {
  struct Failure {
    std::uint64_t seed;
    int cycle;
    std::string error;  // the first line of the report
  };
  std::vector<PairAggregate> pairs;
  double simulated_time_s = 0.0;
  std::vector<std::pair<std::uint64_t, Alarm>> alarms;  // with their seeds
  std::vector<Failure> failures;
  std::uint64_t reported = 0;  // the seeds in the report: those before a seed a signal stopped
  std::vector<long long> event_counts = std::vector<long long>(event_kind_count, 0);
  int stop_status = 0;

  // A failed seed's run (--keep-going): the first error line of its report.
  void add_failure(std::uint64_t seed, const SeedRun& run) {
    const auto first_error = run.err.find(": error: ");
    const auto line_start = first_error == std::string::npos ? 0 : run.err.rfind('\n', first_error) + 1;
    const auto line_end = run.err.find('\n', first_error == std::string::npos ? 0 : first_error);
    failures.push_back({seed, run.failed_cycle, run.err.substr(line_start, line_end - line_start)});
  }
  // A seed's pairs, alarms and simulated time.
  void add(std::uint64_t seed, const SeedRun& run) {
    for (const SeedPair& pair : run.pairs) {
      auto found = std::find_if(pairs.begin(), pairs.end(), [&](const PairAggregate& a) {
        return a.state == pair.state && a.sensor == pair.sensor;
      });
      if (found == pairs.end()) {
        pairs.push_back({});
        found = pairs.end() - 1;
        found->state = pair.state;
        found->sensor = pair.sensor;
      }
      found->add(pair);
    }
    for (const Alarm& a : run.alarms) alarms.emplace_back(seed, a);
    simulated_time_s += run.simulated_time_s;
    for (std::size_t k = 0; k < run.event_counts.size() && k < event_counts.size(); ++k) {
      event_counts[k] += run.event_counts[k];
    }
  }
  int status() const { return stop_status != 0 ? stop_status : failures.empty() ? 0 : 1; }
};

// The study's summary as one JSON object (--summary json).
void write_study_json(std::ostream& out, const std::string& path, const RunOptions& options, SeedRange seeds,
                      std::uint64_t last_reported, const StudyTotals& totals, double wall_time_s) {
  JsonWriter w;
  w.begin_object();
  w.key("program").value(path == "-" ? "<stdin>" : path);
  w.key("cycles").value(options.cycles);
  w.key("seeds")
      .begin_array()
      .value(static_cast<double>(seeds.first))
      .value(static_cast<double>(last_reported));
  w.end_array();
  w.key("weighting").value(std::string(to_string(options.weighting)));
  w.key("feedback").value(std::string(to_string(options.effective_feedback())));
  w.key("estimator").value(to_string(options.effective_estimator()));
  w.key("pairs").begin_array();
  for (const PairAggregate& p : totals.pairs) write_pair(w, p.summary());
  w.end_array();
  w.key("failures").begin_array();
  for (const StudyTotals::Failure& f : totals.failures) {
    w.begin_object();
    w.key("seed").value(static_cast<double>(f.seed));
    w.key("cycle").value(f.cycle);
    w.key("error").value(f.error);
    w.end_object();
  }
  w.end_array();
  w.key("alarms").begin_array();
  for (const auto& [seed, alarm] : totals.alarms) write_alarm(w, alarm, seed);
  w.end_array();
  write_event_counts(w, totals.event_counts);
  w.key("simulated_time_s").value(totals.simulated_time_s);
  w.key("wall_time_s").value(wall_time_s);
  w.end_object();
  out << w.text() << '\n';
}

// The study's report for people.
void write_study_text(std::ostream& out, const std::string& path, const RunOptions& options, SeedRange seeds,
                      std::uint64_t last_reported, const StudyTotals& totals) {
  const int cycles = options.cycles;
  const std::string feedback(to_string(options.effective_feedback()));
  out << fmt::format("{}: seeds {}-{}, {} cycle{} each, weighting {}, feedback {}\n",
                     path == "-" ? "<stdin>" : path, seeds.first, last_reported, cycles,
                     cycles == 1 ? "" : "s", options.describe_weighting(), feedback);
  for (const PairAggregate& p : totals.pairs) {
    out << fmt::format("  ({}, {}): {} cycles, iterations {:.2f} mean / {} max, servo time {:.2f} s mean\n",
                       p.state, p.sensor, p.cycles, p.cycles ? double(p.iterations_total) / p.cycles : 0.0,
                       p.iterations_max, p.cycles ? p.servo_time_total_s / p.cycles : 0.0);
    const double n = p.seeds ? p.seeds : 1;
    for (int i = 0; i < 6; ++i) {
      if (p.H[i] == 0.0) continue;
      std::string line = fmt::format("    {}: K {:.3g}, P {:.3g} (means over seeds)",
                                     component_names[static_cast<std::size_t>(i)], p.K[i] / n, p.P[i] / n);
      if (p.error_samples) {
        line += fmt::format(", final error {:.3g} RMS / {:.3g} max, spread over seeds {:.3g}", p.rms()[i],
                            p.error_max_abs[i], p.spread()[i]);
      }
      out << line << '\n';
    }
    out << promise_line(p.promise);
  }
  out << alarm_report(totals.alarms, true);
  if (!totals.failures.empty()) {
    int first = totals.failures.front().cycle, last = first;
    for (const StudyTotals::Failure& f : totals.failures) {
      first = std::min(first, f.cycle), last = std::max(last, f.cycle);
    }
    out << fmt::format("  {} of {} seeds failed, in cycles {} to {}\n", totals.failures.size(),
                       totals.reported, first, last);
  }
}

}  // namespace

std::optional<SeedRange> parse_seed_range(std::string_view text) {
  const auto dash = text.find('-');
  const auto first = parse_seed(text.substr(0, dash));
  const auto last = dash == std::string_view::npos ? first : parse_seed(text.substr(dash + 1));
  if (!first || !last || *first > *last) return std::nullopt;
  return SeedRange{*first, *last};
}

int run_seed_study(const std::string& path, const RunOptions& options, SeedRange seeds, std::ostream& out,
                   std::ostream& err) {
  const auto started = std::chrono::steady_clock::now();
  if (seeds.last - seeds.first >= max_study_seeds) {
    err << fmt::format("slp run: --seeds {}-{} is more than {} seeds\n", seeds.first, seeds.last,
                       max_study_seeds);
    return 2;
  }
  // Standard input is read once, here, and every seed runs what it held (each seed reading it
  // would leave the seeds after the first an empty program).
  std::optional<FileText> standard_input;
  if (path == "-") standard_input = read_file_text(path);
  const FileText* read = standard_input ? &*standard_input : nullptr;
  OutputFile trace_file, events_file;
  std::ostream* trace = nullptr;
  std::ostream* events = nullptr;
  if (options.trace || options.events || options.report_page) {
    if (const int status = open_study_outputs(path, read, options, trace_file, events_file, err); status != 0)
      return status;
    if (options.trace) trace = &trace_file.stream();
    if (options.events) events = &events_file.stream();
  }
  // The seeds' histories, in seed order, for the report page.
  std::vector<std::unique_ptr<RunHistory>> histories;
  // After the report: the page, then a trace or events that could not be written make the study's
  // status 2.
  const auto finish_trace = [&](int status) {
    if (options.report_page && !histories.empty()) {
      ReportTitle title = report_title(path, options);
      title.first_seed = histories.front()->seed();
      title.last_seed = histories.back()->seed();
      title.outcome =
          fmt::format("{} seed{} in the page{}.", histories.size(), histories.size() == 1 ? "" : "s",
                      status == 0 ? "" : fmt::format("; the study ended with exit status {}", status));
      std::vector<const RunHistory*> runs;
      for (const auto& h : histories) runs.push_back(h.get());
      const int page_status = write_report_page(*options.report_page, report_page(title, runs), err);
      if (status == 0) status = page_status;
    }
    for (const auto& [file, name, option] : {std::tuple{&trace_file, "--trace", &options.trace},
                                             std::tuple{&events_file, "--events", &options.events}}) {
      if (!*option) continue;
      const std::string error = file->close();
      if (error.empty()) continue;
      err << fmt::format("{}: error: {}: cannot write: {}\n", **option, name, error);
      if (status == 0) status = 2;
    }
    return status;
  };
  SeedPool pool(path, read, options, seeds, trace != nullptr, events != nullptr);
  StudyTotals totals;
  totals.reported = pool.count();
  for (std::uint64_t i = 0; i < pool.count(); ++i) {
    SeedRun run = pool.take(i);
    // The program's own PRINTs and warnings are the first seed's only; an error is the first
    // failing seed's (with --keep-going the others are counted in the summary).
    // With --summary json standard output is the summary alone (docs/commands.md).
    if (i == 0) (options.summary_json ? err : out) << run.out;
    if (i == 0 || (run.status != 0 && totals.failures.empty())) err << run.err;
    if (run.stop_status != 0) {
      err << fmt::format(
          "slp run: the study stopped at seed {} ({}); the report covers the {} seed{} before it\n",
          seeds.first + i, options.stop ? options.stop->reason() : "interrupted", i, i == 1 ? "" : "s");
      totals.reported = i;
      totals.stop_status = run.stop_status;
      break;
    }
    if (run.status != 0) {
      if (!options.keep_going) {
        err << fmt::format("slp run: the study stopped at seed {}\n", seeds.first + i);
        return finish_trace(run.status);
      }
      totals.add_failure(seeds.first + i, run);
    }
    if (trace) *trace << run.trace;
    if (events) *events << run.events;
    if (run.history) histories.push_back(std::move(run.history));
    totals.add(seeds.first + i, run);
  }
  // docs/commands.md, *Signals*: the report so far, none after an emergency stop.
  if (totals.stop_status != 0 && (totals.reported == 0 || (options.stop && options.stop->emergency()))) {
    return finish_trace(totals.stop_status);
  }
  const std::uint64_t last_reported = seeds.first + totals.reported - 1;
  const double wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (options.summary_json) {
    write_study_json(out, path, options, seeds, last_reported, totals, wall_time_s);
  } else {
    write_study_text(out, path, options, seeds, last_reported, totals);
  }
  return finish_trace(totals.status());
}

}  // namespace slp
