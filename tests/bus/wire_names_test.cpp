#include "bus/wire_names.hpp"

#include <string_view>

#include <catch2/catch.hpp>

#include "slp_msgs.h"

using namespace slp;

TEST_CASE("the topics are named as ROS 2 names topics under /slp", "[bus]") {
  CHECK(wire::sensor_request_topic == "rt/slp/sensor_request");
  CHECK(wire::sensor_reply_topic == "rt/slp/sensor_reply");
  CHECK(wire::sensor_stream_topic == "rt/slp/sensor_stream");
  CHECK(wire::actuator_command_topic == "rt/slp/actuator_command");
  CHECK(wire::actuator_ack_topic == "rt/slp/actuator_ack");
  CHECK(wire::simulation_request_topic == "rt/slp/simulation_request");
  CHECK(wire::simulation_reply_topic == "rt/slp/simulation_reply");
}

TEST_CASE("the generated types carry ROS 2's type names for slp_msgs/msg", "[bus]") {
  CHECK(std::string_view(slp_msgs_msg_dds__SensorRequest__desc.m_typename) == wire::sensor_request_type);
  CHECK(std::string_view(slp_msgs_msg_dds__SensorReply__desc.m_typename) == wire::sensor_reply_type);
  CHECK(std::string_view(slp_msgs_msg_dds__SensorSample__desc.m_typename) == wire::sensor_sample_type);
  CHECK(std::string_view(slp_msgs_msg_dds__ActuatorCommand__desc.m_typename) == wire::actuator_command_type);
  CHECK(std::string_view(slp_msgs_msg_dds__ActuatorAck__desc.m_typename) == wire::actuator_ack_type);
  CHECK(std::string_view(slp_msgs_msg_dds__SimulationRequest__desc.m_typename) ==
        wire::simulation_request_type);
  CHECK(std::string_view(slp_msgs_msg_dds__SimulationReply__desc.m_typename) == wire::simulation_reply_type);
  CHECK(wire::sensor_request_type == "slp_msgs::msg::dds_::SensorRequest_");
}

TEST_CASE("a reply carries as many values as the runtime reads and a state name of 64 characters", "[bus]") {
  slp_msgs_msg_dds__SensorReply_ reply{};
  slp_msgs_msg_dds__ActuatorCommand_ command{};
  CHECK(sizeof reply.values / sizeof reply.values[0] == 16);
  CHECK(sizeof command.state == wire::max_state_name + 1);
}
