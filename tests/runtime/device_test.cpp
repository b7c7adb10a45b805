#include "runtime/device.hpp"

#include <limits>

#include <catch2/catch.hpp>

namespace slp {
namespace {

const SensorIdentity camera{"camera", 83, 10};
const ActuatorIdentity puma{"puma", 80};

SensorReply reply_with(std::size_t count, int terminator) {
  SensorReply reply;
  reply.count = count;
  reply.terminator = terminator;
  return reply;
}

std::string message_of_sensor_check(const SensorReply& reply, std::size_t expected) {
  try {
    check_sensor_reply(reply, camera, expected);
  } catch (const DeviceError& error) {
    return error.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("a valid sensor reply passes the synchronisation check", "[device]") {
  CHECK_NOTHROW(check_sensor_reply(reply_with(2, device_success), camera, 2));
}

TEST_CASE("a terminator other than 99 names the sensor, its address and the code", "[device]") {
  CHECK(message_of_sensor_check(reply_with(0, 7), 2) ==
        "sensor `camera` (address 83, activation 10) answered terminator 7 (speed is zero) instead of 99");
  CHECK(message_of_sensor_check(reply_with(0, 42), 2) ==
        "sensor `camera` (address 83, activation 10) answered terminator 42 instead of 99");
  try {
    check_sensor_reply(reply_with(0, device_code::sensor_failure), camera, 2);
    FAIL("no error");
  } catch (const DeviceError& error) {
    CHECK(error.fault().kind == DeviceFault::Kind::terminator);
    CHECK(error.fault().code == device_code::sensor_failure);
    CHECK(error.fault().device == "camera");
    CHECK(error.fault().command == "reading");
  }
}

TEST_CASE("a wrong attribute count is a synchronisation error with both counts", "[device]") {
  CHECK(message_of_sensor_check(reply_with(3, device_success), 2) ==
        "sensor `camera` (address 83, activation 10) sent 3 attribute values but its definition has 2: the "
        "slave is out of step");
  CHECK(message_of_sensor_check(reply_with(1, device_success), 2) ==
        "sensor `camera` (address 83, activation 10) sent 1 attribute value but its definition has 2: the "
        "slave is out of step");
}

TEST_CASE("the range check includes its bounds and names the attribute", "[device]") {
  CHECK_NOTHROW(check_reading_range(camera, "btow", 1, 1, 255));
  CHECK_NOTHROW(check_reading_range(camera, "btow", 255, 1, 255));
  CHECK_THROWS_WITH(check_reading_range(camera, "btow", 0, 1, 255),
                    "sensor `camera` (address 83, activation 10): attribute `btow` read 0, outside its "
                    "permitted range 1 to 255");
  CHECK_THROWS_AS(check_reading_range(camera, "btow", 256, 1, 255), DeviceError);
}

TEST_CASE("an actuator code other than 99 names the actuator and the command", "[device]") {
  ActuatorReply reply;
  CHECK_NOTHROW(check_actuator_reply(reply, puma, ActuatorCommand::move_by));
  reply.code = device_code::stopped;
  CHECK_THROWS_WITH(
      check_actuator_reply(reply, puma, ActuatorCommand::move_to_state),
      "actuator `puma` (address 80) answered code 6 (stopped by an emergency stop) to command 3 "
      "(move to a state) instead of 99");
}

TEST_CASE("requests are built with their command codes and described in words", "[device]") {
  const ActuatorRequest speed = ActuatorRequest::set_speed(80, 25);
  CHECK(static_cast<int>(speed.command) == 1);
  CHECK(speed.value == 25);
  CHECK(describe("puma", speed) == "puma (address 80): 1 (set speed) 25");

  const ActuatorRequest move = ActuatorRequest::move_to(80, "START", Pose(450, 0, 150, 0, 0, 0));
  CHECK(static_cast<int>(move.command) == 3);
  CHECK(describe("puma", move) == "puma (address 80): 3 (move to a state) START (450, 0, 150, 0, 0, 0)");

  const ActuatorRequest line =
      ActuatorRequest::move_to(80, "", Pose(1, 2, 3, 0, 0, 0), ActuatorCommand::move_to_state_line);
  CHECK(describe("puma", line) ==
        "puma (address 80): 10 (move to a state in a straight line) (1, 2, 3, 0, 0, 0)");

  const ActuatorRequest by = ActuatorRequest::move_by(80, Correction(Vector6{0.5, 0, 0, 0, 0, -1}));
  CHECK(static_cast<int>(by.command) == 5);
  CHECK(describe("puma", by) == "puma (address 80): 5 (move relative by a correction) (0.5, 0, 0, 0, 0, -1)");

  // For people: six significant digits, no residue, a turning pose with its roll-pitch-yaw.
  CHECK(describe("puma", ActuatorRequest::set_speed(80, 100.0 / 6)) ==
        "puma (address 80): 1 (set speed) 16.6667");
  CHECK(describe("puma", ActuatorRequest::move_to(80, "", Pose(449.4958860759494, 0, 170, -90, 1, 90))) ==
        "puma (address 80): 3 (move to a state) (449.496, 0, 170, -90, 1, 90) rpy (1, 0, 0)");
  CHECK(describe("puma",
                 ActuatorRequest::move_by(80, Correction(Vector6{1.4999998387501785, 0, 0, 0, 0, 0}))) ==
        "puma (address 80): 5 (move relative by a correction) (1.5, 0, 0, 0, 0, 0)");

  CHECK(static_cast<int>(ActuatorRequest::shift_state(80, "END", Correction()).command) == 6);
  CHECK(static_cast<int>(ActuatorRequest::report_pose(80).command) == 7);
  CHECK(describe("puma", ActuatorRequest::report_state(80, "END")) ==
        "puma (address 80): 8 (report a state's coordinates) END");
  CHECK(describe("puma", ActuatorRequest::simple(80, ActuatorCommand::emergency_stop)) ==
        "puma (address 80): 13 (emergency stop)");
  CHECK(describe("camera", SensorRequest{83, 10}) == "camera (address 83, activation 10): reading");
}

TEST_CASE("every command code has words", "[device]") {
  for (int code = 1; code <= 13; ++code) {
    CHECK(to_string(static_cast<ActuatorCommand>(code)) != "unknown command");
  }
  CHECK(describe_device_code(99) == "success");
  CHECK(describe_device_code(1234) == "unknown code");
}

}  // namespace slp

namespace slp {
namespace {

// Counts what reaches it: the guard must stop a request before it does.
class CountingDevices final : public Devices {
 public:
  int commands = 0;
  SensorReply read(const SensorRequest&) override { return {}; }
  ActuatorReply command(const ActuatorRequest&) override {
    ++commands;
    return {};
  }
};

std::string message_of_send(CountingDevices& devices, const ActuatorRequest& request) {
  try {
    send_command(devices, request, puma);
  } catch (const DeviceError& error) {
    CHECK(error.fault().kind == DeviceFault::Kind::not_finite);
    return error.what();
  }
  return "sent";
}

}  // namespace

TEST_CASE("a command carrying a number that is not finite is refused and never sent", "[device]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  CountingDevices devices;
  CHECK(message_of_send(devices, ActuatorRequest::set_speed(80, nan)) ==
        "actuator `puma` (address 80): command 1 (set speed) was not sent: its value nan is not finite");
  CHECK(message_of_send(devices, ActuatorRequest::set_acceleration(80, -inf)) ==
        "actuator `puma` (address 80): command 2 (set acceleration) was not sent: its value -inf is not "
        "finite");
  CHECK(message_of_send(devices, ActuatorRequest::move_to(80, "START", Pose(450, 0, inf, 0, 0, 0))) ==
        "actuator `puma` (address 80): command 3 (move to a state) was not sent: its pose (450, 0, inf, 0, "
        "0, 0) "
        "is not finite");
  CHECK(
      message_of_send(devices, ActuatorRequest::move_to(80, {}, Pose(nan, 0, 0, 0, 0, 0),
                                                        ActuatorCommand::move_to_state_line)) ==
      "actuator `puma` (address 80): command 10 (move to a state in a straight line) was not sent: its pose "
      "(nan, 0, 0, 0, 0, 0) is not finite");
  Correction bad;
  bad.translation = Eigen::Vector3d(0, nan, 0);
  CHECK(
      message_of_send(devices, ActuatorRequest::move_by(80, bad)) ==
      "actuator `puma` (address 80): command 5 (move relative by a correction) was not sent: its correction "
      "(0, nan, 0, 0, 0, 0) is not finite");
  CHECK(
      message_of_send(devices, ActuatorRequest::shift_state(80, "START", bad)) ==
      "actuator `puma` (address 80): command 6 (shift a state by a correction) was not sent: its correction "
      "(0, nan, 0, 0, 0, 0) is not finite");
  CHECK(devices.commands == 0);
  // Finite requests, and those that carry no number (a stop), go through.
  CHECK(message_of_send(devices, ActuatorRequest::set_speed(80, 50)) == "sent");
  CHECK(message_of_send(devices, ActuatorRequest::move_to(80, "START", Pose(450, 0, 150, 0, 0, 0))) ==
        "sent");
  CHECK(message_of_send(devices, ActuatorRequest::simple(80, ActuatorCommand::halt)) == "sent");
  CHECK(devices.commands == 3);
}

TEST_CASE("no reply within the time limit is a device fault of its own, for sensors and actuators",
          "[device]") {
  try {
    check_sensor_reply(reply_with(0, device_code::no_reply), camera, 2);
    FAIL("no error");
  } catch (const DeviceError& error) {
    CHECK(error.fault().kind == DeviceFault::Kind::no_reply);
    CHECK(std::string(error.what()) ==
          "sensor `camera` (address 83, activation 10) did not answer a reading within its time limit: its "
          "slave is lost or too slow");
  }
  ActuatorReply reply;
  reply.code = device_code::no_reply;
  CHECK_THROWS_WITH(check_actuator_reply(reply, puma, ActuatorCommand::move_by),
                    "actuator `puma` (address 80) did not answer command 5 (move relative by a correction) "
                    "within its time limit: its slave is lost or too slow");
  CHECK(describe_device_code(device_code::no_reply) == "no reply within the time limit");
}

TEST_CASE("the bus driver's faults name the device, the command and the cause", "[device]") {
  const auto sensor_message = [](int code) {
    try {
      check_sensor_reply(reply_with(0, code), camera, 2);
    } catch (const DeviceError& error) {
      CHECK(error.fault().kind == DeviceFault::Kind::bus);
      return std::string(error.what());
    }
    return std::string("no error");
  };
  const std::string who = "sensor `camera` (address 83, activation 10)";
  CHECK(sensor_message(device_code::slave_lost) ==
        who + " did not answer a reading: its slave lost liveliness (no sign of life within its lease)");
  CHECK(sensor_message(device_code::too_many_values) ==
        who + " answered a reading with a malformed sample: an attribute count above 16");
  CHECK(sensor_message(device_code::code_out_of_range) ==
        who + " answered a reading with a malformed sample: a terminator outside 1 to 255");
  CHECK(sensor_message(device_code::value_not_finite) ==
        who + " answered a reading with a malformed sample: a value that is not finite");
  CHECK(sensor_message(device_code::wrong_seq) ==
        who + " answered a reading only with a sequence number it was never sent: its slave is out of step");
  CHECK(sensor_message(device_code::stale_sample) ==
        who +
            ": a reading found its latest streamed sample older than its maximum age: the stream is late or "
            "stopped");
  CHECK(sensor_message(device_code::future_sample) ==
        who +
            ": a reading found only streamed samples stamped in the future, which it refuses: the slave's "
            "clock is ahead of the run's, or another participant forges samples");
  ActuatorReply reply;
  reply.code = device_code::value_not_finite;
  CHECK_THROWS_WITH(
      check_actuator_reply(reply, puma, ActuatorCommand::report_pose),
      "actuator `puma` (address 80) answered command 7 (report the current pose) with a malformed "
      "sample: a pose that is not finite");
  reply.code = device_code::slave_lost;
  CHECK_THROWS_WITH(
      check_actuator_reply(reply, puma, ActuatorCommand::halt),
      "actuator `puma` (address 80) did not answer command 12 (halt): its slave lost liveliness (no "
      "sign of life within its lease)");
  CHECK(describe_device_code(device_code::stale_sample) == "streamed sample older than its maximum age");
  CHECK(describe_device_code(device_code::future_sample) == "streamed samples stamped in the future");
}

}  // namespace slp
