#pragma once
// Noise alarms (model.md §11): the estimated noise of a sensor, an actuator or a state above a
// factor (5 by default) times its initial value, reported once per crossing; and the state filter's
// confidence alarm: a servo that reached its iteration limit short of the confidence asked
// (docs/model.md, "Stopping by confidence"); the dropped alarm: a sensor of a fused servo that
// could not be used and that the others went on without.

#include <array>
#include <string>

#include "runtime/vector6.hpp"

namespace slp {

// One alarm raised.
struct Alarm {
  enum class Kind { sensor, actuator, state, confidence, dropped };
  int program_cycle = 0;
  Kind kind = Kind::sensor;
  std::string name;      // as defined; a confidence alarm: "START with camera"
  int component = 0;     // 0..5: x y z o a t
  double value = 0.0;    // the estimate that crossed (mm², deg²); the confidence reached
  double initial = 0.0;  // the confidence asked for a confidence alarm
  double factor = 5.0;
  int limit = 0;  // a confidence alarm: the iteration limit
  // A dropped alarm (a sensor left a fused servo, docs/model.md "Several sensors on one state"):
  // `name` the sensor, `reason` why and who went on ("START: reads 0, outside its range 1 to 255;
  // the servo went on with edge").
  std::string reason;
  // "estimated noise of sensor `camera` in x is 0.62, more than 5 times its initial value 0.1";
  // "servo of START with camera reached its iteration limit 100 with 81.2 % confidence in x that it
  // is within tolerance (95 % asked)"
  std::string message() const;
};

std::string_view to_string(Alarm::Kind kind);  // "sensor", "actuator", "state", "confidence", "dropped"

// Watches one item's noise estimate against its initial value. A component whose initial value is
// zero has no scale to exceed and is not watched (the estimators of model.md §9 never make such a
// component grow for a dynamic sensor, an actuator or a state measured by one).
class NoiseWatch {
 public:
  NoiseWatch() = default;
  explicit NoiseWatch(const Vector6& initial) : initial_(initial) {}

  const Vector6& initial() const { return initial_; }

  // Calls raise(component) for every component that is above factor × initial now and was not at
  // the last check; a component that falls back to or below it may cross again later.
  template <class Raise>
  void check(const Vector6& value, double factor, Raise&& raise) {
    for (int i = 0; i < 6; ++i) {
      if (initial_[i] <= 0.0) continue;
      const bool above = value[i] > factor * initial_[i];
      if (above && !above_[i]) raise(i);
      above_[i] = above;
    }
  }

 private:
  Vector6 initial_ = Vector6::Zero();
  std::array<bool, 6> above_{};
};

}  // namespace slp
