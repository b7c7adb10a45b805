// Every fault path of the engine (model.md §5, §11): the actuators are halted first (command 13
// when the fault came during motion, 12 otherwise), the error is typed and says what failed, and
// the learned model on disk is the one of the last completed cycle.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <catch2/catch.hpp>

#include "runtime/engine.hpp"
#include "tests/runtime/engine_test_support.hpp"

namespace slp {
namespace {

using test::FakeDevices;

std::string file_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The lay-out of every fault test: the line cell on the fake devices, the camera's edge at
// x = 100.5 (P is taught at 100), one good cycle written to a learned-model file.
struct FaultCell {
  InstalledTask task = test::line_task();
  StateTable states = test::line_states();
  FakeDevices devices;
  std::filesystem::path model_path;
  std::optional<Engine> engine;
  std::string model_after_cycle_1;
  test::Recorder recorder;

  explicit FaultCell(int iteration_limit = 100, const StopRequest* stop = nullptr,
                     Weighting weighting = Weighting::adaptive) {
    model_path = std::filesystem::temp_directory_path() /
                 ("slp_engine_faults_" + std::to_string(::getpid()) + ".model");
    FakeDevices::Attribute edge;
    edge.target = Eigen::Vector3d(100.5, 0, 50);
    devices.attributes.push_back(edge);
    EngineOptions options;
    options.learned_model = model_path;
    options.iteration_limit = iteration_limit;
    options.stop = stop;
    options.weighting = weighting;
    engine.emplace(task, states, devices, nullptr, options);
    engine->set_observer(&recorder);
    engine->begin_program_cycle(1);
    run_cycle();
    engine->end_program_cycle();
    model_after_cycle_1 = file_text(model_path);
    engine->begin_program_cycle(2);
  }
  ~FaultCell() { std::filesystem::remove(model_path); }

  const Actuator& arm() const { return *task.find_actuator("arm"); }
  const Sensor& cam() const { return *task.find_sensor("cam"); }
  State& P() { return *states.find("P"); }
  void run_cycle() {
    const ServoCondition condition{&cam(), 0, 128};
    engine->move_to(arm(), P(), std::span(&condition, 1));
  }

  // Both actuators were sent `stop` after the fault, and nothing after that.
  void check_halted(ActuatorCommand stop) const {
    const auto last = devices.last_commands(2);
    REQUIRE(last.size() == 2);
    CHECK(last[0] == stop);
    CHECK(last[1] == stop);
    CHECK(devices.commands[devices.commands.size() - 2].address == 20);
    CHECK(devices.commands[devices.commands.size() - 1].address == 21);
  }
  // The model file is still the one written after cycle 1, and it loads.
  void check_model_intact() {
    CHECK(file_text(model_path) == model_after_cycle_1);
    InstalledTask task2 = test::line_task();
    StateTable states2 = test::line_states();
    FakeDevices devices2;
    Engine resumed(task2, states2, devices2, nullptr);
    CHECK_NOTHROW(resumed.load_learned_model(model_path));
    CHECK(format_learned_model(resumed.learned_model()) == model_after_cycle_1);
  }
};

// A stop from outside that comes once `after` questions have been answered "go on" (after < 0:
// never), as a signal does in the middle of whatever the engine is doing.
class StopAfter final : public StopRequest {
 public:
  int after = -1;
  int signals = 1;  // two or more: an emergency
  mutable int asked = 0;

  int requested() const noexcept override { return after >= 0 && ++asked > after ? 15 : 0; }
  bool emergency() const noexcept override { return signals >= 2; }
  std::string reason() const override { return "interrupted by SIGTERM"; }
};

// The servo of the second cycle with the part 3.5 mm away, stopped after `after` questions.
StopError stop_in_servo(FaultCell& cell, StopAfter& stop, int after) {
  cell.devices.attributes[0].target.x() = 104;
  stop.after = after;
  try {
    cell.run_cycle();
  } catch (const StopError& error) {
    return error;
  }
  FAIL("the servo was not stopped");
  return StopError("", 0, false);
}

DeviceFault fault_of_servo(FaultCell& cell) {
  try {
    cell.run_cycle();
  } catch (const DeviceError& error) {
    return error.fault();
  }
  FAIL("the servo did not fail");
  return {};
}

}  // namespace

TEST_CASE("a sensor that does not answer halts the actuators and names the sensor", "[engine][fault]") {
  FaultCell cell;
  cell.devices.fault = [](SensorReply& reply, int) { reply.terminator = device_code::no_such_device; };
  try {
    cell.run_cycle();
    FAIL("no error");
  } catch (const DeviceError& error) {
    CHECK(error.fault().kind == DeviceFault::Kind::terminator);
    CHECK(std::string(error.what()) ==
          "sensor `cam` (address 10, activation 1) answered terminator 1 (no such device) instead of 99");
  }
  cell.check_halted(ActuatorCommand::emergency_stop);
  cell.check_model_intact();
}

TEST_CASE("a reply with the wrong attribute count halts the actuators", "[engine][fault]") {
  FaultCell cell;
  cell.devices.fault = [](SensorReply& reply, int) { reply.count = 2; };
  const DeviceFault fault = fault_of_servo(cell);
  CHECK(fault.kind == DeviceFault::Kind::attribute_count);
  CHECK(fault.device == "cam");
  CHECK(fault.expected == 1);
  CHECK(fault.received == 2);
  cell.check_halted(ActuatorCommand::emergency_stop);
  cell.check_model_intact();
}

TEST_CASE("a bad terminator halts the actuators and gives the code", "[engine][fault]") {
  FaultCell cell;
  cell.devices.fault = [](SensorReply& reply, int) { reply.terminator = 42; };
  const DeviceFault fault = fault_of_servo(cell);
  CHECK(fault.kind == DeviceFault::Kind::terminator);
  CHECK(fault.code == 42);
  cell.check_halted(ActuatorCommand::emergency_stop);
  cell.check_model_intact();
}

TEST_CASE("a reading outside the attribute's range is not chased", "[engine][fault]") {
  FaultCell cell;
  cell.devices.fault = [](SensorReply& reply, int) { reply.values[0] = 0; };  // no edge in view
  const int moves_before = cell.devices.count(ActuatorCommand::move_by);
  const DeviceFault fault = fault_of_servo(cell);
  CHECK(fault.kind == DeviceFault::Kind::range);
  CHECK(fault.attribute == "edge");
  CHECK(fault.reading == 0);
  CHECK(cell.devices.count(ActuatorCommand::move_by) == moves_before);  // nothing moved on it
  cell.check_halted(ActuatorCommand::emergency_stop);
  cell.check_model_intact();
}

TEST_CASE("a servo that does not converge stops at the iteration limit with a confidence alarm",
          "[engine][fault]") {
  FaultCell cell(10);
  // The part runs away as fast as the arm follows: the error never shrinks.
  cell.devices.fault = [](SensorReply& reply, int) { reply.values[0] = 128 - 50; };
  const int reads_before = cell.devices.reads;
  cell.run_cycle();
  // The first reading and one per iteration; the servo stopped at the limit and said so.
  CHECK(cell.devices.reads - reads_before == 11);
  std::vector<Alarm> told;
  for (const Alarm& a : cell.recorder.alarms) {
    if (a.kind == Alarm::Kind::confidence && a.program_cycle == 2) told.push_back(a);
  }
  REQUIRE(told.size() == 1);
  const Alarm& alarm = told.front();
  CHECK(alarm.value < 0.01);
  CHECK(alarm.message() ==
        fmt::format("servo of P with cam reached its iteration limit 10 with {:.1f} % confidence in x that "
                    "it is within tolerance (95 % asked)",
                    100 * alarm.value));
  REQUIRE(cell.recorder.records.back().confidence);
  CHECK(*cell.recorder.records.back().confidence == alarm.value);
}

TEST_CASE("a servo on a condition without a tolerance that is not met stops at the limit with a fault",
          "[engine][fault]") {
  FaultCell cell(10, nullptr, Weighting::unity);
  cell.devices.fault = [](SensorReply& reply, int) { reply.values[0] = 128 - 50; };
  const int moves_before = cell.devices.count(ActuatorCommand::move_by);
  try {
    cell.run_cycle();
    FAIL("no error");
  } catch (const ServoError& error) {
    CHECK(error.kind() == ServoError::Kind::not_converged);
    CHECK_THAT(error.what(),
               Catch::StartsWith("servo did not converge: `arm` at state `P` on 128 IN edge OF cam"));
    CHECK_THAT(error.what(),
               Catch::Contains("outside tolerance in x) after 10 iterations (the iteration limit)"));
  }
  CHECK(cell.devices.count(ActuatorCommand::move_by) - moves_before == 10);
  cell.check_halted(ActuatorCommand::emergency_stop);
  cell.check_model_intact();
}

TEST_CASE("a sensor that fails in the middle of a servo halts the actuators", "[engine][fault]") {
  FaultCell cell;
  cell.devices.attributes[0].target.x() = 104;
  const int reads_before = cell.devices.reads;
  const int moves_before = cell.devices.count(ActuatorCommand::move_by);
  cell.devices.fault = [reads_before](SensorReply& reply, int read) {
    if (read == reads_before + 2) reply.terminator = device_code::sensor_failure;
  };
  const DeviceFault fault = fault_of_servo(cell);
  CHECK(fault.kind == DeviceFault::Kind::terminator);
  CHECK(fault.code == device_code::sensor_failure);
  CHECK(cell.devices.count(ActuatorCommand::move_by) - moves_before == 1);  // it was moving
  cell.check_halted(ActuatorCommand::emergency_stop);
  cell.check_model_intact();
}

TEST_CASE("an actuator that refuses a move halts every actuator", "[engine][fault]") {
  FaultCell cell;
  cell.devices.actuator_fault = [](const ActuatorRequest& request) {
    return request.command == ActuatorCommand::move_to_state ? device_code::stopped : device_success;
  };
  const ServoCondition condition{&cell.cam(), 0, 128};
  try {
    cell.engine->move_to(cell.arm(), *cell.states.find("Q"), std::span(&condition, 1));
    FAIL("no error");
  } catch (const DeviceError& error) {
    CHECK(error.fault().kind == DeviceFault::Kind::actuator_code);
    CHECK(error.fault().device == "arm");
    CHECK(error.fault().code == device_code::stopped);
  }
  cell.check_halted(ActuatorCommand::emergency_stop);
  cell.check_model_intact();
}

TEST_CASE("a failed reading outside motion halts the actuators with a controlled stop", "[engine][fault]") {
  FaultCell cell;
  cell.devices.fault = [](SensorReply& reply, int) { reply.terminator = device_code::sensor_failure; };
  CHECK_THROWS_AS(cell.engine->read(cell.cam(), 0), DeviceError);
  cell.check_halted(ActuatorCommand::halt);
  CHECK_THROWS_AS(cell.engine->feed_forward(cell.cam(), 0, 128, cell.P(), &cell.arm()), DeviceError);
  cell.check_halted(ActuatorCommand::halt);
  cell.check_model_intact();
}

TEST_CASE("a sensor variable reads one attribute with the range check", "[engine]") {
  FaultCell cell;
  CHECK(cell.engine->read(cell.cam(), 0) == std::round(128 - 10 * (100.5 - cell.devices.pose.x())));
  cell.devices.fault = [](SensorReply& reply, int) { reply.values[0] = 300; };
  CHECK_THROWS_AS(cell.engine->read(cell.cam(), 0), DeviceError);
}

TEST_CASE("one reading, then each attribute checked against its own range: a fault halts the actuators",
          "[engine][fault]") {
  // The reading scope's two steps (language.md, *Expressions*): read() asks the slave once,
  // attribute_value() checks one attribute of that reply.
  FaultCell cell;
  const int reads = cell.devices.reads;
  SensorReply reply;
  cell.engine->read(cell.cam(), reply);
  CHECK(cell.devices.reads == reads + 1);
  const double edge = cell.engine->attribute_value(cell.cam(), reply, 0);
  CHECK(edge == reply.values[0]);
  CHECK(cell.engine->attribute_value(cell.cam(), reply, 0) == edge);
  CHECK(cell.devices.reads == reads + 1);  // no more requests
  reply.values[0] = 300;                   // outside 1..255
  const std::size_t commands = cell.devices.commands.size();
  CHECK_THROWS_AS(cell.engine->attribute_value(cell.cam(), reply, 0), DeviceError);
  CHECK(cell.devices.commands.size() == commands + 2);  // both actuators halted
  cell.check_halted(ActuatorCommand::halt);
  CHECK_THROWS_AS(cell.engine->attribute_value(cell.cam(), reply, 5), ServoError);  // no such attribute
  cell.devices.fault = [](SensorReply& failed, int) { failed.terminator = device_code::sensor_failure; };
  CHECK_THROWS_AS(cell.engine->read(cell.cam(), reply), DeviceError);
  cell.check_halted(ActuatorCommand::halt);
  cell.check_model_intact();
}

TEST_CASE("a sensor with no relationship to the actuator cannot servo it", "[engine][fault]") {
  FaultCell cell;
  const ServoCondition condition{&cell.cam(), 0, 128};
  try {
    cell.engine->servo(*cell.task.find_actuator("table"), std::span(&condition, 1));
    FAIL("no error");
  } catch (const ServoError& error) {
    CHECK(error.kind() == ServoError::Kind::not_applicable);
    CHECK(std::string(error.what()) ==
          "sensor `cam` cannot servo actuator `table`: the installed task relates them by no block "
          "(condition 128 "
          "IN edge OF cam)");
  }
  cell.check_halted(ActuatorCommand::emergency_stop);
}

TEST_CASE("a stop asked for in the middle of a servo halts every actuator with command 12",
          "[engine][fault][stop]") {
  StopAfter stop;
  FaultCell cell(100, &stop);
  const int moves_before = cell.devices.count(ActuatorCommand::move_by);
  // The transfer's five commands, then the servo: a check, a reading, its move (questions 6 to 8);
  // the stop comes at the second iteration's check.
  const StopError error = stop_in_servo(cell, stop, 8);
  CHECK(std::string(error.what()) == "interrupted by SIGTERM");
  CHECK(error.request() == 15);
  CHECK_FALSE(error.emergency());
  CHECK(cell.devices.count(ActuatorCommand::move_by) - moves_before == 1);
  cell.check_halted(ActuatorCommand::halt);
  cell.check_model_intact();
}

TEST_CASE("a stop is asked for before every command, reading and servo iteration", "[engine][fault][stop]") {
  StopAfter stop;
  FaultCell cell(100, &stop);
  // Asked nothing: the stop comes at the first question, and nothing but the halts is sent.
  const std::size_t commands_before = cell.devices.commands.size();
  const int reads_before = cell.devices.reads;
  stop_in_servo(cell, stop, 0);
  CHECK(cell.devices.commands.size() == commands_before + 2);  // the two halts
  CHECK(cell.devices.reads == reads_before);
  cell.check_halted(ActuatorCommand::halt);
}

TEST_CASE("a second signal makes the stop an emergency: command 13", "[engine][fault][stop]") {
  StopAfter stop;
  stop.signals = 2;
  FaultCell cell(100, &stop);
  const StopError error = stop_in_servo(cell, stop, 8);
  CHECK(error.emergency());
  cell.check_halted(ActuatorCommand::emergency_stop);
  cell.check_model_intact();
}

}  // namespace slp

namespace slp {
namespace {

// Guarded motion (engine.hpp, MotionGuard): the guard is asked before the motion and after each
// increment; the engine stops where it says, and halts with command 12 for the program's faults.
TEST_CASE("a guarded relative move stops at the increment where its guard holds", "[engine][guard]") {
  FaultCell cell;
  const std::size_t before = cell.devices.commands.size();
  int asked = 0;
  MotionGuard guard;
  guard.until = "edge OF cam > 200";
  guard.stop = [&] { return ++asked == 4; };  // before the motion, then after three increments
  const GuardOutcome outcome =
      cell.engine->move_by(cell.arm(), Correction(Vector6{0, 0, -10, 0, 0, 0}), &guard);
  CHECK(outcome.met);
  CHECK(outcome.increments == 3);
  CHECK(cell.devices.commands.size() - before == 3);  // three commands 5 of 1 mm
  CHECK(cell.devices.commands.back().correction.translation.z() == Approx(-1.0));
}

TEST_CASE("a guarded move that ends without its test holding is a GUARD fault after a controlled halt",
          "[engine][guard][fault]") {
  FaultCell cell;
  MotionGuard guard;
  guard.until = "edge OF cam > 200";
  guard.stop = [&] { return cell.engine->read(cell.cam(), 0) > 200; };  // a reading inside the motion
  try {
    cell.engine->move_by(cell.arm(), Correction(Vector6{0, 0, -2.5, 0, 0, 0}), &guard);
    FAIL("no error");
  } catch (const ServoError& error) {
    CHECK(error.kind() == ServoError::Kind::guard_not_met);
    CHECK(std::string(error.what()).find("ended without `edge OF cam > 200` holding (3 increments)") !=
          std::string::npos);
  }
  cell.check_halted(ActuatorCommand::halt);  // 12, not 13; once, not again for the nested reading
  CHECK(cell.devices.count(ActuatorCommand::move_by) >= 3);
}

TEST_CASE("a safety level thrown by the guard halts the motion with command 12", "[engine][guard][fault]") {
  FaultCell cell;
  MotionGuard guard;  // no UNTIL: the motion would go on to its end
  int asked = 0;
  guard.stop = [&] {
    if (++asked == 3) throw ServoError(ServoError::Kind::safety_level, "safety level");
    return false;
  };
  const std::size_t before = cell.devices.commands.size();
  CHECK_THROWS_AS(cell.engine->move_straight(cell.arm(), *cell.states.find("Q"), 1, {}, &guard), ServoError);
  cell.check_halted(ActuatorCommand::halt);
  // Command 7 is not needed (the pose is known); speed, then two increments before the third ask.
  CHECK(cell.devices.commands.size() - before >= 2);
}

TEST_CASE("a guard of safety levels alone lets the motion reach its state", "[engine][guard]") {
  FaultCell cell;
  MotionGuard guard;
  int asked = 0;
  guard.stop = [&] {
    ++asked;
    return false;
  };
  const GuardOutcome outcome = cell.engine->move_to(cell.arm(), *cell.states.find("Q"), {}, nullptr, &guard);
  CHECK_FALSE(outcome.met);
  CHECK(asked == outcome.increments + 1);
  CHECK(cell.engine->last_state(cell.arm()) == cell.states.find("Q"));
  CHECK(cell.engine->current_pose(cell.arm()).vector().isApprox(cell.states.find("Q")->estimate().vector()));
}

// A servo's guard (safety levels) is asked after every correction move, not only before and after
// the servo (language.md, *SAFETY*): a level passed mid-servo halts it there.
TEST_CASE("a servo's guard is asked before its first move and right after every correction move",
          "[engine][guard][safety]") {
  FaultCell cell;
  cell.devices.attributes[0].target.x() = 104;  // 3.5 mm further than P's estimate
  cell.devices.attributes[0].units_per_mm = 5;  // reads half the error: each move goes half-way
  const int moves_before = cell.devices.count(ActuatorCommand::move_by);
  std::vector<int> moves_when_asked;
  bool last_was_move = true;
  MotionGuard guard;
  guard.stop = [&] {
    const int moves = cell.devices.count(ActuatorCommand::move_by) - moves_before;
    if (moves > 0)
      last_was_move = last_was_move && cell.devices.commands.back().command == ActuatorCommand::move_by;
    moves_when_asked.push_back(moves);
    return false;
  };
  const ServoCondition condition{&cell.cam(), 0, 128};
  cell.engine->servo(cell.arm(), std::span(&condition, 1), &guard);
  const int moves = cell.devices.count(ActuatorCommand::move_by) - moves_before;
  REQUIRE(moves >= 2);
  // Once before (no move yet), then once after each move, with that move the last command sent.
  REQUIRE(moves_when_asked.size() == static_cast<std::size_t>(moves) + 1);
  for (std::size_t i = 0; i < moves_when_asked.size(); ++i) CHECK(moves_when_asked[i] == static_cast<int>(i));
  CHECK(last_was_move);
}

TEST_CASE("a safety level passed mid-servo halts it after that move with command 12",
          "[engine][guard][safety][fault]") {
  FaultCell cell;
  cell.devices.attributes[0].target.x() = 104;
  const int moves_before = cell.devices.count(ActuatorCommand::move_by);
  MotionGuard guard;
  guard.stop = [&] {
    // The level: the arm has passed x = 101 (the fake arm starts at P, x = 100).
    if (cell.devices.pose.x() > 101) {
      throw ServoError(ServoError::Kind::safety_level, "safety level: `x OF arm > 101` held");
    }
    return false;
  };
  const ServoCondition condition{&cell.cam(), 0, 128};
  try {
    cell.engine->move_to(cell.arm(), cell.P(), std::span(&condition, 1), nullptr, &guard);
    FAIL("no error");
  } catch (const ServoError& error) {
    CHECK(error.kind() == ServoError::Kind::safety_level);
  }
  cell.check_halted(ActuatorCommand::halt);  // 12: the program stopped it, nothing failed
  // Halted after the first correction (to the posterior mean, about the 4 mm): the servo would have
  // gone on reading there.
  CHECK(cell.devices.count(ActuatorCommand::move_by) - moves_before == 1);
  CHECK(cell.devices.pose.x() > 101);
  cell.check_model_intact();  // no cycle was completed
}

TEST_CASE("a straight line's guard is asked at every node and right after every move of its servos",
          "[engine][guard][safety]") {
  FaultCell cell;
  cell.devices.attributes[0].target.x() = 104;
  cell.devices.attributes[0].units_per_mm = 5;  // each move goes half-way: several at each node
  const std::size_t commands_before = cell.devices.commands.size();
  std::vector<std::size_t> commands_when_asked;
  MotionGuard guard;
  guard.stop = [&] {
    commands_when_asked.push_back(cell.devices.commands.size());
    return false;
  };
  const ServoCondition condition{&cell.cam(), 0, 128};
  cell.engine->move_straight(cell.arm(), cell.P(), 2, std::span(&condition, 1), &guard);
  // Every node (command 10) and every correction (command 5) is followed at once by an ask, and
  // nothing else is: the asks are exactly the motion commands, each right after it was sent.
  std::vector<std::size_t> motion_commands;
  int nodes = 0;
  for (std::size_t i = commands_before; i < cell.devices.commands.size(); ++i) {
    const ActuatorCommand command = cell.devices.commands[i].command;
    if (command == ActuatorCommand::move_by || command == ActuatorCommand::move_to_state_line)
      motion_commands.push_back(i + 1);
    nodes += command == ActuatorCommand::move_to_state_line ? 1 : 0;
  }
  CHECK(nodes == 2);
  CHECK(motion_commands.size() >= 2 + 3);  // the nodes and several corrections
  CHECK(commands_when_asked == motion_commands);
}

TEST_CASE("the same servo without a guard is not asked and goes on to the part", "[engine][guard][safety]") {
  FaultCell cell;
  cell.devices.attributes[0].target.x() = 104;
  const ServoCondition condition{&cell.cam(), 0, 128};
  cell.engine->move_to(cell.arm(), cell.P(), std::span(&condition, 1));
  CHECK(cell.devices.pose.x() == Approx(104).margin(0.5));
}

TEST_CASE("the engine takes an actuator by its slot and refuses one of another task", "[engine][fault]") {
  // The engine's slots are the task's places (no map from pointers): an actuator of another task,
  // at the same place and with the same name, is not this engine's.
  FaultCell cell;
  const InstalledTask other = test::line_task();
  const Actuator& stranger = *other.find_actuator("arm");
  REQUIRE(stranger.slot() == cell.task.find_actuator("arm")->slot());
  CHECK_THROWS_WITH(cell.engine->halt(stranger),
                    Catch::Contains("actuator `arm` is not an actuator of the installed task"));
  CHECK_NOTHROW(cell.engine->halt(*cell.task.find_actuator("arm")));
}

}  // namespace
}  // namespace slp
