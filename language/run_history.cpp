#include "language/run_history.hpp"

namespace slp {

void RunHistory::servo_cycle(const ServoRecord& r) {
  ServoRow row;
  row.cycle = r.program_cycle;
  row.pair_cycle = r.pair_cycle;
  row.state = r.state ? r.state->name() : (r.actuator ? r.actuator->name() : "");
  row.sensor = r.sensor ? r.sensor->name() : "";
  row.iterations = r.iterations;
  row.readings = r.readings;
  row.servo_time_s = r.servo_time_s;
  row.gain = r.gain;
  row.measurement_noise = r.measurement_noise;
  row.system_noise = r.system_noise;
  row.error = r.error;
  row.sd = r.sd;
  if (r.state) row.tolerance = r.state->tolerance();
  row.confidence = r.confidence;
  rows_.push_back(std::move(row));
}

void RunHistory::alarm(const Alarm& alarm) { alarms_.push_back(alarm); }

void RunHistory::event(const RunEvent& event) { events_.push_back(event); }

}  // namespace slp
