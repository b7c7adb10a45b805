#pragma once
// What a run tells its user (cli.md): the trace (one CSV row per servo cycle), the summary as JSON,
// and the short human report at the end.

#include <cstdint>
#include <fstream>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "runtime/engine.hpp"

namespace slp {

// Writes `--trace FILE.csv` as servo cycles happen and prints alarms as warnings.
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
};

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

// cli.md, *Summary (JSON)*.
std::string summary_json(const RunDescription& run, const Engine& engine);

// The human report: per pair the cycles, iterations (mean / max), servo time, final gain and
// covariance in the measured components and, in simulation, the final positional error.
std::string human_report(const RunDescription& run, const Engine& engine);

}  // namespace slp
