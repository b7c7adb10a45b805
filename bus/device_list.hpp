#pragma once
// What answers on the bus (docs/devices.md, "What answers on the bus"): a slave announces its
// devices on `rt/slp/devices` while it lives; `slp devices` listens for the announcements of a
// domain and partition. Plain C++ like the rest of the bus library's headers.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bus/bus_options.hpp"

namespace slp {

struct DeviceEntry {
  enum class Kind { sensor = 1, actuator = 2, simulated_cell = 3 };
  Kind kind = Kind::actuator;
  int address = -1;     // 0–255; -1 for a simulated cell
  int activation = -1;  // sensors only
  std::string name;     // as defined (at most 64 characters are carried)
  std::string slave;    // who serves it (host and process id; at most 128 characters)
};

// A slave's announcement: written when made, withdrawn when it goes (or its process dies: the
// bus sees its writer's liveliness end).
class DeviceAnnouncer {
 public:
  // Joins the bus (throws std::runtime_error when DDS refuses).
  DeviceAnnouncer(const BusOptions& options, const std::vector<DeviceEntry>& devices);
  ~DeviceAnnouncer();
  DeviceAnnouncer(const DeviceAnnouncer&) = delete;
  DeviceAnnouncer& operator=(const DeviceAnnouncer&) = delete;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// This process as DeviceEntry::slave names it: "host pid 1234".
std::string this_slave();

// The devices announced on the bus by slaves still alive, heard within `seconds` (listening the
// whole time: discovery gives no sign that everyone has been heard), by kind, address and
// activation. Throws std::runtime_error when DDS refuses.
std::vector<DeviceEntry> announced_devices(const BusOptions& options, double seconds);
// The same, listening only until `enough` is true of the devices heard so far (asked every 20 ms),
// at most `seconds`.
std::vector<DeviceEntry> announced_devices(
    const BusOptions& options, double seconds,
    const std::function<bool(const std::vector<DeviceEntry>&)>& enough);

}  // namespace slp
