#pragma once
// What answers on the bus (docs/devices.md, "What answers on the bus"): a slave announces its
// devices on `rt/slp/devices` while it lives; `slp devices` listens for the announcements of a
// domain and partition. Plain C++ like the rest of the bus library's headers.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bus/bus_options.hpp"
#include "runtime/installed_task.hpp"

namespace slp {

struct DeviceEntry {
  // An input or output is one line (bit) of an I/O module, or of an actuator's slave for the I/O
  // on its tool (docs/devices.md, "Digital I/O").
  // hold: a real cell's slave that keeps a hold of its devices (`slp slave --no-simulation`), as a
  // simulated cell's slave does of its cell (docs/devices.md, "One run at a time").
  enum class Kind { sensor = 1, actuator = 2, simulated_cell = 3, input = 4, output = 5, hold = 6 };
  Kind kind = Kind::actuator;
  int address = -1;     // 0–255; -1 for a simulated cell or a hold
  int activation = -1;  // a sensor's activation, an input's or output's bit; -1 otherwise
  std::string name;     // as defined, an I/O line as `valve of gripper` (at most 64 characters are carried)
  std::string slave;    // who serves it (host and process id; at most 128 characters)
};

// Whether `kind` is one this version knows (an announcement of another is left out).
bool known_device_kind(int kind);
// Whether two announcements are of one device: kind, address and (a sensor's, an I/O line's)
// activation or bit; every simulated cell is one.
bool same_device(const DeviceEntry& a, const DeviceEntry& b);

// A device of an installed task as its slave announces it, and in the words of the check's messages:
// "actuator `puma` (address 80)", "sensor `force` (address 83, activation 20)", "input `present` of
// `partswitch` (address 86, bit 0)".
struct TaskDevice {
  DeviceEntry entry;
  std::string words;
};

// The devices of `task` a slave serves and announces, as served by `slave`: its actuators, its
// sensors but the compounds (read from their parts' on the run's side), then its I/O lines; only
// those whose name (an I/O line: its device's) `served` is true of, when given (`slp slave
// --serve`). The one list of what a task's slaves announce, the slave's and the check's.
std::vector<TaskDevice> task_devices(const InstalledTask& task, const std::string& slave = "",
                                     const std::function<bool(const std::string& name)>& served = nullptr);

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
// whole time: discovery gives no sign that everyone has been heard): the simulated cells, the
// sensors and actuators by address and activation, then the I/O lines by address and bit. Throws
// std::runtime_error when DDS refuses.
std::vector<DeviceEntry> announced_devices(const BusOptions& options, double seconds);
// The same, listening only until `enough` is true of the devices heard so far (asked every 20 ms),
// at most `seconds`.
std::vector<DeviceEntry> announced_devices(
    const BusOptions& options, double seconds,
    const std::function<bool(const std::vector<DeviceEntry>&)>& enough);

}  // namespace slp
