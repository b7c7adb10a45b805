#pragma once
// `--devices dds` (docs/devices.md): the cell on the bus as the interpreter's remote cell
// (language/remote_cell.hpp). Reading the options is bus_arguments.hpp's.

#include <cstdint>

#include "bus/bus_options.hpp"
#include "bus/dds_cell.hpp"
#include "language/remote_cell.hpp"
#include "runtime/installed_task.hpp"

namespace slp {

// Before the first motion of a run on the bus (docs/devices.md, "Before the first motion"): every
// device of `task` answers (bus/cell_check.hpp), each streamed sensor's own maximum age names a
// sensor of the task; a simulated cell is started with `seed`. True for a simulated cell,
// false for a real one (no side channel). Throws std::runtime_error with the message otherwise.
bool start_bus_cell(DdsCell& cell, const BusOptions& bus, const InstalledTask& task, std::uint64_t seed);

// The cell on the bus `bus` names, reached by a DdsCell and started by start_bus_cell.
RemoteCell bus_remote_cell(const BusOptions& bus);

}  // namespace slp
