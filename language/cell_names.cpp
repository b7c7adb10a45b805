#include "language/cell_names.hpp"

#include <fmt/format.h>

#include "language/evaluation_error.hpp"

namespace slp {

const Actuator& CellNames::actuator(const Name& name) const {
  if (bound(name, Binding::Kind::actuator)) return task_.actuators().at(bindings_[name].index);
  if (const Actuator* a = task_.find_actuator(name.key)) return *a;
  throw EvaluationError(name.range, fmt::format("unknown actuator `{}`", name.spelling));
}

const Sensor& CellNames::sensor(const Name& name) const {
  if (const Sensor* s = bound_sensor(name)) return *s;
  if (const Sensor* s = task_.find_sensor(name.key)) return *s;
  throw EvaluationError(name.range, fmt::format("unknown sensor `{}`", name.spelling));
}

State& CellNames::state(const Name& name) const {
  if (bound_state(name)) {
    // Empty: a state the program teaches, not taught yet when this runs.
    if (State* s = states_.at_slot(bindings_[name].index)) return *s;
  } else if (State* s = states_.find(name.key)) {
    return *s;
  }
  throw EvaluationError(name.range,
                        fmt::format("unknown state `{}`: it is not in the state file and nothing has "
                                    "taught it yet",
                                    name.spelling));
}

State& CellNames::positioned(State& target, const SourceRange& motion) const {
  if (target.has_position()) return target;
  throw EvaluationError(motion, fmt::format("state `{}` has no taught position: {}, and nothing has "
                                            "taught it (TEACH or DEFINE) before this motion",
                                            target.name(), missing_position_reason(definitions_)));
}

State& CellNames::state_to_teach(const Name& name) const {
  if (bound_state(name)) {
    if (State* s = states_.at_slot(bindings_[name].index)) return *s;
  } else if (State* s = states_.find(name.key)) {
    return *s;
  }
  // Takes the slot reserved for it (StateTable::add).
  return states_.add(State(name.spelling, Correction(), Vector6::Zero(), Vector6::Zero()));
}

std::size_t CellNames::attribute_of(const Sensor& s, const Name& name) const {
  if (bound(name, Binding::Kind::attribute) && bindings_[name].index < s.attributes().size()) {
    return bindings_[name].index;
  }
  if (const auto i = s.attribute_index(name.key)) return *i;
  throw EvaluationError(name.range,
                        fmt::format("sensor `{}` has no attribute `{}`", s.name(), name.spelling));
}

int CellNames::component_of(const Name& component) const {
  if (const Binding& b = bindings_[component]; b.kind == Binding::Kind::component)
    return static_cast<int>(b.index);
  return component_index(component.key);
}

const IoChannel& CellNames::io_channel(const Name& channel, const Name& device) const {
  if (bound(channel, Binding::Kind::io_channel)) return io_channel(channel);
  if (const IoChannel* c = task_.io_channels().find(device.key, channel.key)) return *c;
  throw EvaluationError(channel.range,
                        fmt::format("`{}` has no input or output `{}`", device.spelling, channel.spelling));
}

std::string CellNames::failing_device(const Name& name) const {
  if (const Sensor* s = bound_sensor(name)) return s->name();
  if (bound(name, Binding::Kind::io_device)) return name.spelling;
  if (!task_.find_sensor(name.key) && task_.io_channels().has_device(name.key)) return name.spelling;
  return sensor(name).name();
}

}  // namespace slp
