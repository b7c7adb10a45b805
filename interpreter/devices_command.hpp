#pragma once
// `slp devices` (docs/devices.md, "What answers on the bus"): the devices the slaves of a domain
// and partition announce, each actuator and simulated cell asked once whether it answers.

#include <iosfwd>

#include "bus/bus_options.hpp"

namespace slp {

// 0 when something answers, 1 when nothing does (or the bus cannot be joined), with the listing
// on `out` and what went wrong on `err`. Each simulated cell's hold is shown under the listing
// (docs/devices.md, "One run at a time"); with `break_hold`, broken, and said so.
int run_devices(const BusOptions& bus, std::ostream& out, std::ostream& err, bool break_hold = false);

}  // namespace slp
