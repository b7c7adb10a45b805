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
      if (s.is_compound()) continue;  // no slave: read from its parts'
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
  // Two slaves serving one device (issue 23, item 4): a run would use whichever answered first, and
  // its commands would move two cells. A fault before anything is asked of either.
  std::vector<std::string> twice;
  const auto served_by = [&](DeviceEntry::Kind kind, int address, int activation, const std::string& what) {
    std::vector<std::string> slaves;
    for (const DeviceEntry& d : heard) {
      if (d.kind == kind &&
          (kind == DeviceEntry::Kind::simulated_cell ||
           (d.address == address && (kind != DeviceEntry::Kind::sensor || d.activation == activation))))
        slaves.push_back(d.slave);
    }
    std::sort(slaves.begin(), slaves.end());
    slaves.erase(std::unique(slaves.begin(), slaves.end()), slaves.end());
    if (slaves.size() < 2) return;
    std::string who;
    for (std::size_t i = 0; i < slaves.size(); ++i)
      who += (i == 0 ? "" : i + 1 == slaves.size() ? " and " : ", ") + slaves[i];
    twice.push_back(fmt::format("{} by {}", what, who));
  };
  served_by(DeviceEntry::Kind::simulated_cell, -1, -1, "the simulated cell");
  for (const Actuator& a : task.actuators())
    served_by(DeviceEntry::Kind::actuator, a.address(), -1,
              fmt::format("actuator `{}` (address {})", a.name(), a.address()));
  for (const Sensor& s : task.sensors())
    served_by(DeviceEntry::Kind::sensor, s.address(), s.activation(),
              fmt::format("sensor `{}` (address {}, activation {})", s.name(), s.address(), s.activation()));
  if (!twice.empty()) {
    for (std::size_t i = 0; i < twice.size(); ++i) check.duplicates += (i == 0 ? "" : "; ") + twice[i];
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
    if (s.is_compound()) continue;
    if (!announced(heard, DeviceEntry::Kind::sensor, s.address(), s.activation()))
      missing.push_back(fmt::format("sensor `{}` (address {}, activation {}) is not announced", s.name(),
                                    s.address(), s.activation()));
  }
  for (std::size_t i = 0; i < missing.size(); ++i) check.missing += (i == 0 ? "" : "; ") + missing[i];
  return check;
}

}  // namespace slp
