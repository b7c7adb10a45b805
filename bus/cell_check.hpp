#pragma once
// Before the first motion (docs/devices.md, "Before the first motion"): does every device of the
// installed task (its I/O lines too) answer on the bus, and is the cell a simulated one (`slp
// slave`) or a real one?

#include <cstdint>
#include <string>

#include "bus/bus_options.hpp"
#include "bus/dds_cell.hpp"
#include "runtime/installed_task.hpp"

namespace slp {

struct CellCheck {
  // The slaves announced a simulated cell: the simulator's side channel is there (SIMULATE, the
  // truth). False for a real cell, whose slaves serve the device topics only.
  bool simulated = false;
  // Empty when every device answered; else what is missing, in words: "actuator `table` (address
  // 82) answers 1 (no such device); sensor `force` (address 83, activation 20) is not announced;
  // input `present` of `partswitch` (address 86, bit 0) is not announced".
  std::string missing;
  bool nothing_answers = false;  // nothing announced within the start limit
  // Empty when each device of the task (and the simulated cell) is announced by one slave; else
  // each served twice, in words: "actuator `puma` (address 80) by host pid 1 and host pid 2".
  std::string duplicates;
  // The first contact stalled and the run joined the bus afresh (DdsCell::discover), after `stalled_s`.
  bool rejoined = false;
  double stalled_s = 0.0;
  // Empty when the pairs the run begins with were discovered; else which were not, in words, after
  // joining afresh: nothing was asked of the cell.
  std::string undiscovered;
};

// Listens for the announcements of `rt/slp/devices` until every device `task_devices` gives of
// `task` (its sensors, actuators and I/O lines) is heard, at most the start limit
// (TimeLimits::start_s); nothing heard is `nothing_answers`; a device of the task (or a simulated
// cell) announced by two slaves is `duplicates`, and then nothing is asked of the cell; else starts
// a simulated cell, when one is announced, with `seed` (DdsCell::start); then asks each actuator
// for its pose (command 7, which moves nothing), so that the pose a motion's limit measures from is
// the started cell's. A sensor or an I/O line answers when its slave announces it (a reading would
// be a measurement, and on a simulated cell would draw from the run's random numbers). Throws
// std::runtime_error when DDS refuses or a simulated cell announced does not answer its start.
CellCheck check_cell(DdsCell& cell, const BusOptions& options, const InstalledTask& task, std::uint64_t seed);

}  // namespace slp
