#pragma once
// The device interface: the slave protocol of the work cell (concepts.md) as the servo engine sees
// it. The simulated cell (simulated_cell.hpp) is one implementation, a bus driver would be another;
// the engine cannot tell which it talks to. Everything a slave can do wrong reaches the engine as a
// DeviceError whose message names the device, the command and the code (model.md §11).
//
// Requests and replies are plain values with no heap storage, so that a feedback iteration (one
// reading, one relative move) allocates nothing.

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

#include "runtime/actuator.hpp"
#include "runtime/correction.hpp"
#include "runtime/pose.hpp"

namespace slp {

// The terminator of a valid sensor reply and the acknowledgement of a carried-out command.
inline constexpr int device_success = 99;

// The codes the simulated slaves answer with instead of 99 (docs/simulation.md). A real slave may
// send any other number; describe_device_code() names these and calls the rest "unknown".
namespace device_code {
inline constexpr int no_such_device = 1;   // nothing answers at that address (and activation)
inline constexpr int sensor_failure = 2;   // the sensor produced no reading (`SIMULATE FAILURE`)
inline constexpr int unknown_command = 3;  // a command code outside 1–13
inline constexpr int bad_argument = 4;   // a speed or acceleration outside 0–100, a pose that is not finite
inline constexpr int unknown_state = 5;  // command 6 or 8 for a state the controller does not hold
inline constexpr int stopped = 6;        // a motion after an emergency stop, before initialise (11)
inline constexpr int zero_speed = 7;     // a motion to a state with the speed set to 0
inline constexpr int held =
    8;  // another run holds the cell (a slave's hold, docs/devices.md "One run at a time")
// No slave sends these: a bus driver (bus/dds_cell.hpp) answers them for what went wrong on the bus
// (docs/devices.md, "Faults"). Codes on the wire are 1–255; a negative code is always the driver's.
inline constexpr int no_reply = -1;           // no reply within the command's time limit
inline constexpr int slave_lost = -2;         // the slave lost liveliness (no sign of life within its lease)
inline constexpr int too_many_values = -3;    // a malformed sample: an attribute count above 16
inline constexpr int code_out_of_range = -4;  // a malformed sample: a terminator or code outside 1–255
inline constexpr int value_not_finite = -5;   // a malformed sample: a value or pose that is not finite
inline constexpr int wrong_seq = -6;          // only replies carrying a sequence number never sent came back
inline constexpr int stale_sample = -7;   // a streamed sensor's latest sample is older than its maximum age
inline constexpr int future_sample = -8;  // a streamed sensor's samples all stamped in the future
inline constexpr int permissions_expired = -9;  // this run's own DDS Security permissions expired meanwhile
// Whether `code` is one of the bus driver's (negative), not a slave's.
inline constexpr bool is_bus_fault(int code) { return code < 0; }
}  // namespace device_code

// Words for a reply code: "success", "sensor failure", ..., "unknown code".
std::string_view describe_device_code(int code);

// ---------------------------------------------------------------------------------------------
// Sensors

// The most attribute values one reply can carry. A sensor definition with more attributes cannot
// be read through this interface (the engine reports it as a synchronisation error).
inline constexpr std::size_t max_sensor_attributes = 16;

// One request asks the sensor's slave for one reading.
struct SensorRequest {
  int address = 0;     // bus address, 0–255
  int activation = 0;  // the code that asks the slave for this sensor's reading
};

// The slave's answer: the attribute count it sends, the values in definition order (sensor
// units), and the terminator (99, or an error code with no meaningful values).
struct SensorReply {
  std::size_t count = 0;
  std::array<double, max_sensor_attributes> values{};
  int terminator = device_success;
};

// ---------------------------------------------------------------------------------------------
// Actuators

// The generic commands every actuator accepts (concepts.md), by their code on the bus.
enum class ActuatorCommand : int {
  set_speed = 1,            // value: percent 0–100 of the actuator's maximum speed
  set_acceleration = 2,     // value: percent 0–100
  move_to_state = 3,        // pose: the state's coordinates; state: its name
  define_state = 4,         // state: the name the current position is stored under; replies the pose
  move_by = 5,              // correction: world frame, referred to the actuator's origin (model.md §1)
  shift_state = 6,          // state, correction: X_state ← X_state + correction in the controller
  report_pose = 7,          // replies the current pose
  report_state = 8,         // state: replies the coordinates the controller holds for it
  move_to_state_joint = 9,  // as 3, joint-interpolated
  move_to_state_line = 10,  // as 3, in a straight line
  initialise = 11,
  halt = 12,            // controlled stop
  emergency_stop = 13,  // immediate stop; motions are refused until `initialise`
  // The digital I/O commands (docs/devices.md, "Digital I/O"): to the slave of an I/O device, or
  // of an actuator for the I/O on its tool, at the address the installed task gives the channel.
  set_output = 14,  // channel: the bit; value: the level, 1 on or 0 off
  read_level = 15,  // channel: the bit; replies its level (an input's, or an output's as last set)
};

// "set speed", "move to a state", ...: the words a message uses for a command.
std::string_view to_string(ActuatorCommand command);
// Whether the command moves the arm (3, 5, 9, 10): such a command has the motion time limit, and
// `--step` asks before it.
bool is_motion(ActuatorCommand command);

// One command to an actuator's slave. Only the fields a command uses are read.
//
// How a state is named on the bus: the engine holds the estimates, so every move to a state
// (3, 9, 10) carries the coordinates to go to (the current estimate, a working copy while
// indexing, `STATE.INT` for a departure point) and the state's name. The controller keeps the
// coordinates under that name (what command 8 reports and command 6 shifts); an empty name is a
// point that is no state (an intermediate point, a node of a straight line). `state` is a view:
// the caller keeps the name alive for the duration of the call.
struct ActuatorRequest {
  int address = 0;  // bus address, 0–255
  ActuatorCommand command = ActuatorCommand::report_pose;
  double value = 0.0;      // 1, 2: percent
  Pose pose;               // 3, 9, 10: where to go (actuator frame)
  Correction correction;   // 5, 6: mm and degrees, world frame
  std::string_view state;  // 3, 4, 6, 8, 9, 10
  int channel = 0;         // 14, 15: the bit of the I/O device, 0–255

  static ActuatorRequest set_speed(int address, double percent);
  static ActuatorRequest set_acceleration(int address, double percent);
  static ActuatorRequest move_to(int address, std::string_view state, const Pose& coordinates,
                                 ActuatorCommand how = ActuatorCommand::move_to_state);
  static ActuatorRequest define_state(int address, std::string_view state);
  static ActuatorRequest move_by(int address, const Correction& correction);
  static ActuatorRequest shift_state(int address, std::string_view state, const Correction& correction);
  static ActuatorRequest report_pose(int address);
  static ActuatorRequest report_state(int address, std::string_view state);
  static ActuatorRequest simple(int address, ActuatorCommand command);  // 11, 12, 13
  static ActuatorRequest set_output(int address, int channel, bool on);
  static ActuatorRequest read_level(int address, int channel);
};

// The acknowledgement: 99 or an error code; for 4, 7 and 8 the pose; for 15 the level.
struct ActuatorReply {
  int code = device_success;
  Pose pose;
  int level = 0;  // 15: 1 on, 0 off
};

// "puma (address 80): 3 move to a state START (450, 0, 150, 0, 0, 0)": a request in words, for
// `--verbose` and `--dry-run`. The actuator's name is the caller's.
std::string describe(std::string_view actuator, const ActuatorRequest& request);
std::string describe(std::string_view sensor, const SensorRequest& request);

// ---------------------------------------------------------------------------------------------
// The devices

// The cell's slaves as the engine talks to them: one call per bus transaction. Implementations
// answer faults with codes, never by throwing; the engine turns them into DeviceErrors with the
// checks below.
class Devices {
 public:
  virtual ~Devices() = default;
  virtual SensorReply read(const SensorRequest& request) = 0;
  virtual ActuatorReply command(const ActuatorRequest& request) = 0;
};

// ---------------------------------------------------------------------------------------------
// Faults

// Who a fault is about, as the engine knows it from the definitions.
struct SensorIdentity {
  std::string_view name;
  int address = 0;
  int activation = 0;
};

struct ActuatorIdentity {
  std::string_view name;
  int address = 0;
  bool is_io = false;  // an I/O device (commands 14 and 15): messages call it so
};

// A fault a slave showed, with everything its message needs.
struct DeviceFault {
  enum class Kind {
    terminator,       // a sensor reply ended with `code` instead of 99
    attribute_count,  // a sensor reply carried `received` values, the definition has `expected`
    range,            // an attribute read `reading`, outside [low, high]
    actuator_code,    // an actuator answered `command` with `code` instead of 99
    not_finite,       // a request to an actuator with a value that is not finite: never sent
    beyond_limit,     // a request to an actuator with a value beyond target_limit: never sent
    out_of_reach,     // a motion whose target is outside the actuator's reach (`attribute`: the
                      // axis, `reading` its value, `low` to `high` the reach): never sent
    no_reply,         // the bus carried no reply to `command` within its time limit
    bus,              // the bus driver's `code` (device_code::slave_lost, ...): lost, malformed, stale
    switched_off,     // a sensor the program switched off (`SENSOR s OFF`, `request`: where): never asked
  };

  Kind kind = Kind::terminator;
  bool is_sensor = true;
  bool is_io = false;  // an I/O device's slave (commands 14 and 15), not an actuator's
  std::string device;  // the sensor's, actuator's or I/O device's name
  int address = 0;
  int activation = 0;   // sensors only
  std::string command;  // "reading", or the actuator command as "3 (move to a state)"
  int code = device_success;
  std::size_t expected = 0, received = 0;  // attribute_count
  std::string attribute;                   // range
  double reading = 0.0, low = 0.0, high = 0.0;
  std::string request;  // not_finite, beyond_limit, out_of_reach: "its value nan", "its pose (inf, 0, ...)"

  // The message in words, e.g. "sensor `camera` (address 83, activation 10) answered terminator 2
  // (sensor failure) instead of 99"; a code this interface does not know is given as the number.
  std::string message() const;
};

// The exception the engine raises for a DeviceFault (model.md §11: the run is aborted, every
// actuator halted, and this message is shown).
class DeviceError : public std::runtime_error {
 public:
  explicit DeviceError(DeviceFault fault);
  const DeviceFault& fault() const { return fault_; }

 private:
  DeviceFault fault_;
};

// Thrown by the checks below; out of line so that the checks stay small on the hot path.
[[noreturn]] void throw_sensor_reply_fault(const SensorReply& reply, const SensorIdentity& sensor,
                                           std::size_t expected_count);
[[noreturn]] void throw_range_fault(const SensorIdentity& sensor, std::string_view attribute, double reading,
                                    double low, double high);
[[noreturn]] void throw_actuator_fault(const ActuatorReply& reply, const ActuatorIdentity& actuator,
                                       ActuatorCommand command);

// model.md §11, synchronisation: the terminator must be 99 (checked first: a failed slave sends no
// values) and the count must equal the definition's. Throws DeviceError otherwise.
inline void check_sensor_reply(const SensorReply& reply, const SensorIdentity& sensor,
                               std::size_t expected_count) {
  if (reply.terminator != device_success || reply.count != expected_count) {
    throw_sensor_reply_fault(reply, sensor, expected_count);
  }
}

// model.md §11, range: a reading outside [low, high] (bounds included) throws DeviceError.
inline void check_reading_range(const SensorIdentity& sensor, std::string_view attribute, double reading,
                                double low, double high) {
  if (!(reading >= low && reading <= high)) throw_range_fault(sensor, attribute, reading, low, high);
}

// Throws DeviceError for a request that is_sendable() refuses: kind not_finite, or beyond_limit.
[[noreturn]] void throw_not_finite_request(const ActuatorRequest& request, const ActuatorIdentity& actuator);

// Whether every number the request carries for its command (the value of 1 and 2, the pose of 3,
// 9 and 10, the correction of 5 and 6) is finite.
bool is_finite(const ActuatorRequest& request);

// The largest magnitude of a number a command may carry (mm, degrees, percent): a kilometre in mm,
// which no cell comes near (docs/devices.md, "What the bus guarantees"). A larger one is a target
// no arm can go to, from an edited learned model or a program's arithmetic, and is never sent;
// a slave refuses it too (code 4).
inline constexpr double target_limit = 1e6;

// Whether every number the request carries for its command is finite and within target_limit.
bool is_sendable(const ActuatorRequest& request);

// The one way the engine sends an actuator command, and the last line of defence before the bus:
// a request carrying a number that is not finite (nan, inf) or beyond target_limit is never sent;
// it throws DeviceError (kind not_finite or beyond_limit) instead. Otherwise
// `devices.command(request)`, whose reply is returned as is.
inline ActuatorReply send_command(Devices& devices, const ActuatorRequest& request,
                                  const ActuatorIdentity& actuator) {
  if (!is_sendable(request)) throw_not_finite_request(request, actuator);
  return devices.command(request);
}

// docs/definitions.md, "Reach": the target of a motion (3, 9, 10: its pose; 5: `from`, where the
// actuator stands, moved by the correction's translation) checked against the actuator's reach;
// throws DeviceError (kind out_of_reach) naming the first axis outside it, or what
// send_command() throws for a request it refuses. Any other command passes.
void check_reach(const ActuatorRequest& request, const ActuatorIdentity& actuator, const Reach& reach,
                 const Eigen::Vector3d& from);

// An actuator's acknowledgement must be 99. Throws DeviceError otherwise.
inline void check_actuator_reply(const ActuatorReply& reply, const ActuatorIdentity& actuator,
                                 ActuatorCommand command) {
  if (reply.code != device_success) throw_actuator_fault(reply, actuator, command);
}

}  // namespace slp
