#include "runtime/actuator.hpp"

#include <fmt/format.h>

#include <cmath>

#include "runtime/definition_error.hpp"

namespace slp {

Vector6 TranslationRotation::six() const {
  Vector6 v;
  v << translational, translational, translational, rotational, rotational, rotational;
  return v;
}

Actuator::Actuator(std::string name, int address, TranslationRotation resolution,
                   TranslationRotation repeatability)
    : name_(std::move(name)), address_(address), resolution_(resolution), repeatability_(repeatability) {
  const auto fail = [&](const std::string& what) {
    throw DefinitionError(DefinitionKind::actuator, name_, fmt::format("actuator `{}`: {}", name_, what));
  };
  if (address < 0 || address > 255) fail(fmt::format("bus address {} is outside 0 to 255", address));
  const auto check = [&](double value, const char* what, const char* unit, const char* plural) {
    if (!(value >= 0.0)) fail(fmt::format("{} is {} {}; {} cannot be negative", what, value, unit, plural));
  };
  check(resolution.translational, "translational resolution", "mm", "resolutions");
  check(resolution.rotational, "rotational resolution", "degrees", "resolutions");
  check(repeatability.translational, "translational repeatability", "mm", "repeatabilities");
  check(repeatability.rotational, "rotational repeatability", "degrees", "repeatabilities");
}

bool Reach::bounded(int axis) const {
  const auto i = static_cast<std::size_t>(axis);
  return low[i] != -unbounded || high[i] != unbounded;
}

bool Reach::within(int axis, double value) const {
  const auto i = static_cast<std::size_t>(axis);
  return value >= low[i] && value <= high[i];
}

void Actuator::set_reach(int axis, double low, double high) {
  constexpr const char* names[] = {"x", "y", "z"};
  if (axis < 0 || axis > 2 || !std::isfinite(low) || !std::isfinite(high) || low > high) {
    throw DefinitionError(DefinitionKind::actuator, name_,
                          fmt::format("actuator `{}`: the reach {} to {} in {} is not a range", name_, low,
                                      high, axis >= 0 && axis <= 2 ? names[axis] : "?"));
  }
  reach_.low[static_cast<std::size_t>(axis)] = low;
  reach_.high[static_cast<std::size_t>(axis)] = high;
}

Vector6 Actuator::initial_noise() const {
  const Vector6 repeat = repeatability_.six();
  const Vector6 resolution = resolution_.six();
  return repeat.cwiseProduct(repeat) / 3.0 + resolution.cwiseProduct(resolution) / 12.0;
}

}  // namespace slp
