#pragma once
// Starting a run's cell on the bus (docs/devices.md, "Before the first motion"): the evaluator's
// part of `--devices dds`; reading the options is the front end's (interpreter/bus_arguments.hpp).

#include <cstdint>

#include "bus/bus_options.hpp"
#include "bus/dds_cell.hpp"
#include "runtime/installed_task.hpp"

namespace slp {

// Before the first motion of a run on the bus (docs/devices.md, "Before the first motion"): every
// device of `task` answers (bus/cell_check.hpp), each streamed sensor's own maximum age names a
// sensor of the task; a simulated cell is started with `seed`. True for a simulated cell,
// false for a real one (no side channel). Throws std::runtime_error with the message otherwise.
bool start_bus_cell(DdsCell& cell, const BusOptions& bus, const InstalledTask& task, std::uint64_t seed);

}  // namespace slp
