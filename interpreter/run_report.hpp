#pragma once
// What a run tells its user at its end (cli.md): the summary as JSON and the short human report;
// the trace and the warnings as it goes are the language's (language/run_trace.hpp).

#include <cstdint>
#include <fstream>
#include <iosfwd>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "language/json.hpp"
#include "language/run_trace.hpp"
#include "runtime/engine.hpp"

namespace slp {

// The report's lines on `alarms` (noise alarms, model.md §11): one per item and component, with how
// many times it was raised and in which cycle first; nothing when there are none.
std::string alarm_report(const std::vector<std::pair<std::uint64_t, Alarm>>& alarms, bool with_seeds);

// One entry of the summary's `pairs` (cli.md): from one run, or over the seeds of a study.
struct PairSummary {
  std::string state;
  std::string sensor;
  int cycles = 0;
  double iterations_mean = 0.0;
  int iterations_max = 0;
  double servo_time_mean_s = 0.0;
  double servo_time_max_s = 0.0;
  Vector6 K = Vector6::Zero(), P = Vector6::Zero(), v = Vector6::Zero(), u = Vector6::Zero();
  bool has_error = false;  // the simulator's truth was sampled: `final_error`, else null
  Vector6 error_rms = Vector6::Zero();
  Vector6 error_max_abs = Vector6::Zero();
  std::optional<Vector6> rms_spread_over_seeds;  // a study's only
  PairStatistics promise;                        // its readings, ends within tolerance, confidence
};
// What a pair's servos promised and kept (docs/model.md, "Stopping by confidence"): the readings a
// servo took, the share of ends within tolerance by the simulator's truth, the mean confidence the
// state filter reached and how many servos stopped short of the confidence asked. The human line
// ("    readings 37.9 mean; within tolerance 95.1 % of 600 ends; confidence 0.962 mean, 2 short"),
// empty when none was taken; and the summary's keys.
std::string promise_line(const PairStatistics& s);
void write_promise(JsonWriter& w, const PairStatistics& s);
// Adds the promise's counts of `from` to `into` (over seeds).
void add_promise(PairStatistics& into, const PairStatistics& from);
void write_pair(JsonWriter& w, const PairSummary& pair);
// One entry of the summary's `alarms`; a study's carries its seed.
void write_alarm(JsonWriter& w, const Alarm& alarm, std::optional<std::uint64_t> seed = std::nullopt);
// Six numbers as a JSON array.
void write_six(JsonWriter& w, const Vector6& v);

// The summary's `events`: how many of each kind (language/run_events.hpp), every kind present.
void write_event_counts(JsonWriter& w, const std::vector<long long>& counts);

// cli.md, *Summary (JSON)*.
std::string summary_json(const RunDescription& run, const Engine& engine);

// The human report: per pair the cycles, iterations (mean / max), servo time, final gain and
// covariance in the measured components and, in simulation, the final positional error.
std::string human_report(const RunDescription& run, const Engine& engine);

// The interpreter's RunReporter for `slp run`: summary_json or human_report.
void print_run_report(std::ostream& out, const RunDescription& run, const Engine& engine, bool json);

}  // namespace slp
