#include "interpreter/bus_cell.hpp"

#include <fmt/format.h>

#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "bus/cell_check.hpp"
#include "bus/permissions.hpp"
#include "grammar/diagnostic.hpp"
#include "names/names.hpp"

namespace slp {

namespace {

std::string where_on_the_bus(const BusOptions& bus) {
  return fmt::format("domain {}, partition `{}`", bus.domain, bus.partition);
}

}  // namespace

bool start_bus_cell(DdsCell& cell, const BusOptions& bus, const InstalledTask& task, std::uint64_t seed) {
  std::string unknown;  // every MAXIMUM AGE OF a sensor the task has not, at once
  for (const TimeLimits::SensorAge& age : bus.limits.sensor_max_ages) {
    const Sensor* sensor = task.find_sensor(age.sensor);
    if (sensor != nullptr && sensor->is_compound()) {
      unknown += fmt::format(
          "{}: error: MAXIMUM AGE OF `{}`: `{}` is a compound sensor, read from its parts: give "
          "the age of its parts\n{}",
          age.where, age.sensor, sensor->name(), age.source_line_and_caret);
      continue;
    }
    if (sensor == nullptr) {
      std::vector<std::string> names;
      for (const Sensor& s : task.sensors()) names.push_back(s.name());
      const std::optional<std::string> near = nearest_name(age.sensor, names);
      unknown +=
          fmt::format("{}: error: MAXIMUM AGE OF `{}`: the installed task has no sensor `{}`{}\n{}",
                      age.where, age.sensor, age.sensor,
                      near ? fmt::format(" (did you mean `{}`?)", *near) : "", age.source_line_and_caret);
      continue;
    }
    cell.set_max_age(sensor->address(), sensor->activation(), age.seconds);
  }
  if (!unknown.empty()) throw RemoteCellFileError(unknown);
  std::vector<std::pair<int, int>> sensors;
  for (const Sensor& s : task.sensors()) sensors.emplace_back(s.address(), s.activation());
  cell.expect_sensors(sensors);
  const CellCheck check = check_cell(cell, bus, task, seed);
  const std::string where = where_on_the_bus(bus);
  // This run's own permissions were valid when it joined (bus/participant.cpp), but may have
  // expired while it waited: DDS Security then took it off the bus (docs/devices.md, "A secured cell").
  const std::optional<PermissionsValidity> permissions =
      bus.security.empty() ? std::nullopt : permissions_validity(bus.security);
  const std::string expired = permissions ? permissions_problem(*permissions, seconds_now()) : std::string();
  if (!expired.empty() && (check.nothing_answers || !check.undiscovered.empty())) {
    throw std::runtime_error(fmt::format(
        "nothing answers on {}: this run's own permissions expired while it ran ({}), so DDS Security took "
        "it "
        "off the bus and every participant of the cell refuses it; have the cell's authority sign new "
        "permissions (tools/make-secure-cell)",
        where, expired));
  }
  if (check.nothing_answers) {
    // A secured cell hears nothing of a slave DDS Security refuses (docs/devices.md, "A secured
    // cell"); this run's own permissions were valid when it joined (bus/participant.cpp).
    throw std::runtime_error(fmt::format(
        "nothing answers on {} within {} s: is `slp slave` (or the cell's own slaves) running there?{}",
        where, bus.limits.start_s,
        bus.security.empty()
            ? ""
            : " In a secured cell a slave whose permissions have expired (or whose certificate is of another "
              "authority) is refused by every participant and cannot be heard: look at the not_after of the "
              "slaves' permissions first (this run's own are valid)"));
  }
  if (!check.duplicates.empty()) {
    throw std::runtime_error(
        fmt::format("two slaves on {} serve the same devices, so nothing has moved (each would answer, and "
                    "a command would move both cells): {}",
                    where, printable(check.duplicates)));
  }
  if (check.rejoined) {
    std::cerr
        << fmt::format(
               "slp: note: the first contact with the cell on {} stalled (its slaves' readers and writers "
               "not discovered within {} s), so the run left the bus and joined it afresh\n",
               where, check.stalled_s)
        << std::flush;
  }
  if (!check.undiscovered.empty()) {
    throw std::runtime_error(fmt::format(
        "the first contact with the cell on {} did not complete within {} s, so nothing has moved: "
        "its devices are announced, but the readers and writers of {} were not discovered, "
        "even after joining the bus afresh",
        where, bus.limits.start_s, check.undiscovered));
  }
  if (!check.missing.empty()) {
    throw std::runtime_error(
        fmt::format("not every device of the installed task answers on {} within {} s, so "
                    "nothing has moved: {}",
                    where, bus.limits.start_s, check.missing));
  }
  return check.simulated;
}

namespace {

class BusConnection final : public CellConnection {
 public:
  BusConnection(const BusOptions& bus, const InstalledTask& task, std::uint64_t seed) : cell_(bus) {
    // The alarm when a streamed sensor's samples are refused (docs/devices.md, "Streamed sensors"):
    // told at once, on the standard error, once per sensor and kind of stamp.
    std::map<std::pair<int, int>, std::string> names;
    for (const Sensor& s : task.sensors())
      if (!s.is_compound()) names[{s.address(), s.activation()}] = s.name();
    cell_.on_refused_samples([names](int address, int activation, const std::string& how) {
      const auto name = names.find({address, activation});
      const std::string who =
          name != names.end()
              ? fmt::format("sensor `{}` (address {}, activation {})", name->second, address, activation)
              : fmt::format("the sensor at address {}, activation {}", address, activation);
      std::cerr << fmt::format("slp: alarm: {}: a streamed sample refused, {}\n", who, how) << std::flush;
    });
    simulated_ = start_bus_cell(cell_, bus, task, seed);
  }
  Devices& devices() override { return cell_; }
  SimulationControl* simulation() override { return simulated_ ? &cell_ : nullptr; }

 private:
  DdsCell cell_;
  bool simulated_ = false;
};

}  // namespace

RemoteCell bus_remote_cell(const BusOptions& bus) {
  RemoteCell remote;
  remote.where = where_on_the_bus(bus);
  remote.connect = [bus](const InstalledTask& task, std::uint64_t seed) -> std::unique_ptr<CellConnection> {
    return std::make_unique<BusConnection>(bus, task, seed);
  };
  return remote;
}

}  // namespace slp
