// Digital I/O (runtime/digital_io.hpp): the channels of an installed task, commands 14 and 15 on
// the simulated cell, and the faults of an I/O device.
#include "runtime/digital_io.hpp"

#include <optional>
#include <stdexcept>
#include <string>

#include <catch2/catch.hpp>

#include "layup_cell.hpp"
#include "runtime/definition_error.hpp"
#include "runtime/simulated_cell.hpp"

namespace slp {
namespace {

IoChannel channel(std::string name, std::string device, IoDirection direction, int address, int bit) {
  return IoChannel{std::move(name), std::move(device), direction, address, bit};
}

// The lay-up cell with a valve on the table's tool and a part-present switch on an I/O module.
InstalledTask cell_with_io() {
  InstalledTask task = test::layup_task();
  task.add_io_channel(channel("valve", "TABLE", IoDirection::output, 82, 0));
  task.add_io_channel(channel("present", "partswitch", IoDirection::input, 86, 0));
  task.add_io_channel(channel("closed", "partswitch", IoDirection::input, 86, 1));
  return task;
}

TEST_CASE("IoChannels finds channels by device and name ignoring case, devices once each") {
  const InstalledTask task = cell_with_io();
  const IoChannels& io = task.io_channels();
  REQUIRE(io.find("PartSwitch", "PRESENT") != nullptr);
  CHECK(io.find("partswitch", "present")->bit == 0);
  CHECK(io.find("table", "valve")->device == "table");  // spelled as the actuator is
  CHECK(io.find("partswitch", "valve") == nullptr);
  CHECK(io.has_device("TABLE"));
  CHECK_FALSE(io.has_device("puma"));
  CHECK(io.devices() == std::vector<std::string>{"table", "partswitch"});
  CHECK(io.of_device("partswitch").size() == 2);
  CHECK(io.find("table", "valve")->description() == "output `valve` of `table`");
}

TEST_CASE("IoChannels gives a channel's place among all, and counts its searches by name", "[names]") {
  const InstalledTask task = cell_with_io();
  const IoChannels& io = task.io_channels();
  const std::size_t before = io.lookups();
  CHECK(io.index_of("PARTSWITCH", "closed") == std::optional<std::size_t>(2));
  CHECK(io.all()[2].name == "closed");
  CHECK_FALSE(io.index_of("partswitch", "valve"));
  CHECK(io.find("table", "valve") == &io.all()[0]);
  CHECK(io.lookups() == before + 3);
}

TEST_CASE("add_io_channel refuses a sensor as device, a pose name on an actuator, twice a channel or a bit") {
  InstalledTask task = cell_with_io();
  CHECK_THROWS_WITH(task.add_io_channel(channel("hit", "camera", IoDirection::input, 90, 0)),
                    "the input `hit` of `camera` belongs to `camera`, which is a sensor: a channel's device "
                    "is an I/O device or an actuator");
  CHECK_THROWS_WITH(
      task.add_io_channel(channel("Z", "puma", IoDirection::output, 80, 0)),
      "a channel of actuator `puma` may not be called `Z`: `Z OF puma` is a component of its pose");
  CHECK_THROWS_WITH(task.add_io_channel(channel("Present", "partswitch", IoDirection::input, 86, 7)),
                    "channel `Present` of `partswitch` is defined twice (first as the input `present` of "
                    "`partswitch`)");
  CHECK_THROWS_WITH(task.add_io_channel(channel("other", "partswitch", IoDirection::input, 86, 1)),
                    "bit 1 at address 86 is already the input `closed` of `partswitch`");
}

TEST_CASE("The simulated cell remembers outputs and reads inputs from the time SIMULATE INPUT says") {
  const InstalledTask task = cell_with_io();
  SimulatedCell cell(task, test::layup_states());
  const IoChannel& valve = *task.io_channels().find("table", "valve");
  const IoChannel& present = *task.io_channels().find("partswitch", "present");
  CHECK_FALSE(read_level(cell, valve));
  CHECK_FALSE(read_level(cell, present));
  set_output(cell, valve, true);
  CHECK(read_level(cell, valve));
  cell.simulate_input("partswitch", "present", true, 0.5);
  CHECK_FALSE(read_level(cell, present));
  cell.wait(0.4);
  CHECK_FALSE(read_level(cell, present));
  cell.wait(0.1);
  CHECK(read_level(cell, present));
  CHECK(cell.time_s() == Approx(0.5));  // the reads cost no simulated time
  // Through the side channel's one call, as a slave gets it.
  cell.call(SimulationCall::simulate_input("PARTSWITCH", "present", false, 0));
  CHECK_FALSE(read_level(cell, present));
  set_output(cell, valve, false);
  CHECK_FALSE(read_level(cell, valve));
  CHECK_THROWS_AS(cell.simulate_input("table", "valve", true, 0), std::invalid_argument);
  CHECK_THROWS_AS(cell.simulate_input("partswitch", "nothing", true, 0), std::invalid_argument);
}

TEST_CASE("The simulated cell's codes for commands 14 and 15") {
  const InstalledTask task = cell_with_io();
  SimulatedCell cell(task, test::layup_states());
  CHECK(cell.command(ActuatorRequest::read_level(87, 0)).code == device_code::no_such_device);
  CHECK(cell.command(ActuatorRequest::read_level(80, 0)).code ==
        device_code::no_such_device);  // puma: no I/O
  CHECK(cell.command(ActuatorRequest::read_level(86, 5)).code == device_code::bad_argument);
  CHECK(cell.command(ActuatorRequest::set_output(86, 0, true)).code ==
        device_code::bad_argument);  // an input
  ActuatorRequest half = ActuatorRequest::set_output(82, 0, true);
  half.value = 0.5;
  CHECK(cell.command(half).code == device_code::bad_argument);
  const ActuatorReply reply = cell.command(ActuatorRequest::read_level(82, 0));
  CHECK(reply.code == device_success);
  CHECK(reply.level == 0);
  // The table's motions still answer at its address.
  CHECK(cell.command(ActuatorRequest::report_pose(82)).code == device_success);
}

TEST_CASE("A failed I/O device answers code 2, and the fault names the I/O device and the command") {
  const InstalledTask task = cell_with_io();
  SimulatedCell cell(task, test::layup_states());
  const IoChannel& present = *task.io_channels().find("partswitch", "present");
  cell.simulate_failure("partswitch", true);
  CHECK_THROWS_WITH(read_level(cell, present),
                    "I/O device `partswitch` (address 86) answered code 2 (sensor failure) to command 15 "
                    "(report a channel's level) instead of 99");
  try {
    read_level(cell, present);
  } catch (const DeviceError& e) {
    CHECK(e.fault().is_io);
    CHECK(e.fault().kind == DeviceFault::Kind::actuator_code);
  }
  cell.simulate_failure("partswitch", false);
  CHECK_FALSE(read_level(cell, present));
  // The sensors still fail as before.
  cell.simulate_failure("camera", true);
  CHECK(cell.read(SensorRequest{83, 10}).terminator == device_code::sensor_failure);
}

// A slave that answers a level that is neither 0 nor 1.
class OddSlave final : public Devices {
 public:
  SensorReply read(const SensorRequest&) override { return {}; }
  ActuatorReply command(const ActuatorRequest& request) override {
    last = request;
    ActuatorReply reply;
    reply.level = 7;
    return reply;
  }
  ActuatorRequest last;
};

TEST_CASE("A level other than 0 or 1 is a bad argument of the slave, and the request carries the bit") {
  OddSlave slave;
  const IoChannel present = channel("present", "partswitch", IoDirection::input, 86, 3);
  CHECK_THROWS_WITH(
      read_level(slave, present),
      "I/O device `partswitch` (address 86) answered code 4 (bad argument) to command 15 (report "
      "a channel's level) instead of 99");
  CHECK(slave.last.address == 86);
  CHECK(slave.last.channel == 3);
  CHECK(slave.last.command == ActuatorCommand::read_level);
  set_output(slave, channel("valve", "gripper", IoDirection::output, 85, 2), true);
  CHECK(slave.last.command == ActuatorCommand::set_output);
  CHECK(slave.last.channel == 2);
  CHECK(slave.last.value == 1.0);
  CHECK(describe("gripper", slave.last) == "gripper (address 85): 14 (set an output) bit 2 ON");
  CHECK(describe("partswitch", ActuatorRequest::read_level(86, 0)) ==
        "partswitch (address 86): 15 (report a channel's level) bit 0");
}

}  // namespace
}  // namespace slp
