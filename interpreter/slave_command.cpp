#include "interpreter/slave_command.hpp"

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <charconv>
#include <limits>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "bus/device_list.hpp"
#include "bus/slave.hpp"
#include "language/cell_builder.hpp"
#include "language/diagnostic_output.hpp"
#include "language/signal_stop.hpp"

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

// A moment as written, `DEVICE[/CODE]:N[@CYCLE]`: the device's name (into `name`), the command
// code, the nth and the cycle into `moment`; false when it has not that form.
bool read_moment(const std::string& text, std::string& name, FaultMoment& moment) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0) return false;
  std::string device = text.substr(0, colon);
  std::string count = text.substr(colon + 1);
  if (const std::size_t at = count.find('@'); at != std::string::npos) {
    const auto cycle = whole(count.substr(at + 1));
    if (!cycle || *cycle == 0 || *cycle > 1000000) return false;
    moment.cycle = static_cast<int>(*cycle);
    count.resize(at);
  }
  const auto nth = whole(count);
  if (!nth || *nth == 0) return false;
  moment.nth = *nth;
  if (const std::size_t slash = device.find('/'); slash != std::string::npos) {
    const auto code = whole(device.substr(slash + 1));
    if (!code || *code < 1 || *code > 13) return false;
    moment.command = static_cast<int>(*code);
    device.resize(slash);
  }
  if (device.empty()) return false;
  name = device;
  return true;
}

std::string ordinal(std::uint64_t n) {
  const std::uint64_t tens = n % 100;
  const char* suffix = tens >= 11 && tens <= 13 ? "th"
                       : n % 10 == 1            ? "st"
                       : n % 10 == 2            ? "nd"
                       : n % 10 == 3            ? "rd"
                                                : "th";
  return fmt::format("{}{}", n, suffix);
}

constexpr const char* moment_form =
    "a moment DEVICE[/CODE]:N[@CYCLE] (force:3@2: the 3rd reading of `force` in cycle 2)";

// `--option MOMENT X` (or `--option MOMENT` when `takes` is empty): the fault at that moment.
bool read_fault(const std::vector<std::string>& words, const char* option, const char* takes,
                InjectedFault::Kind kind, std::vector<SlaveOptions::Fault>& faults, std::string& error) {
  const std::size_t arity = *takes == '\0' ? 1 : 2;
  for (std::size_t at = 0; at < words.size(); at += arity) {
    SlaveOptions::Fault read;
    InjectedFault& fault = read.fault;
    std::string name;
    if (at + arity > words.size() || !read_moment(words[at], name, fault.moment)) {
      error = arity == 1 ? fmt::format("{} takes {}, not `{}`", option, moment_form, words[at])
                         : fmt::format("{} takes {} and {}, not `{}`", option, moment_form, takes, words[at]);
      return false;
    }
    read.moment = words[at];
    fault.kind = kind;
    if (arity == 2) {
      const std::string& value = words[at + 1];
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
    }
    faults.push_back(std::move(read));
  }
  return true;
}

// The faults' moments with their devices found in `task`, into `faults`; false with the error on
// `err` when a moment names no device of the task (or a reading of an actuator).
bool resolve_faults(const std::vector<SlaveOptions::Fault>& written, const InstalledTask& task,
                    std::vector<InjectedFault>& faults, std::ostream& err) {
  for (const SlaveOptions::Fault& read : written) {
    InjectedFault fault = read.fault;
    FaultMoment& moment = fault.moment;
    const std::string name = read.moment.substr(0, read.moment.find_first_of("/:"));
    const std::string cycle = moment.cycle != 0 ? fmt::format(" in cycle {}", moment.cycle) : "";
    if (const Sensor* sensor = task.find_sensor(name); sensor != nullptr && moment.command == 0) {
      moment.sensor = true;
      moment.address = sensor->address();
      moment.activation = sensor->activation();
      fault.what = fmt::format("the {} reading of `{}`{}", ordinal(moment.nth), name, cycle);
    } else if (const Actuator* actuator = task.find_actuator(name)) {
      if (fault.kind == InjectedFault::Kind::wrong_count) {
        err << fmt::format("slp slave: --wrong-count {}: `{}` is an actuator; a count is a reading's\n",
                           read.moment, name);
        return false;
      }
      moment.sensor = false;
      moment.address = actuator->address();
      fault.what = moment.command != 0
                       ? fmt::format("the {} command {} ({}) to `{}`{}", ordinal(moment.nth), moment.command,
                                     to_string(static_cast<ActuatorCommand>(moment.command)), name, cycle)
                       : fmt::format("the {} command to `{}`{}", ordinal(moment.nth), name, cycle);
    } else {
      err << fmt::format("slp slave: the fault's moment `{}`: the installed task has no {} `{}`\n",
                         read.moment, moment.command != 0 ? "actuator" : "sensor or actuator", name);
      return false;
    }
    faults.push_back(std::move(fault));
  }
  return true;
}

}  // namespace

void add_slave_options(CLI::App& command, SlaveArguments& a) {
  command.add_option("--lease", a.lease,
                     "Seconds without a sign of life after which a run takes this slave as lost (default 1)");
  command.add_option("--stream", a.stream, "SENSOR HZ: publish SENSOR's readings HZ times a second")
      ->expected(2)
      ->take_all();
  command.add_option(
      "--exit-at", a.exit_at,
      "For tests: MOMENT: end abruptly, as if killed, at that request (DEVICE[/CODE]:N[@CYCLE])");
  command.add_option("--freeze-at", a.freeze_at,
                     "For tests: MOMENT: stop (SIGSTOP), as if hung, at that request");
  command.add_option("--delay-at", a.delay_at, "For tests: MOMENT S: the reply at MOMENT S seconds late")
      ->expected(2);
  command
      .add_option("--reply-error-code", a.reply_error_code,
                  "For tests: MOMENT CODE: the reply at MOMENT carries CODE")
      ->expected(2);
  command
      .add_option("--wrong-count", a.wrong_count,
                  "For tests: MOMENT COUNT: the reading at MOMENT carries COUNT values")
      ->expected(2);
  command
      .add_option("--malformed", a.malformed,
                  "For tests: MOMENT nan|code|seq: the reply at MOMENT malformed so")
      ->expected(2);
  command.add_flag(
      "--no-simulation", a.no_simulation,
      "For tests: serve the devices only, no simulator's side channel, as a real cell's slaves do");
  command.add_option("--stream-lag", a.stream_lag, "For tests: stamp streamed samples S seconds late");
  command
      .add_option("--serve", a.serve,
                  "NAME,...: serve only these devices of the task (a cell split across slaves); default all")
      ->delimiter(',');
}

bool read_slave_arguments(const SlaveArguments& a, SlaveOptions& options, std::string& error) {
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
  options.no_simulation = a.no_simulation;
  options.serve = a.serve;
  using Kind = InjectedFault::Kind;
  return read_fault(a.exit_at, "--exit-at", "", Kind::exit, options.faults, error) &&
         read_fault(a.freeze_at, "--freeze-at", "", Kind::freeze, options.faults, error) &&
         read_fault(a.delay_at, "--delay-at", "seconds from 0 to 3600", Kind::delay, options.faults, error) &&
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
  if (!resolve_faults(options.faults, task, behaviour.faults, err)) return 2;
  behaviour.log = &err;
  behaviour.simulation = !options.no_simulation;
  // --serve: the devices named, each one the task has (an I/O device serves its lines); the rest
  // are not this slave's.
  for (const std::string& name : options.serve) {
    if (task.find_sensor(name) == nullptr && task.find_actuator(name) == nullptr &&
        !task.io_channels().has_device(name)) {
      err << fmt::format("slp slave: --serve: the installed task has no device `{}`\n", name);
      return 2;
    }
  }
  const auto served = [&](const std::string& name) {
    return options.serve.empty() ||
           std::find(options.serve.begin(), options.serve.end(), name) != options.serve.end();
  };
  // What it serves is what it announces, for `slp devices` and the check before a run's first motion
  // (docs/devices.md, "What answers on the bus"); a compound is read from its parts' slaves.
  const std::vector<TaskDevice> devices = task_devices(task, this_slave(), served);
  behaviour.serve_only = !options.serve.empty();
  for (const TaskDevice& d : devices) {
    if (d.entry.kind == DeviceEntry::Kind::sensor)
      behaviour.sensors.emplace_back(d.entry.address, d.entry.activation);
    else
      behaviour.actuators.push_back(d.entry.address);  // an actuator's, or an I/O module's
  }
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
    // Its simulated cell, or a real cell's hold (docs/devices.md, "One run at a time"), before its
    // devices, with one writer (the check's order, cell_check.hpp).
    std::vector<DeviceEntry> announced;
    announced.push_back({behaviour.simulation ? DeviceEntry::Kind::simulated_cell : DeviceEntry::Kind::hold,
                         -1, -1, *paths.task, this_slave()});
    for (const TaskDevice& d : devices) announced.push_back(d.entry);
    const DeviceAnnouncer announcer(options.bus, announced);
    err << fmt::format(
        "slp slave: serving the {} of {} on domain {}, partition `{}`{}{}\n",
        behaviour.simulation ? "simulated cell" : "devices (no simulation)", *paths.task, options.bus.domain,
        options.bus.partition, options.bus.loopback ? " (loopback)" : "",
        options.bus.security.empty() ? ""
        : slave.permissions_valid_until().empty()
            ? " (secured)"
            : fmt::format(" (secured, its permissions valid until {})", slave.permissions_valid_until()));
    err.flush();
    slave.serve([&] { return signals.requested() != 0; });
    err << fmt::format("slp slave: answered {} requests", slave.requests_answered());
    if (!behaviour.streams.empty()) err << fmt::format(", streamed {} samples", slave.samples_streamed());
    if (slave.requests_refused_held() > 0)
      err << fmt::format(", refused {} requests of other runs while the cell was held",
                         slave.requests_refused_held());
    if (slave.requests_ignored() > 0)
      err << fmt::format(", left {} requests for devices it does not serve unanswered",
                         slave.requests_ignored());
    err << '\n';
  } catch (const std::exception& e) {
    err << fmt::format("slp slave: {}\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace slp
