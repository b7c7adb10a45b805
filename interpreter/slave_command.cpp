#include "interpreter/slave_command.hpp"

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <charconv>
#include <csignal>
#include <cstdlib>
#include <limits>
#include <optional>
#include <ostream>
#include <string>
#include <tuple>
#include <vector>

#include "bus/device_list.hpp"
#include "bus/slave.hpp"
#include "interpreter/cell_builder.hpp"
#include "interpreter/diagnostic_output.hpp"
#include "interpreter/signal_stop.hpp"

namespace slp {
namespace {

std::optional<std::uint64_t> whole(const std::string& text) {
  std::uint64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [stop, failed] = std::from_chars(text.data(), end, value);
  if (text.empty() || failed != std::errc() || stop != end) return std::nullopt;
  return value;
}

std::optional<double> seconds(const std::string& text, double low, double high) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [stop, failed] = std::from_chars(text.data(), end, value);
  if (text.empty() || failed != std::errc() || stop != end || !(value >= low && value <= high))
    return std::nullopt;
  return value;
}

// `--option N X`: the count of requests after which the fault is made, and its argument.
bool read_fault(const std::vector<std::string>& words, const char* option, const char* takes,
                InjectedFault::Kind kind, std::vector<InjectedFault>& faults, std::string& error) {
  if (words.empty()) return true;
  const auto after = whole(words[0]);
  if (words.size() != 2 || !after) {
    error = fmt::format("{} takes a number of requests and {}", option, takes);
    return false;
  }
  InjectedFault fault;
  fault.kind = kind;
  fault.after = *after;
  const std::string& value = words[1];
  switch (kind) {
    case InjectedFault::Kind::delay:
      if (const auto s = seconds(value, 0.0, 3600.0)) {
        fault.seconds = *s;
        break;
      }
      error = fmt::format("{} takes {}, not `{}`", option, takes, value);
      return false;
    case InjectedFault::Kind::error_code:
    case InjectedFault::Kind::wrong_count: {
      const auto n = whole(value);
      if (!n || *n > 255) {
        error = fmt::format("{} takes {}, not `{}`", option, takes, value);
        return false;
      }
      fault.number = static_cast<int>(*n);
      break;
    }
    default:
      if (value == "nan") {
        fault.kind = InjectedFault::Kind::not_finite;
      } else if (value == "code") {
        fault.kind = InjectedFault::Kind::bad_code;
      } else if (value == "seq") {
        fault.kind = InjectedFault::Kind::wrong_seq;
      } else {
        error = fmt::format("{} takes {}, not `{}`", option, takes, value);
        return false;
      }
      break;
  }
  faults.push_back(fault);
  return true;
}

}  // namespace

void add_slave_options(CLI::App& command, SlaveArguments& a) {
  command.add_option("--lease", a.lease,
                     "Seconds without a sign of life after which a run takes this slave as lost (default 1)");
  command.add_option("--stream", a.stream, "SENSOR HZ: publish SENSOR's readings HZ times a second")
      ->expected(2)
      ->take_all();
  command.add_option("--exit-after", a.exit_after,
                     "For tests: end abruptly, as if killed, after answering N requests");
  command.add_option("--freeze-after", a.freeze_after,
                     "For tests: stop (SIGSTOP), as if hung, after answering N requests");
  command
      .add_option("--delay-after", a.delay_after,
                  "For tests: N S: the first reply after N requests S seconds late")
      ->expected(2);
  command
      .add_option("--reply-error-code", a.reply_error_code,
                  "For tests: N CODE: the first reply after N requests carries CODE")
      ->expected(2);
  command
      .add_option("--wrong-count", a.wrong_count,
                  "For tests: N COUNT: the first reading after N requests carries COUNT values")
      ->expected(2);
  command
      .add_option("--malformed", a.malformed,
                  "For tests: N nan|code|seq: the first reply after N requests malformed so")
      ->expected(2);
  command.add_option("--stream-lag", a.stream_lag, "For tests: stamp streamed samples S seconds late");
}

bool read_slave_arguments(const SlaveArguments& a, SlaveOptions& options, std::string& error) {
  for (const auto& [text, option, value] :
       {std::tuple{&a.exit_after, "--exit-after", &options.exit_after},
        std::tuple{&a.freeze_after, "--freeze-after", &options.freeze_after}}) {
    if (text->empty()) continue;
    const auto n = whole(*text);
    if (!n || *n == 0) {
      error = fmt::format("{} takes a whole number of at least 1, not `{}`", option, *text);
      return false;
    }
    *value = *n;
  }
  if (!a.lease.empty()) {
    const auto s = seconds(a.lease, 0.01, 3600.0);
    if (!s) {
      error = fmt::format("--lease takes seconds from 0.01 to 3600, not `{}`", a.lease);
      return false;
    }
    options.bus.lease_s = *s;
  }
  if (!a.stream_lag.empty()) {
    const auto s = seconds(a.stream_lag, 0.0, 3600.0);
    if (!s) {
      error = fmt::format("--stream-lag takes seconds from 0 to 3600, not `{}`", a.stream_lag);
      return false;
    }
    options.stream_lag_s = *s;
  }
  for (std::size_t i = 0; i < a.stream.size(); i += 2) {
    const auto hz = i + 1 < a.stream.size() ? seconds(a.stream[i + 1], 1.0, 10000.0) : std::nullopt;
    if (!hz) {
      error = "--stream takes a sensor's name and a rate from 1 to 10000 a second";
      return false;
    }
    options.streams.emplace_back(a.stream[i], *hz);
  }
  using Kind = InjectedFault::Kind;
  return read_fault(a.delay_after, "--delay-after", "seconds from 0 to 3600", Kind::delay, options.faults,
                    error) &&
         read_fault(a.reply_error_code, "--reply-error-code", "a code from 0 to 255", Kind::error_code,
                    options.faults, error) &&
         read_fault(a.wrong_count, "--wrong-count", "a count from 0 to 255", Kind::wrong_count,
                    options.faults, error) &&
         read_fault(a.malformed, "--malformed", "nan, code or seq", Kind::not_finite, options.faults, error);
}

int run_slave(const SlaveOptions& options, std::ostream& err) {
  const DefinitionPaths& paths = options.definitions;
  if (!paths.task) {
    err << "slp slave: give the cell's definitions with --task (and --states, --positions)\n";
    return 2;
  }
  SourceMap sources;
  DefinitionLoad load;
  CellDefinitions cell;
  if (const int status = load_command_line_cell(paths, sources, load, cell, err); status != 0) return status;
  const InstalledTask task = *cell.task;
  const StateTable states = cell.states ? *cell.states : StateTable{};
  SlaveBehaviour behaviour;
  behaviour.faults = options.faults;
  behaviour.log = &err;
  for (const auto& [name, hz] : options.streams) {
    const Sensor* sensor = task.find_sensor(name);
    if (sensor == nullptr) {
      err << fmt::format("slp slave: --stream: the installed task has no sensor `{}`\n", name);
      return 2;
    }
    behaviour.streams.push_back(
        StreamedSensor{sensor->address(), sensor->activation(), hz, options.stream_lag_s});
  }
  const SignalStop signals;
  try {
    Slave slave(
        options.bus, [&](std::uint64_t seed) { return std::make_unique<SimulatedCell>(task, states, seed); },
        behaviour);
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
    err << fmt::format("slp slave: serving the simulated cell of {} on domain {}, partition `{}`{}{}\n",
                       *paths.task, options.bus.domain, options.bus.partition,
                       options.bus.loopback ? " (loopback)" : "",
                       options.bus.security.empty() ? "" : " (secured)");
    err.flush();
    const auto reached = [&](std::uint64_t n) { return n > 0 && slave.requests_answered() >= n; };
    bool frozen = false;
    slave.serve([&] {
      if (!frozen && reached(options.freeze_after)) {
        frozen = true;
        err << fmt::format("slp slave: stopping itself after {} requests (--freeze-after)\n",
                           slave.requests_answered());
        err.flush();
        std::raise(SIGSTOP);
      }
      return signals.requested() != 0 || reached(options.exit_after);
    });
    if (reached(options.exit_after)) {
      err << fmt::format("slp slave: ending abruptly after {} requests (--exit-after)\n",
                         slave.requests_answered());
      err.flush();
      std::_Exit(137);
    }
    err << fmt::format("slp slave: answered {} requests", slave.requests_answered());
    if (!behaviour.streams.empty()) err << fmt::format(", streamed {} samples", slave.samples_streamed());
    err << '\n';
  } catch (const std::exception& e) {
    err << fmt::format("slp slave: {}\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace slp
