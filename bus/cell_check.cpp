#include "bus/cell_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <vector>

#include "bus/device_list.hpp"

namespace slp {

namespace {

bool announced(const std::vector<DeviceEntry>& heard, DeviceEntry::Kind kind, int address, int activation) {
  return std::any_of(heard.begin(), heard.end(), [&](const DeviceEntry& d) {
    return d.kind == kind && d.address == address &&
           (kind != DeviceEntry::Kind::sensor || d.activation == activation);
  });
}

}  // namespace

CellCheck check_cell(DdsCell& cell, const BusOptions& options, const InstalledTask& task,
                     std::uint64_t seed) {
  const auto everything_heard = [&](const std::vector<DeviceEntry>& heard) {
    if (heard.empty()) return false;  // a task of no devices still needs its cell: a slave heard
    for (const Sensor& s : task.sensors()) {
      if (!announced(heard, DeviceEntry::Kind::sensor, s.address(), s.activation())) return false;
    }
    for (const Actuator& a : task.actuators()) {
      if (!announced(heard, DeviceEntry::Kind::actuator, a.address(), -1)) return false;
    }
    // `slp slave` announces its simulated cell before its devices, with one writer: a simulated
    // cell's announcement has come when its devices' have.
    return true;
  };
  const std::vector<DeviceEntry> heard = announced_devices(options, options.limits.start_s, everything_heard);
  CellCheck check;
  // Nothing announced within the start limit: no slave of this protocol is there (one that does not
  // announce its devices cannot run a program, devices.md), and asking each actuator would only
  // wait the start limit again.
  if (heard.empty()) {
    check.nothing_answers = true;
    return check;
  }
  check.simulated = std::any_of(heard.begin(), heard.end(), [](const DeviceEntry& d) {
    return d.kind == DeviceEntry::Kind::simulated_cell;
  });
  if (check.simulated) cell.start(seed);
  std::vector<std::string> missing;
  for (const Actuator& a : task.actuators()) {
    const ActuatorReply reply = cell.command(ActuatorRequest::report_pose(a.address()));
    if (reply.code == device_success) continue;
    if (!device_code::is_bus_fault(reply.code)) {
      missing.push_back(fmt::format("actuator `{}` (address {}) answers {} ({})", a.name(), a.address(),
                                    reply.code, describe_device_code(reply.code)));
    } else {
      missing.push_back(fmt::format("actuator `{}` (address {}) does not answer", a.name(), a.address()));
    }
  }
  for (const Sensor& s : task.sensors()) {
    if (!announced(heard, DeviceEntry::Kind::sensor, s.address(), s.activation()))
      missing.push_back(fmt::format("sensor `{}` (address {}, activation {}) is not announced", s.name(),
                                    s.address(), s.activation()));
  }
  for (std::size_t i = 0; i < missing.size(); ++i) check.missing += (i == 0 ? "" : "; ") + missing[i];
  return check;
}

}  // namespace slp
