#include "interpreter/device_tap.hpp"

#include <fmt/format.h>

#include <istream>
#include <ostream>
#include <string>

namespace slp {

namespace {

long long sensor_key(int address, int activation) {
  return static_cast<long long>(address) * 1000 + activation;
}

bool is_motion(ActuatorCommand command) {
  switch (command) {
    case ActuatorCommand::move_to_state:
    case ActuatorCommand::move_by:
    case ActuatorCommand::move_to_state_joint:
    case ActuatorCommand::move_to_state_line:
      return true;
    default:
      return false;
  }
}

}  // namespace

DeviceTap::DeviceTap(Devices& inner, const InstalledTask& task, TapOptions options, std::ostream& out,
                     std::ostream& prompt, std::istream& in)
    : inner_(inner), options_(options), out_(out), prompt_(prompt), in_(in) {
  for (const Actuator& a : task.actuators()) actuator_names_.emplace(a.address(), a.name());
  for (const Sensor& s : task.sensors())
    sensor_names_.emplace(sensor_key(s.address(), s.activation()), s.name());
}

SensorReply DeviceTap::read(const SensorRequest& request) {
  const SensorReply reply = inner_.read(request);
  if (options_.verbose) {
    const auto name = sensor_names_.find(sensor_key(request.address, request.activation));
    std::string values;
    for (std::size_t i = 0; i < reply.count && i < reply.values.size(); ++i) {
      values += fmt::format("{}{}", i ? ", " : "", reply.values[i]);
    }
    out_ << fmt::format("{} -> [{}] terminator {}\n",
                        describe(name == sensor_names_.end() ? "?" : name->second, request), values,
                        reply.terminator);
  }
  return reply;
}

ActuatorReply DeviceTap::command(const ActuatorRequest& request) {
  // Nothing to show: straight through (describing every command cost a third of a study's time).
  if (!options_.step && !options_.verbose && !options_.dry_run) return inner_.command(request);
  const auto name = actuator_names_.find(request.address);
  const std::string text = describe(name == actuator_names_.end() ? "?" : name->second, request);
  if (options_.step && is_motion(request.command)) {
    prompt_ << "step: " << text << " [Enter] " << std::flush;
    std::string line;
    std::getline(in_, line);
  }
  const ActuatorReply reply = inner_.command(request);
  if (options_.verbose) {
    out_ << fmt::format("{} -> {}\n", text, reply.code);
  } else if (options_.dry_run) {
    out_ << text << '\n';
  }
  return reply;
}

}  // namespace slp
