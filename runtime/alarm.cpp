#include "runtime/alarm.hpp"

#include <fmt/format.h>

namespace slp {

std::string_view to_string(Alarm::Kind kind) {
  switch (kind) {
    case Alarm::Kind::sensor:
      return "sensor";
    case Alarm::Kind::actuator:
      return "actuator";
    case Alarm::Kind::state:
      return "state";
    case Alarm::Kind::confidence:
      return "confidence";
    case Alarm::Kind::dropped:
      return "dropped";
  }
  return "sensor";
}

std::string Alarm::message() const {
  if (kind == Kind::confidence) {
    return fmt::format(
        "servo of {} reached its iteration limit {} with {:.1f} % confidence in {} that it is within "
        "tolerance ({:g} % asked)",
        name, limit, 100.0 * value, component_names[static_cast<std::size_t>(component)], 100.0 * initial);
  }
  if (kind == Kind::dropped)
    return fmt::format("sensor `{}` dropped out of a fused servo at {}", name, reason);
  return fmt::format(
      "estimated noise of {} `{}` in {} is {:.6g}, more than {:g} times its initial value {:.6g}",
      to_string(kind), name, component_names[static_cast<std::size_t>(component)], value, factor, initial);
}

}  // namespace slp
