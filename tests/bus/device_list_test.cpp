#include "bus/device_list.hpp"

#include <string_view>

#include <catch2/catch.hpp>

#include "bus/wire_names.hpp"
#include "slp_devices.h"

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
