#include "interpreter/slave_command.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <ostream>
#include <string>
#include <vector>

#include "bus/device_list.hpp"
#include "bus/slave.hpp"
#include "interpreter/cell_builder.hpp"
#include "interpreter/diagnostic_output.hpp"
#include "interpreter/signal_stop.hpp"

namespace slp {

int run_slave(const SlaveOptions& options, std::ostream& err) {
  const DefinitionPaths& paths = options.definitions;
  if (!paths.task) {
    err << "slp slave: give the cell's definitions with --task (and --states, --positions)\n";
    return 2;
  }
  SourceMap sources;
  DefinitionLoad load = load_definition_files(Program{}, {}, paths, sources);
  CellDefinitions cell;
  if (!has_errors(load.diagnostics)) cell = build_cell(load.records, load.diagnostics);
  print_diagnostics(load.diagnostics, sources, err);
  if (load.unreadable_file) return 2;
  if (has_errors(load.diagnostics)) return 1;
  const InstalledTask task = *cell.task;
  const StateTable states = cell.states ? *cell.states : StateTable{};
  const SignalStop signals;
  try {
    Slave slave(options.bus,
                [&](std::uint64_t seed) { return std::make_unique<SimulatedCell>(task, states, seed); });
    // What it serves, for `slp devices` (docs/devices.md, "What answers on the bus").
    std::vector<DeviceEntry> devices;
    const std::string me = this_slave();
    devices.push_back({DeviceEntry::Kind::simulated_cell, -1, -1, *paths.task, me});
    for (const Actuator& a : task.actuators())
      devices.push_back({DeviceEntry::Kind::actuator, a.address(), -1, a.name(), me});
    for (const Sensor& sensor : task.sensors())
      devices.push_back(
          {DeviceEntry::Kind::sensor, sensor.address(), sensor.activation(), sensor.name(), me});
    const DeviceAnnouncer announcer(options.bus, devices);
    err << fmt::format("slp slave: serving the simulated cell of {} on domain {}, partition `{}`{}\n",
                       *paths.task, options.bus.domain, options.bus.partition,
                       options.bus.loopback ? " (loopback)" : "");
    err.flush();
    const auto killed = [&] {
      return options.exit_after > 0 && slave.requests_answered() >= options.exit_after;
    };
    slave.serve([&] { return signals.requested() != 0 || killed(); });
    if (killed()) {
      err << fmt::format("slp slave: ending abruptly after {} requests (--exit-after)\n",
                         slave.requests_answered());
      err.flush();
      std::_Exit(137);
    }
  } catch (const std::exception& e) {
    err << fmt::format("slp slave: {}\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace slp
