#pragma once
// What a run writes as it goes (cli.md): the trace (one CSV row per servo cycle) and the alarms
// as warnings; and what a run is, for the report a front end prints at its end
// (interpreter/run_report.hpp).

#include <chrono>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "runtime/engine.hpp"

namespace slp {

// `--trace-format` (docs/commands.md, *The trace*): a row per servo cycle (`long`, the default), or
// a row per moment of simulated time with a column per pair and quantity (`wide`, what plotting
// tools such as PlotJuggler load).
enum class TraceFormat { long_rows, wide };

// Writes `--trace FILE.csv` as servo cycles happen and prints alarms as warnings: the first alarm
// of each item and component (a sensor's noise in o, say) only; the report counts the rest.
class TraceWriter final : public EngineObserver {
 public:
  // `trace` may be null (no trace file); alarms go to `warnings`. A wide trace is held until
  // finish(): its columns are the pairs the run met.
  TraceWriter(std::ostream* trace, std::uint64_t seed, std::ostream& warnings,
              TraceFormat format = TraceFormat::long_rows);

  void servo_cycle(const ServoRecord& record) override;
  void alarm(const Alarm& alarm) override;
  // The wide trace's clock: simulated seconds (none on a real cell: then the run's own seconds).
  void set_clock(std::function<std::optional<double>()> clock) { clock_ = std::move(clock); }
  // Writes a wide trace (header and rows); nothing for a long one, written as it went.
  void finish();

  // The long trace's header line.
  static std::string header();
  // The quantities of a pair after `seed, cycle, state, sensor`: `iterations`, ..., `K_x`, ...
  static std::vector<std::string> quantities();
  // A record's values of quantities(), as the trace writes them (empty where unknown).
  static std::vector<std::string> values(const ServoRecord& record);

 private:
  struct WideRow {
    double time_s = 0.0;
    int cycle = 0;
    std::map<std::size_t, std::vector<std::string>> pairs;  // by column block
  };

  std::ostream* trace_;
  std::uint64_t seed_;
  std::ostream& warnings_;
  TraceFormat format_;
  std::set<std::string> warned_;  // alarm_subject() of every alarm printed
  std::function<std::optional<double>()> clock_;
  std::vector<std::string> wide_pairs_;  // `STATE/sensor`, in the order they first ended a cycle
  std::vector<WideRow> wide_rows_;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
};

// "sensor `force` in o": what an alarm is about, the same for every crossing of the same noise.
std::string alarm_subject(const Alarm& alarm);

struct RunDescription {
  std::string program;
  int cycles = 0;
  std::uint64_t first_seed = 1;
  std::uint64_t last_seed = 1;
  std::string weighting;
  std::string weighting_description;  // for people: the mode, and the estimator if not its default
  std::string feedback;
  std::string estimator;
  double wall_time_s = 0.0;
  bool simulated = true;
  std::vector<long long> event_counts;  // by EventKind (run_events.hpp): the summary's `events`
};

// Prints the report at the end of a run (the human one, or the summary as JSON when `json`): the
// front end's (interpreter/run_report.hpp), so that the language formats no report.
using RunReporter =
    std::function<void(std::ostream& out, const RunDescription& run, const Engine& engine, bool json)>;

}  // namespace slp
