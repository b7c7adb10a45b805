// The check before the first motion (bus/cell_check.hpp): every device of the task announced and
// every actuator answering its pose; a simulated cell told from a real one by its announcement.
#include "bus/cell_check.hpp"

#include <atomic>
#include <thread>

#include <catch2/catch.hpp>

#include "bus/device_list.hpp"
#include "bus/slave.hpp"
#include "runtime/simulated_cell.hpp"
#include "tests/runtime/layup_cell.hpp"

using namespace slp;

namespace {

BusOptions bus_on(std::uint32_t domain) {
  BusOptions options;
  options.domain = domain;
  options.limits.reading_s = 5.0;
  options.limits.command_s = 5.0;  // the announcements are listened for this long at most
  options.limits.motion_s = 5.0;
  return options;
}

// A slave of the lay-up cell on a thread of its own, announcing `devices`.
class AnnouncedSlave {
 public:
  AnnouncedSlave(const BusOptions& options, bool simulation, const std::vector<DeviceEntry>& devices)
      : task_(test::layup_task()),
        states_(test::layup_states()),
        slave_(
            options,
            [this](std::uint64_t seed) { return std::make_unique<SimulatedCell>(task_, states_, seed); },
            behaviour(simulation)),
        announcer_(options, devices),
        thread_([this] { slave_.serve([this] { return stop_.load(); }); }) {}
  ~AnnouncedSlave() {
    stop_ = true;
    thread_.join();
  }

 private:
  static SlaveBehaviour behaviour(bool simulation) {
    SlaveBehaviour b;
    b.simulation = simulation;
    return b;
  }
  InstalledTask task_;
  StateTable states_;
  Slave slave_;
  DeviceAnnouncer announcer_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

std::vector<DeviceEntry> layup_devices(bool simulated_cell, bool with_force) {
  std::vector<DeviceEntry> devices;
  if (simulated_cell) devices.push_back({DeviceEntry::Kind::simulated_cell, -1, -1, "layup", "test"});
  devices.push_back({DeviceEntry::Kind::actuator, 80, -1, "puma", "test"});
  devices.push_back({DeviceEntry::Kind::actuator, 82, -1, "table", "test"});
  devices.push_back({DeviceEntry::Kind::sensor, 83, 10, "camera", "test"});
  if (with_force) devices.push_back({DeviceEntry::Kind::sensor, 83, 20, "force", "test"});
  return devices;
}

}  // namespace

TEST_CASE("a simulated cell whose every device answers passes the check", "[bus]") {
  const BusOptions options = bus_on(202);
  AnnouncedSlave slave(options, true, layup_devices(true, true));
  DdsCell cell(options);
  const CellCheck check = check_cell(cell, options, test::layup_task(), 3);
  CHECK(check.simulated);
  CHECK(check.missing.empty());
  CHECK_FALSE(check.nothing_answers);
}

TEST_CASE("a real cell lacking a sensor's announcement is told, and not taken for a simulated one", "[bus]") {
  const BusOptions options = bus_on(203);
  AnnouncedSlave slave(options, false, layup_devices(false, false));
  DdsCell cell(options);
  const CellCheck check = check_cell(cell, options, test::layup_task(), 3);
  CHECK_FALSE(check.simulated);
  CHECK(check.missing == "sensor `force` (address 83, activation 20) is not announced");
  CHECK_FALSE(check.nothing_answers);
}

TEST_CASE("with nothing on the bus the check says so within its limits", "[bus]") {
  BusOptions options = bus_on(204);
  options.limits.command_s = 0.3;
  options.limits.lost_s = 0.2;
  DdsCell cell(options);
  const CellCheck check = check_cell(cell, options, test::layup_task(), 3);
  CHECK_FALSE(check.simulated);
  CHECK(check.nothing_answers);
  CHECK(
      check.missing ==
      "actuator `puma` (address 80) does not answer; actuator `table` (address 82) does not answer; sensor "
      "`camera` (address 83, activation 10) is not announced; sensor `force` (address 83, activation 20) is "
      "not announced");
}
