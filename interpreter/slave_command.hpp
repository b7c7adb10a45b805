#pragma once
// `slp slave` (docs/devices.md): the simulated cell of the definition files, served over the bus
// as a process of its own until a signal ends it.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "bus/bus_options.hpp"
#include "bus/slave.hpp"
#include "interpreter/definition_files.hpp"

namespace CLI {
class App;
}

namespace slp {

struct SlaveOptions {
  DefinitionPaths definitions;  // --task, --states, --positions
  BusOptions bus;               // --domain, --partition, --network, --lease, --security
  // --exit-after N (for tests): after answering N requests the process ends at once, as a killed
  // slave does, without leaving the bus in order. 0: serve until a signal.
  std::uint64_t exit_after = 0;
  // --freeze-after N (for tests): after answering N requests the process stops itself (SIGSTOP),
  // as a hung controller does: it shows no sign of life until continued (SIGCONT).
  std::uint64_t freeze_after = 0;
  // --delay-after, --reply-error-code, --wrong-count, --malformed (for tests): faults made on
  // purpose (bus/slave.hpp, InjectedFault).
  std::vector<InjectedFault> faults;
  // --stream SENSOR HZ: sensors streamed by name; --stream-lag S stamps their samples S seconds
  // late (for tests).
  std::vector<std::pair<std::string, double>> streams;
  double stream_lag_s = 0.0;
};

// The options of `slp slave` beyond the definitions and the bus, as written (checked by
// read_slave_arguments).
struct SlaveArguments {
  std::string exit_after, freeze_after, lease, stream_lag;
  std::vector<std::string> delay_after, reply_error_code, wrong_count, malformed, stream;
};

void add_slave_options(CLI::App& command, SlaveArguments& arguments);
// The arguments into `options`, or false with the usage error in `error`.
bool read_slave_arguments(const SlaveArguments& arguments, SlaveOptions& options, std::string& error);

// 0 after a signal ended it; 1 definitions with errors or a bus that cannot be joined; 2 no or
// unreadable definition files. Says on `err` where it serves once it does.
int run_slave(const SlaveOptions& options, std::ostream& err);

}  // namespace slp
