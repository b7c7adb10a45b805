#pragma once
// The simulated clock (simulation.md "Time"): servo time as a cell operator would see it.

namespace slp {

// What each kind of bus transaction costs in simulated time. Options of a run.
struct ClockCosts {
  double reading_s = 0.1;              // one sensor reading
  double move_s = 0.3;                 // one relative move (command 5), whatever its size
  double full_speed_mm_per_s = 500.0;  // translational speed at 100 %
  double full_speed_deg_per_s = 90.0;  // rotational speed at 100 %
};

class SimulatedClock {
 public:
  explicit SimulatedClock(const ClockCosts& costs = {}) : costs_(costs) {}

  const ClockCosts& costs() const { return costs_; }
  double now_s() const { return now_s_; }

  // A motion to a state (commands 3, 9, 10) of `length_mm` and `turn_deg` at `speed_percent`
  // (> 0): translation and rotation run together, so the motion takes the slower of the two.
  double motion_time_s(double length_mm, double turn_deg, double speed_percent) const;

  void advance_reading() { now_s_ += costs_.reading_s; }
  void advance_move() { now_s_ += costs_.move_s; }
  void advance_motion(double length_mm, double turn_deg, double speed_percent) {
    now_s_ += motion_time_s(length_mm, turn_deg, speed_percent);
  }
  // `WAIT n SECONDS`; a negative wait does not turn the clock back.
  void advance(double seconds) {
    if (seconds > 0.0) now_s_ += seconds;
  }

 private:
  ClockCosts costs_;
  double now_s_ = 0.0;
};

}  // namespace slp
