#pragma once
// The names on the wire (docs/devices.md, "Names on the wire"): topics as ROS 2 maps a topic
// `/slp/...` (prefix `rt/`), types as ROS 2 maps a message `slp_msgs/msg/Name`.

#include <string_view>

namespace slp::wire {

inline constexpr std::string_view sensor_request_topic = "rt/slp/sensor_request";
inline constexpr std::string_view sensor_reply_topic = "rt/slp/sensor_reply";
inline constexpr std::string_view sensor_stream_topic = "rt/slp/sensor_stream";
inline constexpr std::string_view actuator_command_topic = "rt/slp/actuator_command";
inline constexpr std::string_view actuator_ack_topic = "rt/slp/actuator_ack";
inline constexpr std::string_view simulation_request_topic = "rt/slp/simulation_request";
inline constexpr std::string_view simulation_reply_topic = "rt/slp/simulation_reply";

// What each slave serves (bus/device_list.hpp).
inline constexpr std::string_view devices_topic = "rt/slp/devices";

inline constexpr std::string_view sensor_request_type = "slp_msgs::msg::dds_::SensorRequest_";
inline constexpr std::string_view sensor_reply_type = "slp_msgs::msg::dds_::SensorReply_";
inline constexpr std::string_view sensor_sample_type = "slp_msgs::msg::dds_::SensorSample_";
inline constexpr std::string_view actuator_command_type = "slp_msgs::msg::dds_::ActuatorCommand_";
inline constexpr std::string_view actuator_ack_type = "slp_msgs::msg::dds_::ActuatorAck_";
inline constexpr std::string_view simulation_request_type = "slp_msgs::msg::dds_::SimulationRequest_";
inline constexpr std::string_view simulation_reply_type = "slp_msgs::msg::dds_::SimulationReply_";
inline constexpr std::string_view device_announcement_type = "slp_msgs::msg::dds_::DeviceAnnouncement_";

// The longest state name a command carries (the IDL's string<64>).
inline constexpr std::size_t max_state_name = 64;

}  // namespace slp::wire
