#include "runtime/actuator.hpp"

#include <fmt/format.h>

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

Vector6 Actuator::initial_noise() const {
  const Vector6 repeat = repeatability_.six();
  const Vector6 resolution = resolution_.six();
  return repeat.cwiseProduct(repeat) / 3.0 + resolution.cwiseProduct(resolution) / 12.0;
}

}  // namespace slp
