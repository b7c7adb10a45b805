#pragma once
// An actuator of the cell (concepts.md, files.md "Actuator file").

#include <array>
#include <cstddef>
#include <limits>
#include <string>

#include "runtime/vector6.hpp"

namespace slp {

// A value given once for translation and once for rotation.
struct TranslationRotation {
  double translational = 0.0;  // mm
  double rotational = 0.0;     // degrees

  // (t, t, t, r, r, r): the translational value for x y z, the rotational one for o a t.
  Vector6 six() const;
};

// The box an actuator can reach (docs/definitions.md, "Reach"): for each of x, y and z of its poses
// (mm, in the frame its poses are given in), the lowest and the highest value a target may have.
// An axis without a `reach` line is unbounded.
struct Reach {
  static constexpr double unbounded = std::numeric_limits<double>::infinity();
  std::array<double, 3> low{-unbounded, -unbounded, -unbounded};
  std::array<double, 3> high{unbounded, unbounded, unbounded};

  bool bounded(int axis) const;
  bool any() const { return bounded(0) || bounded(1) || bounded(2); }
  // Whether `value` lies within the reach on `axis` (0 x, 1 y, 2 z), ends included.
  bool within(int axis, double value) const;
};

// A validated actuator definition; the constructor throws DefinitionError naming the actuator.
class Actuator {
 public:
  Actuator(std::string name, int address, TranslationRotation resolution, TranslationRotation repeatability);

  const std::string& name() const { return name_; }
  int address() const { return address_; }
  const TranslationRotation& resolution() const { return resolution_; }
  const TranslationRotation& repeatability() const { return repeatability_; }
  const Reach& reach() const { return reach_; }
  // Bounds the reach on `axis` (0 x, 1 y, 2 z); throws DefinitionError when low > high or an end is
  // not finite.
  void set_reach(int axis, double low, double high);

  // model.md §8: repeatability² / 3 + resolution² / 12 per component (mm², deg²): the variance of
  // a uniform repeatability error of that half-width plus a uniform rounding to the resolution.
  Vector6 initial_noise() const;

  // Its place in the installed task's actuators (NamedTable::add sets it): what the engine keeps
  // its own state of the actuator by, so that no map is searched per command.
  std::size_t slot() const { return slot_; }
  void set_slot(std::size_t slot) { slot_ = slot; }

 private:
  std::string name_;
  int address_;
  std::size_t slot_ = static_cast<std::size_t>(-1);
  TranslationRotation resolution_;
  TranslationRotation repeatability_;
  Reach reach_;
};

}  // namespace slp
