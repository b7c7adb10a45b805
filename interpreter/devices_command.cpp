#include "interpreter/devices_command.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <exception>
#include <ostream>
#include <string>
#include <vector>

#include "bus/dds_cell.hpp"
#include "bus/device_list.hpp"
#include "grammar/diagnostic.hpp"

namespace slp {

namespace {

std::string kind_name(DeviceEntry::Kind kind) {
  switch (kind) {
    case DeviceEntry::Kind::sensor:
      return "sensor";
    case DeviceEntry::Kind::actuator:
      return "actuator";
    case DeviceEntry::Kind::simulated_cell:
      return "simulated cell";
    case DeviceEntry::Kind::input:
      return "input";
    case DeviceEntry::Kind::output:
      return "output";
    case DeviceEntry::Kind::hold:
      return "hold";
  }
  return "device";
}

std::string address_of(const DeviceEntry& device) {
  if (device.kind == DeviceEntry::Kind::simulated_cell || device.kind == DeviceEntry::Kind::hold) return "-";
  if (device.kind == DeviceEntry::Kind::actuator) return std::to_string(device.address);
  return fmt::format("{}/{}", device.address, device.activation);  // a sensor's activation, an I/O line's bit
}

std::string reply_words(const ActuatorReply& reply) {
  if (reply.code == device_code::no_reply) return "no reply";
  if (reply.code != device_success)
    return fmt::format("answers {} ({})", reply.code, describe_device_code(reply.code));
  return "answers";
}

// Asks the device once, in a way that changes nothing a run could see: an actuator reports its
// pose (7), an input or output its level (15), a simulated cell who holds it. A sensor is not read
// (a reading is a measurement, and on a simulated cell it draws from the run's random numbers).
std::string ask(DdsCell& bus, const DeviceEntry& device) {
  switch (device.kind) {
    case DeviceEntry::Kind::actuator:
      return reply_words(bus.command(ActuatorRequest::report_pose(device.address)));
    case DeviceEntry::Kind::input:
    case DeviceEntry::Kind::output:
      return reply_words(bus.command(ActuatorRequest::read_level(device.address, device.activation)));
    case DeviceEntry::Kind::simulated_cell:
    case DeviceEntry::Kind::hold:
      try {
        bus.hold(device.kind == DeviceEntry::Kind::hold ? device.slave : std::string());
        return "answers";
      } catch (const std::exception&) {
        return "no reply";
      }
    case DeviceEntry::Kind::sensor:
      break;
  }
  return "announced";
}

}  // namespace

namespace {

std::string hold_line(const DdsCell::Hold& hold) {
  return fmt::format(
      "{}, for {:.1f} s{}", printable(hold.holder), hold.seconds,
      hold.alive ? "" : " (stale: its liveliness is lost; the next run's start takes it over)");
}

// The simulated cell's hold, under the listing; broken when asked. False when the slave did not
// answer.
// A real cell's slave's hold (a hold entry) the same way: "devices of vm pid 4122: not held".
bool tell_hold(DdsCell& cell, const DeviceEntry& device, bool break_hold, std::ostream& out) {
  const bool real = device.kind == DeviceEntry::Kind::hold;
  const std::string what =
      fmt::format("{} of {}", real ? "devices" : "simulated cell", printable(device.slave));
  const std::string slave = real ? device.slave : std::string();
  try {
    if (!break_hold) {
      const DdsCell::Hold hold = cell.hold(slave);
      if (hold.held)
        out << fmt::format("{}: held by {}\n", what, hold_line(hold));
      else
        out << fmt::format("{}: not held\n", what);
      return true;
    }
    const DdsCell::Hold broken = cell.break_hold(slave);
    if (broken.held)
      out << fmt::format("{}: broke the hold of {}\n", what, hold_line(broken));
    else
      out << fmt::format("{}: not held, nothing to break\n", what);
    return true;
  } catch (const std::exception& e) {
    out << fmt::format("{}: {}\n", what, printable(e.what()));
    return false;
  }
}

}  // namespace

int run_devices(const BusOptions& bus, std::ostream& out, std::ostream& err, bool break_hold) {
  const double listen_s = bus.limits.command_s;
  std::vector<DeviceEntry> devices;
  try {
    devices = announced_devices(bus, listen_s);
  } catch (const std::exception& e) {
    err << fmt::format("slp devices: {}\n", printable(e.what()));
    return 1;
  }
  const std::string where = fmt::format("domain {}, partition `{}`{}", bus.domain, bus.partition,
                                        bus.loopback ? " (loopback)" : "");
  if (devices.empty()) {
    err << fmt::format("slp devices: nothing answers on {} within {} s\n", where, listen_s);
    return 1;
  }
  out << fmt::format("devices on {}, heard within {} s:\n", where, listen_s);
  // What a slave announced is its sender's text (docs/devices.md, "What the bus guarantees"): each
  // control character escaped, so that a name cannot forge a row or retitle the terminal.
  for (DeviceEntry& device : devices) {
    device.name = printable(device.name);
    device.slave = printable(device.slave);
  }
  std::size_t name_width = 4;
  for (const DeviceEntry& device : devices) name_width = std::max(name_width, device.name.size());
  out << fmt::format("{:<15} {:<8} {:<{}} {:<10} {}\n", "kind", "address", "name", name_width, "reply",
                     "served by");
  try {
    DdsCell cell(bus);
    for (const DeviceEntry& device : devices) {
      out << fmt::format("{:<15} {:<8} {:<{}} {:<10} {}\n", kind_name(device.kind), address_of(device),
                         device.name, name_width, ask(cell, device), device.slave);
    }
    bool held_told = true;
    for (const DeviceEntry& device : devices) {
      if (device.kind == DeviceEntry::Kind::simulated_cell || device.kind == DeviceEntry::Kind::hold)
        held_told &= tell_hold(cell, device, break_hold, out);
    }
    if (break_hold && !held_told) return 1;
  } catch (const std::exception& e) {
    err << fmt::format("slp devices: {}\n", printable(e.what()));
    return 1;
  }
  return 0;
}

}  // namespace slp
