#pragma once
// What a run writes as it goes (cli.md): the trace (one CSV row per servo cycle) and the alarms
// as warnings; and what a run is, for the report a front end prints at its end
// (interpreter/run_report.hpp).

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <set>
#include <string>

#include "runtime/engine.hpp"

namespace slp {

// Writes `--trace FILE.csv` as servo cycles happen and prints alarms as warnings: the first alarm
// of each item and component (a sensor's noise in o, say) only; the report counts the rest.
class TraceWriter final : public EngineObserver {
 public:
  // `trace` may be null (no trace file); alarms go to `warnings`.
  TraceWriter(std::ostream* trace, std::uint64_t seed, std::ostream& warnings);

  void servo_cycle(const ServoRecord& record) override;
  void alarm(const Alarm& alarm) override;

  static std::string header();

 private:
  std::ostream* trace_;
  std::uint64_t seed_;
  std::ostream& warnings_;
  std::set<std::string> warned_;  // alarm_subject() of every alarm printed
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
};

// Prints the report at the end of a run (the human one, or the summary as JSON when `json`): the
// front end's (interpreter/run_report.hpp), so that the language formats no report.
using RunReporter =
    std::function<void(std::ostream& out, const RunDescription& run, const Engine& engine, bool json)>;

}  // namespace slp
