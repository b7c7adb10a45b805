#pragma once
// What a run did, kept in memory for the report page (`slp run --report`, interpreter/
// report_page.hpp): every servo cycle's figures, every alarm and every event, in order. The run's
// outputs (run_outputs.hpp) make one when a page is asked for and let the engine and the
// evaluator tell it.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "language/run_events.hpp"
#include "runtime/engine.hpp"

namespace slp {

// One servo cycle of a pair (a row of the trace), with the state's tolerance.
struct ServoRow {
  int cycle = 0;       // the program cycle
  int pair_cycle = 0;  // 1 for the pair's first servo
  std::string state;   // the state, or the actuator of an (actuator, sensor) pair
  std::string sensor;
  int iterations = 0;  // moves
  int readings = 0;
  double servo_time_s = 0.0;
  Vector6 gain = Vector6::Zero();
  Vector6 measurement_noise = Vector6::Zero();  // v (mm², deg²)
  Vector6 system_noise = Vector6::Zero();       // u (mm², deg²)
  std::optional<Vector6> error;                 // simulation: the true remaining error (mm, deg)
  std::optional<Vector6> sd;         // the state filter's: its uncertainty (mm, deg), NaN unmeasured
  std::optional<Vector6> tolerance;  // the state's (mm, deg); none for an actuator's pair
  std::optional<double> confidence;
};

class RunHistory final : public EngineObserver, public EventSink {
 public:
  explicit RunHistory(std::uint64_t seed) : seed_(seed) {}

  void servo_cycle(const ServoRecord& record) override;
  void alarm(const Alarm& alarm) override;
  void event(const RunEvent& event) override;

  std::uint64_t seed() const { return seed_; }
  const std::vector<ServoRow>& rows() const { return rows_; }
  const std::vector<Alarm>& alarms() const { return alarms_; }
  const std::vector<RunEvent>& events() const { return events_; }

 private:
  std::uint64_t seed_;
  std::vector<ServoRow> rows_;
  std::vector<Alarm> alarms_;
  std::vector<RunEvent> events_;
};

}  // namespace slp
