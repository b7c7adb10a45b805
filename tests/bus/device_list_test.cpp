#include "bus/device_list.hpp"

#include <string_view>

#include <catch2/catch.hpp>

#include "bus/wire_names.hpp"
#include "slp_devices.h"
#include "tests/runtime/layup_cell.hpp"

using namespace slp;

TEST_CASE("the announcements' topic and type are named as ROS 2 names them", "[bus]") {
  CHECK(wire::devices_topic == "rt/slp/devices");
  CHECK(std::string_view(slp_msgs_msg_dds__DeviceAnnouncement__desc.m_typename) ==
        wire::device_announcement_type);
  CHECK(wire::device_announcement_type == "slp_msgs::msg::dds_::DeviceAnnouncement_");
}

TEST_CASE("announced devices are heard while their announcer lives, and only in its partition", "[bus]") {
  BusOptions options;
  options.domain = 159;  // tests/CMakeLists.txt: the device tests' domains are 150-159
  options.partition = "announce";
  const std::string long_name(80, 'n');  // cut to the 64 characters a sample carries
  {
    const DeviceAnnouncer announcer(options,
                                    {{DeviceEntry::Kind::actuator, 80, -1, "puma", "here"},
                                     {DeviceEntry::Kind::sensor, 83, 20, "force", "here"},
                                     {DeviceEntry::Kind::simulated_cell, -1, -1, long_name, this_slave()}});
    const std::vector<DeviceEntry> heard = announced_devices(options, 1.0);
    REQUIRE(heard.size() == 3);
    // The simulated cell first, then by address and activation.
    CHECK(heard[0].kind == DeviceEntry::Kind::simulated_cell);
    CHECK(heard[0].name == std::string(64, 'n'));
    CHECK(heard[0].slave == this_slave());
    CHECK(heard[1].kind == DeviceEntry::Kind::actuator);
    CHECK(heard[1].address == 80);
    CHECK(heard[1].name == "puma");
    CHECK(heard[2].kind == DeviceEntry::Kind::sensor);
    CHECK(heard[2].address == 83);
    CHECK(heard[2].activation == 20);
    BusOptions elsewhere = options;
    elsewhere.partition = "another";
    CHECK(announced_devices(elsewhere, 0.5).empty());
  }
  CHECK(announced_devices(options, 0.5).empty());  // the announcer is gone
}

TEST_CASE("I/O lines are announced as inputs and outputs, by address and bit, after the devices", "[bus]") {
  BusOptions options;
  options.domain = 158;
  options.partition = "io";
  const DeviceAnnouncer announcer(options,
                                  {{DeviceEntry::Kind::output, 85, 0, "valve of gripper", "here"},
                                   {DeviceEntry::Kind::input, 86, 0, "present of partswitch", "here"},
                                   {DeviceEntry::Kind::actuator, 85, -1, "gripper", "here"},
                                   {DeviceEntry::Kind::input, 83, 10, "contact of tool", "here"},
                                   {DeviceEntry::Kind::sensor, 83, 10, "camera", "here"}});
  const std::vector<DeviceEntry> heard = announced_devices(
      options, 1.0, [](const std::vector<DeviceEntry>& so_far) { return so_far.size() == 5; });
  REQUIRE(heard.size() == 5);
  // A sensor and an input at one address and activation or bit are two devices.
  CHECK(heard[0].kind == DeviceEntry::Kind::sensor);
  CHECK(heard[1].kind == DeviceEntry::Kind::actuator);
  CHECK(heard[2].kind == DeviceEntry::Kind::input);
  CHECK(heard[2].address == 83);
  CHECK(heard[2].activation == 10);
  CHECK(heard[3].kind == DeviceEntry::Kind::output);
  CHECK(heard[3].address == 85);
  CHECK(heard[3].activation == 0);
  CHECK(heard[3].name == "valve of gripper");
  CHECK(heard[4].kind == DeviceEntry::Kind::input);
  CHECK(heard[4].name == "present of partswitch");
  CHECK_FALSE(same_device(heard[0], heard[2]));
  CHECK(same_device(heard[4], {DeviceEntry::Kind::input, 86, 0, "", "elsewhere"}));
  CHECK_FALSE(same_device(heard[4], {DeviceEntry::Kind::input, 86, 1, "", "here"}));
}

TEST_CASE("a task's devices are announced as its slave serves them", "[bus]") {
  InstalledTask task = test::layup_task();
  task.add_io_channel({"present", "partswitch", IoDirection::input, 86, 0});
  task.add_io_channel({"valve", "puma", IoDirection::output, 80, 1});
  const std::vector<TaskDevice> all = task_devices(task, "me");
  REQUIRE(all.size() == 6);
  CHECK(all[0].words == "actuator `puma` (address 80)");
  CHECK(all[2].words == "sensor `camera` (address 83, activation 10)");
  CHECK(all[4].entry.kind == DeviceEntry::Kind::input);
  CHECK(all[4].entry.address == 86);
  CHECK(all[4].entry.activation == 0);
  CHECK(all[4].entry.name == "present of partswitch");
  CHECK(all[4].entry.slave == "me");
  CHECK(all[4].words == "input `present` of `partswitch` (address 86, bit 0)");
  CHECK(all[5].words == "output `valve` of `puma` (address 80, bit 1)");
  // `--serve puma`: the arm and the I/O on its tool; `--serve partswitch`: the module's line alone.
  const auto only = [&](const std::string& name) {
    return task_devices(task, "me", [&](const std::string& device) { return device == name; });
  };
  const std::vector<TaskDevice> arm = only("puma");
  REQUIRE(arm.size() == 2);
  CHECK(arm[1].entry.kind == DeviceEntry::Kind::output);
  const std::vector<TaskDevice> module = only("partswitch");
  REQUIRE(module.size() == 1);
  CHECK(module[0].entry.kind == DeviceEntry::Kind::input);
}
