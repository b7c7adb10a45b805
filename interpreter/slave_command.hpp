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
#include "language/definition_files.hpp"

namespace CLI {
class App;
}

namespace slp {

struct SlaveOptions {
  DefinitionPaths definitions;  // --task, --states, --positions
  BusOptions bus;               // --domain, --partition, --network, --lease, --security
  // --exit-at, --freeze-at, --delay-at, --reply-error-code, --wrong-count, --malformed (for tests):
  // faults made on purpose (bus/slave.hpp, InjectedFault), each at a moment as written
  // (`DEVICE[/CODE]:N[@CYCLE]`, checked for its form; its device is found in the task by run_slave).
  struct Fault {
    std::string moment;
    InjectedFault fault;  // its moment's nth, command and cycle read, its device not yet
  };
  std::vector<Fault> faults;
  // --stream SENSOR HZ: sensors streamed by name; --stream-lag S stamps their samples S seconds
  // late (for tests).
  std::vector<std::pair<std::string, double>> streams;
  double stream_lag_s = 0.0;
  // --no-simulation (for tests): the device topics only, as a real cell's slaves serve.
  bool no_simulation = false;
  // --serve NAME,...: only these devices of the task are announced and answered (a cell split
  // across slaves); empty: every device.
  std::vector<std::string> serve;
};

// The options of `slp slave` beyond the definitions and the bus, as written (checked by
// read_slave_arguments).
struct SlaveArguments {
  std::string lease, stream_lag;
  bool no_simulation = false;
  std::vector<std::string> serve;
  std::vector<std::string> exit_at, freeze_at, delay_at, reply_error_code, wrong_count, malformed, stream;
};

void add_slave_options(CLI::App& command, SlaveArguments& arguments);
// The arguments into `options`, or false with the usage error in `error`.
bool read_slave_arguments(const SlaveArguments& arguments, SlaveOptions& options, std::string& error);

// 0 after a signal ended it; 1 definitions with errors or a bus that cannot be joined; 2 no or
// unreadable definition files. Says on `err` where it serves once it does.
int run_slave(const SlaveOptions& options, std::ostream& err);

}  // namespace slp
