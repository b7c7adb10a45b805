#pragma once
// `slp slave` (docs/devices.md): the simulated cell of the definition files, served over the bus
// as a process of its own until a signal ends it.

#include <cstdint>
#include <iosfwd>

#include "bus/bus_options.hpp"
#include "interpreter/definition_files.hpp"

namespace slp {

struct SlaveOptions {
  DefinitionPaths definitions;  // --task, --states, --positions
  BusOptions bus;               // --domain, --partition, --network
  // --exit-after N (for tests): after answering N requests the process ends at once, as a killed
  // slave does, without leaving the bus in order. 0: serve until a signal.
  std::uint64_t exit_after = 0;
};

// 0 after a signal ended it; 1 definitions with errors or a bus that cannot be joined; 2 no or
// unreadable definition files. Says on `err` where it serves once it does.
int run_slave(const SlaveOptions& options, std::ostream& err);

}  // namespace slp
