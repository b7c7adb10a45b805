#pragma once
// How the simulated cell turns a true error into an attribute reading (simulation.md): the
// inverse of model.md §2 — project the sensor-frame error on the attribute's correction, convert
// the move size to sensor units with the inverse of the size function, centre on the set-point —
// plus noise, rounding and the range.

#include <optional>

#include <Eigen/Core>

#include "runtime/correction.hpp"
#include "runtime/sensor.hpp"

namespace slp {

// size⁻¹: the attribute error (sensor units) whose move size is `move`, for a size function that
// keeps the sign of the move and is monotonic (model.md §2.2).
//
// A function that is linear through 0 (probed at points from 1e-3 to 1e4 of either sign, to 1e-12
// relative) is inverted exactly, as move / slope, without calling it again. Any other is solved
// numerically on a bracket around 0 found by doubling outwards (Illinois false position, which
// also keeps the bracket, to a few ulps). A move the function cannot reach (it saturates) gives
// the end of the widest bracket tried, so the reading falls outside any range.
class SizeInverse {
 public:
  SizeInverse() = default;  // the identity
  // An empty function is the identity (model.md §2.2).
  explicit SizeInverse(SizeFunction size);

  bool is_linear() const { return !size_; }
  double operator()(double move) const { return size_ ? solve(move) : move * units_per_move_; }

 private:
  double solve(double move) const;

  SizeFunction size_;            // kept only when not linear
  double units_per_move_ = 1.0;  // linear: 1 / slope
  double guess_units_per_move_ = 1.0;
};

// What a reading of one attribute needs, worked out once from its definition.
class SimulatedAttribute {
 public:
  // `size` is the attribute's effective size function (its own, else the sensor's, else none).
  SimulatedAttribute(const Attribute& attribute, const SizeFunction& size);

  // The attribute's move size (mm or degrees) for a sensor-frame error correction: the motion
  // that would bring the sensor onto the state, referred to the sensor's origin. A turning
  // correction (q ≠ 0, through the origin or the point p) sees the turn about q; a translating
  // one (q = 0) the translation along p; one with neither sees nothing.
  double move_size(const Correction& error_sensor) const {
    if (turns_) return axis_.dot(error_sensor.rotation);
    return axis_.dot(error_sensor.translation);
  }
  bool turns() const { return turns_; }
  const Eigen::Vector3d& axis() const { return axis_; }

  // The reading for a move size (error plus noise, in move units): zero reads as the set-point,
  // a positive size below it (the servo's e = w − z is then positive, so it moves along +p, which
  // increases the attribute). Rounded to a whole unit when the attribute has a range; outside the
  // range it reads `low − 1` (simulation.md).
  double reading(double move, double set_point) const;
  // In free space (the `free` line, no set-point, no contact): the free-space reading moved by the
  // noise `move` (move units), rounded as above but kept within the range — a sensor touching
  // nothing saturates at its end rather than reads as out of view (simulation.md).
  double free_space_reading(double move) const;

  // What the attribute reads at zero error before any condition has set a set-point: the middle
  // of its range when it has one (a camera of 1 to 255 reads 128, a force of 0 to 60 reads 30),
  // else 0. So reading an attribute no condition has used is meaningful, and its noise does not
  // push it out of its range (simulation.md, "Readings").
  double nominal_reading() const { return range_ ? (range_->low + range_->high) / 2.0 : 0.0; }
  // The `free` extension line: what the attribute reads in free space, away from its part (a force
  // sensor touching nothing). Given, it is what the attribute reads, plus its noise, wherever the
  // actuator is, until a condition sets a set-point; and what a contact's depth adds to.
  const std::optional<double>& free_reading() const { return free_; }

  const std::optional<ReadingRange>& range() const { return range_; }
  const SizeInverse& inverse() const { return inverse_; }

 private:
  Eigen::Vector3d axis_ = Eigen::Vector3d::Zero();  // unit q when turning, unit p (or 0) when not
  bool turns_ = false;
  SizeInverse inverse_;
  std::optional<ReadingRange> range_;
  std::optional<double> free_;
};

}  // namespace slp
