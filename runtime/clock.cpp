#include "runtime/clock.hpp"

#include <algorithm>

namespace slp {

double SimulatedClock::motion_time_s(double length_mm, double turn_deg, double speed_percent) const {
  const double fraction = speed_percent / 100.0;
  const double translation_s = length_mm / (costs_.full_speed_mm_per_s * fraction);
  const double rotation_s = turn_deg / (costs_.full_speed_deg_per_s * fraction);
  return std::max(translation_s, rotation_s);
}

}  // namespace slp
