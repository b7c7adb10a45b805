#pragma once
// An actuator of the cell (concepts.md, files.md "Actuator file").

#include <cstddef>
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

// A validated actuator definition; the constructor throws DefinitionError naming the actuator.
class Actuator {
 public:
  Actuator(std::string name, int address, TranslationRotation resolution, TranslationRotation repeatability);

  const std::string& name() const { return name_; }
  int address() const { return address_; }
  const TranslationRotation& resolution() const { return resolution_; }
  const TranslationRotation& repeatability() const { return repeatability_; }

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
};

}  // namespace slp
