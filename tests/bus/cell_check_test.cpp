// The check before the first motion (bus/cell_check.hpp): every device of the task announced and
// every actuator answering its pose; a simulated cell told from a real one by its announcement.
#include "bus/cell_check.hpp"

#include <atomic>
#include <chrono>
#include <memory>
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
  options.limits.command_s = 5.0;
  options.limits.motion_s = 5.0;
  options.limits.start_s = 5.0;  // the announcements are listened for this long at most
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

// The lay-up cell with I/O lines (docs/definitions.md, "Digital I/O"): a part-present switch of an
// I/O module at 86, and a valve on the arm's tool, a line of the arm's own slave at 80.
InstalledTask layup_with_io() {
  InstalledTask task = test::layup_task();
  task.add_io_channel({"present", "partswitch", IoDirection::input, 86, 0});
  task.add_io_channel({"valve", "puma", IoDirection::output, 80, 1});
  return task;
}

std::vector<DeviceEntry> io_lines(const std::string& slave) {
  return {{DeviceEntry::Kind::input, 86, 0, "present of partswitch", slave},
          {DeviceEntry::Kind::output, 80, 1, "valve of puma", slave}};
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
  options.limits.start_s = 0.3;
  options.limits.lost_s = 0.2;
  DdsCell cell(options);
  const auto started = std::chrono::steady_clock::now();
  const CellCheck check = check_cell(cell, options, test::layup_task(), 3);
  CHECK_FALSE(check.simulated);
  CHECK(check.nothing_answers);
  // Nothing announced: no actuator is asked (each would wait its pair's first contact again).
  CHECK(check.missing.empty());
  CHECK(std::chrono::steady_clock::now() - started < std::chrono::seconds(20));
}

TEST_CASE("a pair's first contact waits the start limit, not the command limit", "[bus]") {
  // A slave that appears 1 s after the run asked: a command limit of 0.3 s alone would have given
  // up (the CI failure this limit answers); the start limit of 10 s waits for its discovery.
  BusOptions options = bus_on(210);
  options.limits.reading_s = 0.3;
  options.limits.command_s = 0.3;
  options.limits.start_s = 10.0;
  DdsCell cell(options);
  std::unique_ptr<AnnouncedSlave> slave;
  std::thread late([&] {
    std::this_thread::sleep_for(std::chrono::seconds(1));
    slave = std::make_unique<AnnouncedSlave>(options, true, layup_devices(true, true));
  });
  const ActuatorReply reply = cell.command(ActuatorRequest::report_pose(80));
  late.join();
  CHECK(reply.code == device_success);
  // Once a pair has connected, a request that goes unanswered waits the command limit only.
}

TEST_CASE("the I/O lines of the task are checked before the first motion", "[bus]") {
  BusOptions options = bus_on(218);
  options.limits.start_s = 1.0;  // what is missing is listened for this long
  SECTION("announced, they pass") {
    std::vector<DeviceEntry> devices = layup_devices(true, true);
    for (const DeviceEntry& line : io_lines("test")) devices.push_back(line);
    AnnouncedSlave slave(options, true, devices);
    DdsCell cell(options);
    const CellCheck check = check_cell(cell, options, layup_with_io(), 3);
    CHECK(check.simulated);
    CHECK(check.missing.empty());
    CHECK(check.duplicates.empty());
  }
  SECTION("not announced, each is named with its module's address and bit") {
    AnnouncedSlave slave(options, true, layup_devices(true, true));
    DdsCell cell(options);
    const CellCheck check = check_cell(cell, options, layup_with_io(), 3);
    CHECK(check.missing ==
          "input `present` of `partswitch` (address 86, bit 0) is not announced; "
          "output `valve` of `puma` (address 80, bit 1) is not announced");
    CHECK_FALSE(check.nothing_answers);
  }
}

TEST_CASE("an I/O line announced by two slaves is a fault before anything is asked", "[bus]") {
  BusOptions options = bus_on(219);
  AnnouncedSlave slave(options, true, layup_devices(true, true));
  const DeviceAnnouncer first(options, io_lines("first"));
  const DeviceAnnouncer second(options, {io_lines("second")[0]});
  // A check whose participant has not yet discovered the second announcer goes on with the first
  // (docs/devices.md, "Before the first motion"): tried up to three times, as bus/duplicates is.
  CellCheck check;
  for (int attempt = 0; attempt < 3 && check.duplicates.empty(); ++attempt) {
    DdsCell cell(options);
    check = check_cell(cell, options, layup_with_io(), 3);
  }
  CHECK(check.duplicates == "input `present` of `partswitch` (address 86, bit 0) by first and second");
  CHECK(check.missing.empty());
  CHECK_FALSE(check.simulated);  // nothing is asked of either: the cell is not started
}
