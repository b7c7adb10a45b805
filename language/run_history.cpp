#include "language/run_history.hpp"

#include <algorithm>

namespace slp {

void RunHistory::servo_cycle(const ServoRecord& r, std::optional<double> time_s, const std::string& site) {
  ServoRow row;
  const std::string& state = r.state ? r.state->name() : (r.actuator ? r.actuator->name() : empty_);
  const std::string& sensor = r.sensor ? r.sensor->name() : empty_;
  if (pairs_.empty() || pairs_[last_pair_].state != state || pairs_[last_pair_].sensor != sensor) {
    const auto found = std::find_if(pairs_.begin(), pairs_.end(), [&](const HistoryPair& p) {
      return p.state == state && p.sensor == sensor;
    });
    last_pair_ = static_cast<std::uint32_t>(found - pairs_.begin());
    if (found == pairs_.end()) {
      pairs_.push_back(
          {state, sensor, r.state ? std::optional<Vector6>(r.state->tolerance()) : std::nullopt});
    }
  }
  row.pair = last_pair_;
  row.cycle = r.program_cycle;
  row.pair_cycle = r.pair_cycle;
  row.iterations = r.iterations;
  row.readings = r.readings;
  row.servo_time_s = r.servo_time_s;
  row.gain = r.gain.cast<float>();
  row.measurement_noise = r.measurement_noise.cast<float>();
  row.system_noise = r.system_noise.cast<float>();
  if (r.error) row.error = r.error->cast<float>();
  if (r.sd) row.sd = r.sd->cast<float>();
  if (r.share) row.share = r.share->cast<float>();
  row.confidence = r.confidence;
  row.time_s = time_s;
  if (site != sites_.back()) sites_.push_back(site);
  row.site = site.empty() ? 0 : sites_.size() - 1;
  rows_.push_back(row);
}

void RunHistory::alarm(const Alarm& alarm) { alarms_.push_back(alarm); }

void RunHistory::event(const RunEvent& event) {
  if (keeps_events_ && event.kind != EventKind::servo_end) events_.push_back(event);
}

}  // namespace slp
