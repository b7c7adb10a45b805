#pragma once
// Where a cell is on the bus and how long its slaves may take to answer (docs/devices.md).
// The bus library is the only one that links DDS; its headers name nothing of it.

#include <cstdint>
#include <string>
#include <vector>

namespace slp {

// Time limits per command class (devices.md, "Faults"): how long a request waits for its reply
// before it is a device fault. Seconds of wall-clock time.
struct TimeLimits {
  double reading_s = 2.0;  // a sensor reading
  double command_s = 2.0;  // an actuator command that does not move, and the simulator's side channel
  double motion_s = 10.0;  // commands 3, 5, 9 and 10
  // The first contact with the cell when a run starts (devices.md, "Before the first motion"): how
  // long the announcements and each pair's first discovery may take. Discovery on a loaded machine
  // or a plant network takes longer than a command of a cell that answers, so it has a limit of its
  // own; a cell that answers is found within milliseconds and the wait ends then.
  double start_s = 10.0;
  // After a request got no reply, the slave is taken as lost: requests wait this long until one is
  // answered again, so that halting every actuator after the fault does not take a full limit each.
  double lost_s = 0.2;
  // A streamed sensor's latest sample older than this is refused (devices.md, "Streamed sensors").
  double max_age_s = 0.1;
  // A streamed sample stamped further than this ahead of the run's clock is refused on arrival,
  // and counted (devices.md, "Streamed sensors"): the slave's clock may lead by this much.
  double clock_tolerance_s = 0.05;
  // A motion's limit grows with its distance (devices.md, "Time limits"): motion_s + distance /
  // (speed_floor × the actuator's set speed / 100), the distance the larger of the translation in
  // mm and the rotation in degrees. 0: no floor, every motion's limit is motion_s.
  double speed_floor = 0.0;
  // A streamed sensor's own maximum age (a devices file's `MAXIMUM AGE OF sensor S`), by its name
  // and where it was set ("file:line:col", and the file's line with a caret under the name, for
  // the error); found in the installed task when a run starts.
  struct SensorAge {
    std::string sensor;
    double seconds = 0.0;
    std::string where;
    std::string source_line_and_caret;  // "MAXIMUM AGE OF forse 60\n               ^~~~~\n"
  };
  std::vector<SensorAge> sensor_max_ages;
};

struct BusOptions {
  std::uint32_t domain = 0;        // a plant is a DDS domain (0–232)
  std::string partition = "cell";  // a cell is a DDS partition
  // true: Cyclone DDS bound to 127.0.0.1 with multicast off (loopback_configuration()), nothing
  // leaves the machine. false: Cyclone's own configuration, from $CYCLONEDDS_URI or its defaults.
  bool loopback = true;
  // The lease of automatic liveliness every writer offers: a slave that shows no sign of life for
  // this long is lost (a fault at once, without waiting for a time limit). Shorter than the limits.
  double lease_s = 1.0;
  // DDS Security: a folder made by tools/make-secure-cell for this participant (its identity
  // certificate and key, the CA, signed governance and permissions). Empty: no security.
  std::string security;
  TimeLimits limits;
};

// The Cyclone DDS configuration of a loopback-only bus (devices.md, "What must hold").
std::string loopback_configuration();

}  // namespace slp
