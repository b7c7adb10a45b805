#include "runtime/device.hpp"

#include <cmath>

#include <fmt/format.h>

namespace slp {
namespace {

// For people (--verbose, --step, messages): six significant digits, the rotation also as roll-pitch-yaw.
std::string pose_text(const Pose& X) { return readable_pose(X); }

std::string correction_text(const Correction& c) { return readable_vector(c.vector()); }

// " (sensor failure)" for a code this interface knows, else nothing.
std::string code_words(int code) {
  const std::string_view words = describe_device_code(code);
  return words == "unknown code" ? std::string() : fmt::format(" ({})", words);
}

std::string command_text(ActuatorCommand command) {
  return fmt::format("{} ({})", static_cast<int>(command), to_string(command));
}

// The words of a bus driver's fault (device_code::slave_lost, ...) about `what` ("a reading",
// "command 3 (move to a state)") of `who`.
std::string bus_message(const std::string& who, const std::string& what, int code) {
  switch (code) {
    case device_code::slave_lost:
      return fmt::format("{} did not answer {}: its slave lost liveliness (no sign of life within its lease)",
                         who, what);
    case device_code::too_many_values:
      return fmt::format("{} answered {} with a malformed sample: an attribute count above {}", who, what,
                         max_sensor_attributes);
    case device_code::code_out_of_range:
      return fmt::format("{} answered {} with a malformed sample: a {} outside 1 to 255", who, what,
                         what == "a reading" ? "terminator" : "code");
    case device_code::value_not_finite:
      return fmt::format("{} answered {} with a malformed sample: a {} that is not finite", who, what,
                         what == "a reading" ? "value" : "pose");
    case device_code::wrong_seq:
      return fmt::format(
          "{} answered {} only with a sequence number it was never sent: its slave is out of step", who,
          what);
    case device_code::stale_sample:
      return fmt::format(
          "{}: {} found its latest streamed sample older than its maximum age: the stream is "
          "late or stopped",
          who, what);
    case device_code::future_sample:
      return fmt::format(
          "{}: {} found only streamed samples stamped in the future, which it refuses: the slave's clock "
          "is ahead of the run's, or another participant forges samples",
          who, what);
    case device_code::permissions_expired:
      return fmt::format(
          "{} did not answer {}: this run's own permissions expired while it ran (their not_after passed), "
          "so "
          "DDS Security took it off the bus and every participant of the cell refuses it; have the cell's "
          "authority sign new permissions (tools/make-secure-cell)",
          who, what);
    default:
      return fmt::format("{} did not answer {}: bus fault {}", who, what, code);
  }
}

}  // namespace

std::string_view describe_device_code(int code) {
  switch (code) {
    case device_success:
      return "success";
    case device_code::no_such_device:
      return "no such device";
    case device_code::sensor_failure:
      return "sensor failure";
    case device_code::unknown_command:
      return "unknown command";
    case device_code::bad_argument:
      return "bad argument";
    case device_code::unknown_state:
      return "unknown state";
    case device_code::stopped:
      return "stopped by an emergency stop";
    case device_code::zero_speed:
      return "speed is zero";
    case device_code::held:
      return "the cell is not this run's: held by another, or its hold broken";
    case device_code::no_reply:
      return "no reply within the time limit";
    case device_code::slave_lost:
      return "slave lost liveliness";
    case device_code::too_many_values:
      return "malformed sample: more than 16 values";
    case device_code::code_out_of_range:
      return "malformed sample: code outside 1 to 255";
    case device_code::value_not_finite:
      return "malformed sample: a value that is not finite";
    case device_code::wrong_seq:
      return "replies with a wrong sequence number";
    case device_code::stale_sample:
      return "streamed sample older than its maximum age";
    case device_code::future_sample:
      return "streamed samples stamped in the future";
    case device_code::permissions_expired:
      return "this run's own permissions expired";
    default:
      return "unknown code";
  }
}

bool is_motion(ActuatorCommand command) {
  switch (command) {
    case ActuatorCommand::move_to_state:
    case ActuatorCommand::move_by:
    case ActuatorCommand::move_to_state_joint:
    case ActuatorCommand::move_to_state_line:
      return true;
    default:
      return false;
  }
}

std::string_view to_string(ActuatorCommand command) {
  switch (command) {
    case ActuatorCommand::set_speed:
      return "set speed";
    case ActuatorCommand::set_acceleration:
      return "set acceleration";
    case ActuatorCommand::move_to_state:
      return "move to a state";
    case ActuatorCommand::define_state:
      return "define the current position as a state";
    case ActuatorCommand::move_by:
      return "move relative by a correction";
    case ActuatorCommand::shift_state:
      return "shift a state by a correction";
    case ActuatorCommand::report_pose:
      return "report the current pose";
    case ActuatorCommand::report_state:
      return "report a state's coordinates";
    case ActuatorCommand::move_to_state_joint:
      return "move to a state, joint-interpolated";
    case ActuatorCommand::move_to_state_line:
      return "move to a state in a straight line";
    case ActuatorCommand::initialise:
      return "initialise";
    case ActuatorCommand::halt:
      return "halt";
    case ActuatorCommand::emergency_stop:
      return "emergency stop";
    case ActuatorCommand::set_output:
      return "set an output";
    case ActuatorCommand::read_level:
      return "report a channel's level";
  }
  return "unknown command";
}

ActuatorRequest ActuatorRequest::set_speed(int address, double percent) {
  ActuatorRequest r;
  r.address = address;
  r.command = ActuatorCommand::set_speed;
  r.value = percent;
  return r;
}

ActuatorRequest ActuatorRequest::set_acceleration(int address, double percent) {
  ActuatorRequest r = set_speed(address, percent);
  r.command = ActuatorCommand::set_acceleration;
  return r;
}

ActuatorRequest ActuatorRequest::move_to(int address, std::string_view state, const Pose& coordinates,
                                         ActuatorCommand how) {
  ActuatorRequest r;
  r.address = address;
  r.command = how;
  r.pose = coordinates;
  r.state = state;
  return r;
}

ActuatorRequest ActuatorRequest::define_state(int address, std::string_view state) {
  ActuatorRequest r;
  r.address = address;
  r.command = ActuatorCommand::define_state;
  r.state = state;
  return r;
}

ActuatorRequest ActuatorRequest::move_by(int address, const Correction& correction) {
  ActuatorRequest r;
  r.address = address;
  r.command = ActuatorCommand::move_by;
  r.correction = correction;
  return r;
}

ActuatorRequest ActuatorRequest::shift_state(int address, std::string_view state,
                                             const Correction& correction) {
  ActuatorRequest r = move_by(address, correction);
  r.command = ActuatorCommand::shift_state;
  r.state = state;
  return r;
}

ActuatorRequest ActuatorRequest::report_pose(int address) {
  return simple(address, ActuatorCommand::report_pose);
}

ActuatorRequest ActuatorRequest::report_state(int address, std::string_view state) {
  ActuatorRequest r = simple(address, ActuatorCommand::report_state);
  r.state = state;
  return r;
}

ActuatorRequest ActuatorRequest::simple(int address, ActuatorCommand command) {
  ActuatorRequest r;
  r.address = address;
  r.command = command;
  return r;
}

ActuatorRequest ActuatorRequest::set_output(int address, int channel, bool on) {
  ActuatorRequest r = simple(address, ActuatorCommand::set_output);
  r.channel = channel;
  r.value = on ? 1.0 : 0.0;
  return r;
}

ActuatorRequest ActuatorRequest::read_level(int address, int channel) {
  ActuatorRequest r = simple(address, ActuatorCommand::read_level);
  r.channel = channel;
  return r;
}

std::string describe(std::string_view actuator, const ActuatorRequest& request) {
  std::string text =
      fmt::format("{} (address {}): {}", actuator, request.address, command_text(request.command));
  switch (request.command) {
    case ActuatorCommand::set_speed:
    case ActuatorCommand::set_acceleration:
      text += fmt::format(" {}", readable_number(request.value));
      break;
    case ActuatorCommand::move_to_state:
    case ActuatorCommand::move_to_state_joint:
    case ActuatorCommand::move_to_state_line:
      if (!request.state.empty()) text += fmt::format(" {}", request.state);
      text += fmt::format(" {}", pose_text(request.pose));
      break;
    case ActuatorCommand::define_state:
    case ActuatorCommand::report_state:
      text += fmt::format(" {}", request.state);
      break;
    case ActuatorCommand::move_by:
      text += fmt::format(" {}", correction_text(request.correction));
      break;
    case ActuatorCommand::shift_state:
      text += fmt::format(" {} {}", request.state, correction_text(request.correction));
      break;
    case ActuatorCommand::set_output:
      text += fmt::format(" bit {} {}", request.channel, request.value != 0.0 ? "ON" : "OFF");
      break;
    case ActuatorCommand::read_level:
      text += fmt::format(" bit {}", request.channel);
      break;
    default:
      break;
  }
  return text;
}

std::string describe(std::string_view sensor, const SensorRequest& request) {
  return fmt::format("{} (address {}, activation {}): reading", sensor, request.address, request.activation);
}

std::string DeviceFault::message() const {
  const std::string who =
      is_sensor ? fmt::format("sensor `{}` (address {}, activation {})", device, address, activation)
                : fmt::format("{} `{}` (address {})", is_io ? "I/O device" : "actuator", device, address);
  switch (kind) {
    case Kind::terminator:
      return fmt::format("{} answered terminator {}{} instead of {}", who, code, code_words(code),
                         device_success);
    case Kind::attribute_count:
      return fmt::format("{} sent {} attribute value{} but its definition has {}: the slave is out of step",
                         who, received, received == 1 ? "" : "s", expected);
    case Kind::range:
      return fmt::format("{}: attribute `{}` read {}, outside its permitted range {} to {}", who, attribute,
                         reading, low, high);
    case Kind::actuator_code:
      return fmt::format("{} answered code {}{} to command {} instead of {}", who, code, code_words(code),
                         command, device_success);
    case Kind::not_finite:
      return fmt::format("{}: command {} was not sent: {} is not finite", who, command, request);
    case Kind::beyond_limit:
      return fmt::format(
          "{}: command {} was not sent: {} is beyond 1e6 in magnitude (mm, degrees), "
          "where no cell reaches",
          who, command, request);
    case Kind::out_of_reach:
      return fmt::format(
          "{}: command {} was not sent: {} is outside its reach in {}: {} mm, where it reaches {} "
          "to {} mm (its `reach {}` line)",
          who, command, request, attribute, readable_number(reading), readable_number(low),
          readable_number(high), attribute);
    case Kind::no_reply:
      return fmt::format("{} did not answer {} within its time limit: its slave is lost or too slow", who,
                         is_sensor ? "a reading" : "command " + command);
    case Kind::bus:
      return bus_message(who, is_sensor ? "a reading" : "command " + command, code);
    case Kind::switched_off:
      return fmt::format("sensor `{}` is switched off ({}): nothing reads it until `SENSOR {} ON`", device,
                         request, device);
  }
  return who;
}

DeviceError::DeviceError(DeviceFault fault) : std::runtime_error(fault.message()), fault_(std::move(fault)) {}

void throw_sensor_reply_fault(const SensorReply& reply, const SensorIdentity& sensor,
                              std::size_t expected_count) {
  DeviceFault fault;
  fault.is_sensor = true;
  fault.device = std::string(sensor.name);
  fault.address = sensor.address;
  fault.activation = sensor.activation;
  fault.command = "reading";
  if (reply.terminator == device_code::no_reply) {
    fault.kind = DeviceFault::Kind::no_reply;
  } else if (device_code::is_bus_fault(reply.terminator)) {
    fault.kind = DeviceFault::Kind::bus;
    fault.code = reply.terminator;
  } else if (reply.terminator != device_success) {
    fault.kind = DeviceFault::Kind::terminator;
    fault.code = reply.terminator;
  } else {
    fault.kind = DeviceFault::Kind::attribute_count;
    fault.expected = expected_count;
    fault.received = reply.count;
  }
  throw DeviceError(std::move(fault));
}

void throw_range_fault(const SensorIdentity& sensor, std::string_view attribute, double reading, double low,
                       double high) {
  DeviceFault fault;
  fault.kind = DeviceFault::Kind::range;
  fault.is_sensor = true;
  fault.device = std::string(sensor.name);
  fault.address = sensor.address;
  fault.activation = sensor.activation;
  fault.command = "reading";
  fault.attribute = std::string(attribute);
  fault.reading = reading;
  fault.low = low;
  fault.high = high;
  throw DeviceError(std::move(fault));
}

bool is_finite(const ActuatorRequest& request) {
  switch (request.command) {
    case ActuatorCommand::set_speed:
    case ActuatorCommand::set_acceleration:
      return std::isfinite(request.value);
    case ActuatorCommand::move_to_state:
    case ActuatorCommand::move_to_state_joint:
    case ActuatorCommand::move_to_state_line:
      return request.pose.vector().allFinite();
    case ActuatorCommand::move_by:
    case ActuatorCommand::shift_state:
      return request.correction.vector().allFinite();
    case ActuatorCommand::set_output:
      return std::isfinite(request.value);
    default:
      return true;
  }
}

namespace {

bool within_limit(double value) { return std::abs(value) <= target_limit; }
bool within_limit(const Vector6& v) { return v.cwiseAbs().maxCoeff() <= target_limit; }

}  // namespace

bool is_sendable(const ActuatorRequest& request) {
  if (!is_finite(request)) return false;
  switch (request.command) {
    case ActuatorCommand::set_speed:
    case ActuatorCommand::set_acceleration:
    case ActuatorCommand::set_output:
      return within_limit(request.value);
    case ActuatorCommand::move_to_state:
    case ActuatorCommand::move_to_state_joint:
    case ActuatorCommand::move_to_state_line:
      return within_limit(request.pose.vector());
    case ActuatorCommand::move_by:
    case ActuatorCommand::shift_state:
      return within_limit(request.correction.vector());
    default:
      return true;
  }
}

void check_reach(const ActuatorRequest& request, const ActuatorIdentity& actuator, const Reach& reach,
                 const Eigen::Vector3d& from) {
  if (!is_sendable(request)) throw_not_finite_request(request, actuator);
  Eigen::Vector3d target;
  switch (request.command) {
    case ActuatorCommand::move_to_state:
    case ActuatorCommand::move_to_state_joint:
    case ActuatorCommand::move_to_state_line:
      target = request.pose.translation();
      break;
    case ActuatorCommand::move_by:
      target = from + request.correction.translation;
      break;
    default:
      return;
  }
  for (int axis = 0; axis < 3; ++axis) {
    if (reach.within(axis, target[axis])) continue;
    constexpr const char* names[] = {"x", "y", "z"};
    DeviceFault fault;
    fault.kind = DeviceFault::Kind::out_of_reach;
    fault.is_sensor = false;
    fault.device = std::string(actuator.name);
    fault.address = actuator.address;
    fault.command = command_text(request.command);
    fault.attribute = names[axis];
    fault.reading = target[axis];
    fault.low = reach.low[static_cast<std::size_t>(axis)];
    fault.high = reach.high[static_cast<std::size_t>(axis)];
    const auto xyz = [](const Eigen::Vector3d& p) {
      return fmt::format("({}, {}, {})", readable_number(p[0]), readable_number(p[1]), readable_number(p[2]));
    };
    if (request.command == ActuatorCommand::move_by) {
      fault.request = fmt::format("its target {} (the correction {} from {})", xyz(target),
                                  correction_text(request.correction), xyz(from));
    } else {
      fault.request =
          fmt::format("its target {}{}", request.state.empty() ? "" : fmt::format("`{}` ", request.state),
                      pose_text(request.pose));
    }
    throw DeviceError(std::move(fault));
  }
}

void throw_not_finite_request(const ActuatorRequest& request, const ActuatorIdentity& actuator) {
  DeviceFault fault;
  fault.kind = is_finite(request) ? DeviceFault::Kind::beyond_limit : DeviceFault::Kind::not_finite;
  fault.is_sensor = false;
  fault.device = std::string(actuator.name);
  fault.address = actuator.address;
  fault.command = command_text(request.command);
  switch (request.command) {
    case ActuatorCommand::set_speed:
    case ActuatorCommand::set_acceleration:
      fault.request = fmt::format("its value {}", request.value);
      break;
    case ActuatorCommand::move_by:
    case ActuatorCommand::shift_state:
      fault.request = fmt::format("its correction {}", correction_text(request.correction));
      break;
    default:
      fault.request = fmt::format("its pose {}", pose_text(request.pose));
      break;
  }
  throw DeviceError(std::move(fault));
}

void throw_actuator_fault(const ActuatorReply& reply, const ActuatorIdentity& actuator,
                          ActuatorCommand command) {
  DeviceFault fault;
  fault.kind = reply.code == device_code::no_reply     ? DeviceFault::Kind::no_reply
               : device_code::is_bus_fault(reply.code) ? DeviceFault::Kind::bus
                                                       : DeviceFault::Kind::actuator_code;
  fault.is_sensor = false;
  fault.is_io = actuator.is_io;
  fault.device = std::string(actuator.name);
  fault.address = actuator.address;
  fault.command = command_text(command);
  fault.code = reply.code;
  throw DeviceError(std::move(fault));
}

}  // namespace slp
