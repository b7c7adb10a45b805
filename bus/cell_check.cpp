#include "bus/cell_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <vector>

#include "bus/device_list.hpp"

namespace slp {

namespace {

bool announced(const std::vector<DeviceEntry>& heard, const DeviceEntry& device) {
  return std::any_of(heard.begin(), heard.end(),
                     [&](const DeviceEntry& d) { return same_device(d, device); });
}

// The slaves that announce `device`, each once, in words ("host pid 1 and host pid 2"); empty when
// fewer than two do.
std::string served_twice(const std::vector<DeviceEntry>& heard, const DeviceEntry& device) {
  std::vector<std::string> slaves;
  for (const DeviceEntry& d : heard) {
    if (same_device(d, device)) slaves.push_back(d.slave);
  }
  std::sort(slaves.begin(), slaves.end());
  slaves.erase(std::unique(slaves.begin(), slaves.end()), slaves.end());
  if (slaves.size() < 2) return {};
  std::string who;
  for (std::size_t i = 0; i < slaves.size(); ++i)
    who += (i == 0 ? "" : i + 1 == slaves.size() ? " and " : ", ") + slaves[i];
  return who;
}

std::string joined(const std::vector<std::string>& parts) {
  std::string all;
  for (std::size_t i = 0; i < parts.size(); ++i) all += (i == 0 ? "" : "; ") + parts[i];
  return all;
}

}  // namespace

CellCheck check_cell(DdsCell& cell, const BusOptions& options, const InstalledTask& task,
                     std::uint64_t seed) {
  // What the task's slaves announce (bus/device_list.hpp): its actuators, sensors and I/O lines.
  const std::vector<TaskDevice> devices = task_devices(task);
  const auto everything_heard = [&](const std::vector<DeviceEntry>& heard) {
    if (heard.empty()) return false;  // a task of no devices still needs its cell: a slave heard
    // `slp slave` announces its simulated cell before its devices, with one writer: a simulated
    // cell's announcement has come when its devices' have.
    return std::all_of(devices.begin(), devices.end(),
                       [&](const TaskDevice& d) { return announced(heard, d.entry); });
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
  // its commands would move two cells (an output: set by both). A fault before anything is asked of
  // either.
  std::vector<std::string> twice;
  const DeviceEntry simulated_cell{DeviceEntry::Kind::simulated_cell, -1, -1, "", ""};
  if (const std::string who = served_twice(heard, simulated_cell); !who.empty())
    twice.push_back(fmt::format("the simulated cell by {}", who));
  for (const TaskDevice& d : devices) {
    if (const std::string who = served_twice(heard, d.entry); !who.empty())
      twice.push_back(fmt::format("{} by {}", d.words, who));
  }
  if (!twice.empty()) {
    check.duplicates = joined(twice);
    return check;
  }
  check.simulated = announced(heard, simulated_cell);
  // The first contact of each pair the run begins with (docs/devices.md, "Discovery"): a discovery
  // lost under load is not repeated, so a stalled one is given half the start limit and then the
  // bus is joined afresh. A real cell's sensors are not waited for: a streamed sensor's slave need
  // have no reader of requests.
  const bool sensors = std::any_of(task.sensors().begin(), task.sensors().end(),
                                   [](const Sensor& s) { return !s.is_compound(); });
  const DdsCell::Discovery discovery = cell.discover(options.limits.start_s, !task.actuators().empty(),
                                                     check.simulated && sensors, check.simulated);
  check.rejoined = discovery.rejoined;
  check.stalled_s = options.limits.start_s / 2;
  if (!discovery.undiscovered.empty()) {
    for (std::size_t i = 0; i < discovery.undiscovered.size(); ++i)
      check.undiscovered += (i == 0                                   ? ""
                             : i + 1 == discovery.undiscovered.size() ? " and "
                                                                      : ", ") +
                            discovery.undiscovered[i];
    return check;
  }
  if (check.simulated) cell.start(seed);
  // A real cell's slaves keep a hold as a simulated cell's does (docs/devices.md, "One run at a
  // time"): each that announces one is held for this run, or refuses it, naming its holder.
  std::vector<std::string> holding;
  for (const DeviceEntry& d : heard) {
    if (d.kind == DeviceEntry::Kind::hold &&
        std::find(holding.begin(), holding.end(), d.slave) == holding.end())
      holding.push_back(d.slave);
  }
  for (const std::string& slave : holding) cell.take_hold(slave);
  // An actuator is asked for its pose; a sensor or an I/O line answers when its slave announces it.
  std::vector<std::string> missing;
  for (const TaskDevice& d : devices) {
    if (d.entry.kind != DeviceEntry::Kind::actuator) continue;
    const ActuatorReply reply = cell.command(ActuatorRequest::report_pose(d.entry.address));
    if (reply.code == device_success) continue;
    if (!device_code::is_bus_fault(reply.code)) {
      missing.push_back(
          fmt::format("{} answers {} ({})", d.words, reply.code, describe_device_code(reply.code)));
    } else {
      missing.push_back(fmt::format("{} does not answer", d.words));
    }
  }
  for (const TaskDevice& d : devices) {
    if (d.entry.kind != DeviceEntry::Kind::actuator && !announced(heard, d.entry))
      missing.push_back(fmt::format("{} is not announced", d.words));
  }
  check.missing = joined(missing);
  return check;
}

}  // namespace slp
