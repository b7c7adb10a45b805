#include "language/device_tap.hpp"

#include <fmt/format.h>

#include <unistd.h>

#include <iostream>
#include <istream>
#include <ostream>
#include <string>

#include "language/signal_stop.hpp"
#include "runtime/pose.hpp"

namespace slp {

namespace {

long long sensor_key(int address, int activation) {
  return static_cast<long long>(address) * 1000 + activation;
}

}  // namespace

DeviceTap::DeviceTap(Devices& inner, const InstalledTask& task, TapOptions options, std::ostream& out,
                     std::ostream& prompt, std::istream& in)
    : inner_(inner), options_(options), out_(out), prompt_(prompt), in_(in) {
  for (const Actuator& a : task.actuators()) actuator_names_.emplace(a.address(), a.name());
  for (const IoChannel& c : task.io_channels().all()) actuator_names_.emplace(c.address, c.device);
  for (const Sensor& s : task.sensors())
    if (!s.is_compound()) sensor_names_.emplace(sensor_key(s.address(), s.activation()), s.name());
}

SensorReply DeviceTap::read(const SensorRequest& request) {
  const SensorReply reply = inner_.read(request);
  if (options_.verbose) {
    const auto name = sensor_names_.find(sensor_key(request.address, request.activation));
    std::string values;
    for (std::size_t i = 0; i < reply.count && i < reply.values.size(); ++i) {
      values += fmt::format("{}{}", i ? ", " : "", readable_number(reply.values[i]));
    }
    out_ << fmt::format("{} -> [{}] terminator {}\n",
                        describe(name == sensor_names_.end() ? "?" : name->second, request), values,
                        reply.terminator);
  }
  return reply;
}

void DeviceTap::confirm(const std::string& text) {
  prompt_ << "step: " << text << " [Enter: send, q: stop] " << std::flush;
  std::string line;
  LineRead read = LineRead::end;
  if (&in_ == &std::cin) {
    // Not through std::cin's buffer: stdio's cannot be waited on together with a signal.
    read = read_line_until_stop(STDIN_FILENO, line);
  } else if (std::getline(in_, line)) {
    read = LineRead::line;
  }
  if (read == LineRead::stopped && options_.stop) {
    prompt_ << '\n';
    throw StopError(options_.stop->reason(), options_.stop->requested(), options_.stop->emergency());
  }
  if (read != LineRead::line) {
    prompt_ << '\n';
    throw StopError("stopped at the --step prompt: standard input ended before the motion was confirmed", 0,
                    false);
  }
  const auto first = line.find_first_not_of(" \t\r");
  const auto last = line.find_last_not_of(" \t\r");
  const std::string answer = first == std::string::npos ? "" : line.substr(first, last - first + 1);
  if (answer == "q" || answer == "Q") {
    if (&in_ != &std::cin || isatty(STDIN_FILENO) != 1) prompt_ << '\n';  // a terminal echoed one
    throw StopError("stopped at the --step prompt (`q`)", 0, false);
  }
}

ActuatorReply DeviceTap::command(const ActuatorRequest& request) {
  // Nothing to show: straight through (describing every command cost a third of a study's time).
  if (!options_.step && !options_.verbose && !options_.dry_run) return inner_.command(request);
  const auto name = actuator_names_.find(request.address);
  const std::string text = describe(name == actuator_names_.end() ? "?" : name->second, request);
  if (options_.step && is_motion(request.command)) confirm(text);
  const ActuatorReply reply = inner_.command(request);
  if (options_.verbose) {
    if (request.command == ActuatorCommand::read_level && reply.code == device_success) {
      out_ << fmt::format("{} -> {} level {}\n", text, reply.code, reply.level);
    } else {
      out_ << fmt::format("{} -> {}\n", text, reply.code);
    }
  } else if (options_.dry_run) {
    out_ << text << '\n';
  }
  return reply;
}

}  // namespace slp
