#include "interpreter/bus_arguments.hpp"

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "grammar/devices_file.hpp"
#include "grammar/diagnostic.hpp"
#include "language/diagnostic_output.hpp"
#include "language/file_io.hpp"
#include "names/names.hpp"

namespace slp {

namespace {

// The shortest limit bounds how long a lost slave is waited for (TimeLimits::lost_s).
void bound_lost(TimeLimits& limits) {
  limits.lost_s = std::min({TimeLimits{}.lost_s, limits.reading_s, limits.command_s, limits.motion_s});
}

}  // namespace

void add_bus_options(CLI::App& command, BusArguments& arguments) {
  command.add_option(
      "--devices-file", arguments.devices_file,
      "With the bus: a devices file (domain, partition, network, time limits per command class, "
      "speed floor, maximum ages); the options below override it");
  command.add_option("--domain", arguments.domain, "With the bus: the DDS domain, 0 to 232 (default 0)");
  command.add_option("--partition", arguments.partition,
                     "With the bus: the cell's DDS partition (default `cell`)");
  command.add_option("--time-limit", arguments.time_limit,
                     "With the bus: seconds a reading or command may take to be answered (default 2; a "
                     "motion 5 times as long)");
  command.add_flag(
      "--network", arguments.network,
      "With the bus: Cyclone DDS's own configuration ($CYCLONEDDS_URI) instead of loopback only");
  command.add_option("--security", arguments.security,
                     "With the bus: DDS Security with this participant's folder from tools/make-secure-cell");
  command.add_option("--max-age", arguments.max_age,
                     "With the bus: seconds a streamed sensor's latest sample may be old (default 0.1)");
}

std::string bus_options_without_bus(const BusArguments& arguments, std::string_view who) {
  const std::string_view given = !arguments.devices_file.empty() ? "--devices-file"
                                 : !arguments.domain.empty()     ? "--domain"
                                 : !arguments.partition.empty()  ? "--partition"
                                 : !arguments.time_limit.empty() ? "--time-limit"
                                 : arguments.network             ? "--network"
                                 : !arguments.security.empty()   ? "--security"
                                 : !arguments.max_age.empty()    ? "--max-age"
                                                                 : "";
  if (given.empty()) return {};
  return fmt::format(
      "{} is an option of the bus: add `--devices dds` for {} on the cell's slave (without it {} is in "
      "process, on the simulated cell)",
      given, who, who);
}

namespace {

// Seconds above 0 and at most the limit, or false.
bool read_seconds(const std::string& text, double& seconds) {
  const char* end = text.data() + text.size();
  const auto [stop, failed] = std::from_chars(text.data(), end, seconds);
  return failed == std::errc() && stop == end && seconds > 0.0 && seconds <= max_time_limit_s;
}

}  // namespace

BusArgumentsRead read_bus_arguments(const BusArguments& arguments, BusOptions& bus, std::string& error,
                                    std::ostream& err) {
  if (!arguments.devices_file.empty()) {
    const FileText file = read_file_text(arguments.devices_file);
    SourceMap sources;
    if (!file.text) {
      print_diagnostics({make_error(SourceRange{FileName(arguments.devices_file), {}, {}},
                                    fmt::format("cannot read the devices file: {}", file.error))},
                        sources, err);
      return BusArgumentsRead::unreadable;
    }
    const SourceFile& source = sources.add(arguments.devices_file, *file.text);
    const DefinitionResult<DevicesFileRecord> parsed = parse_devices_file(source);
    print_diagnostics(parsed.diagnostics, sources, err);
    if (!parsed.record) return BusArgumentsRead::file_errors;
    const DevicesFileRecord& r = *parsed.record;
    if (r.domain) bus.domain = *r.domain;
    if (r.partition) bus.partition = *r.partition;
    if (r.loopback) bus.loopback = *r.loopback;
    if (r.reading_s) bus.limits.reading_s = *r.reading_s;
    if (r.command_s) bus.limits.command_s = *r.command_s;
    if (r.motion_s) bus.limits.motion_s = *r.motion_s;
    if (r.start_s) bus.limits.start_s = *r.start_s;
    if (r.speed_floor) bus.limits.speed_floor = *r.speed_floor;
    if (r.max_age_s) bus.limits.max_age_s = *r.max_age_s;
    for (const DevicesFileRecord::SensorAge& age : r.sensor_max_ages) {
      // The installed task is known only when the run starts (interpreter/bus_cell.cpp): the line
      // and caret an unknown sensor's error shows are rendered now, while the file is at hand.
      const std::string rendered = render(make_error(age.where, "-"), sources);
      bus.limits.sensor_max_ages.push_back(
          {age.sensor, age.seconds,
           fmt::format("{}:{}:{}", age.where.file_name(), age.where.begin.line, age.where.begin.column),
           rendered.substr(rendered.find('\n') + 1)});
    }
    bound_lost(bus.limits);
  }
  if (!arguments.domain.empty()) {
    std::uint32_t domain = 0;
    const char* end = arguments.domain.data() + arguments.domain.size();
    const auto [stop, failed] = std::from_chars(arguments.domain.data(), end, domain);
    if (failed != std::errc() || stop != end || domain > max_domain) {
      error =
          fmt::format("--domain takes a whole number from 0 to {}, not `{}`", max_domain, arguments.domain);
      return BusArgumentsRead::usage_error;
    }
    bus.domain = domain;
  }
  if (!arguments.partition.empty()) {
    if (!valid_partition_name(arguments.partition)) {
      error =
          fmt::format("--partition takes a name of at most {} letters, digits, `_`, `-` and `.`, not `{}`",
                      max_partition_length, arguments.partition);
      return BusArgumentsRead::usage_error;
    }
    bus.partition = arguments.partition;
  }
  if (arguments.network) bus.loopback = false;
  if (!arguments.security.empty()) bus.security = arguments.security;
  if (!arguments.max_age.empty()) {
    double seconds = 0.0;
    if (!read_seconds(arguments.max_age, seconds)) {
      error = fmt::format("--max-age takes seconds above 0 and at most 3600, not `{}`", arguments.max_age);
      return BusArgumentsRead::usage_error;
    }
    bus.limits.max_age_s = seconds;
  }
  if (!arguments.time_limit.empty()) {
    double seconds = 0.0;
    if (!read_seconds(arguments.time_limit, seconds)) {
      error =
          fmt::format("--time-limit takes seconds above 0 and at most 3600, not `{}`", arguments.time_limit);
      return BusArgumentsRead::usage_error;
    }
    bus.limits.reading_s = seconds;
    bus.limits.command_s = seconds;
    bus.limits.motion_s = 5 * seconds;
    bound_lost(bus.limits);
  }
  return BusArgumentsRead::ok;
}

int bus_arguments_status(BusArgumentsRead read) {
  switch (read) {
    case BusArgumentsRead::ok:
      return 0;
    case BusArgumentsRead::file_errors:
      return 1;
    case BusArgumentsRead::usage_error:
    case BusArgumentsRead::unreadable:
      return 2;
  }
  return 2;
}

std::vector<std::pair<std::string, std::string>> bus_input_files(const BusArguments& arguments) {
  std::vector<std::pair<std::string, std::string>> files;
  if (!arguments.devices_file.empty()) files.emplace_back("the devices file", arguments.devices_file);
  if (!arguments.security.empty()) {
    for (const char* name : {"ca.pem", "cert.pem", "key.pem", "governance.p7s", "permissions.p7s"}) {
      files.emplace_back(fmt::format("a security file of --security (`{}`)", name),
                         (std::filesystem::path(arguments.security) / name).string());
    }
  }
  return files;
}

}  // namespace slp
