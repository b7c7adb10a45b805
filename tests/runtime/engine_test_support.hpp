#pragma once
// What the engine's tests share: a small line-camera cell, a scripted fake of the devices that can
// inject every fault, and an observer that keeps the records.

#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "runtime/device.hpp"
#include "runtime/engine.hpp"
#include "runtime/installed_task.hpp"
#include "runtime/state.hpp"

namespace slp::test {

// An arm carrying a line camera with one attribute `edge` that sees x (10 px per mm, range 1..255)
// and a second sensor `probe` (no size function: mm) whose attributes see x (`px`, parallel to the
// camera's) and y (`py`, orthogonal to it). `resolution` is the arm's translational resolution.
struct LineCellOptions {
  double resolution = 0.2;     // mm
  double repeatability = 0.1;  // mm
  Vector6 camera_noise = Vector6{0.1, 0, 0, 0, 0, 0};
  Vector6 system_noise = Vector6{1, 0, 0, 0, 0, 0};
  Vector6 tolerance = Vector6{0.1, 1, 1, 1, 1, 1};
  Vector6 departure = Vector6{0, 0, 20, 0, 0, 0};
  bool camera_range = true;  // 1..255 px: readings are whole pixels; false: exact readings
};

inline InstalledTask line_task(const LineCellOptions& o = {}) {
  InstalledTask task;
  Sensor camera("cam", SensorMounting::dynamic_sensor, 10, 1, 1, {"edge"},
                {{Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero()}}, o.camera_noise);
  camera.set_size_function([](double error) { return error / 10; });
  if (o.camera_range) camera.set_range("edge", 1, 255);
  task.add_sensor(std::move(camera));
  Sensor probe("probe", SensorMounting::dynamic_sensor, 11, 1, 2, {"px", "py"},
               {{Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero()},
                {Eigen::Vector3d(0, 1, 0), Eigen::Vector3d::Zero()}},
               Vector6{0.1, 0.1, 0, 0, 0, 0});
  task.add_sensor(std::move(probe));
  task.add_actuator(Actuator("arm", 20, {o.resolution, 0.01}, {o.repeatability, 0.005}));
  task.add_actuator(Actuator("table", 21, {0, 0.1}, {0, 0.01}));
  const Eigen::Matrix4d identity = Eigen::Matrix4d::Identity();
  task.add_relationship("arm", "cam", identity);
  task.add_relationship("arm", "probe", identity);
  task.check_counts(2, 2);
  task.check_complete();
  return task;
}

inline StateTable line_states(const LineCellOptions& o = {}) {
  StateTable states;
  states.add(State("P", Correction(o.departure), o.system_noise, o.tolerance));
  states.add(State("Q", Correction(Vector6{-5, 0, 10, 0, 0, 0}), o.system_noise, o.tolerance));
  states.add(State("PITCH", Correction(Vector6::Zero()), Vector6::Zero(), Vector6::Ones()));
  states.teach("P", Pose(100, 0, 50, 0, 0, 0));
  states.teach("Q", Pose(300, 0, 50, 0, 0, 0));
  states.teach("PITCH", Pose(0, 25, 0, 0, 0, 0));
  return states;
}

// A perfect one-axis world for scripted tests: the arm goes exactly where it is sent; each
// attribute of sensor (address, activation) reads set_point − 10 · (target − pose) · direction,
// where `targets[attribute]` is where that attribute is satisfied. Faults are injected by the
// `fault` hook, which may change a reply after `reads` readings.
class FakeDevices final : public Devices {
 public:
  struct Attribute {
    int address = 10, activation = 1;
    std::size_t index = 0;
    double set_point = 128;
    Eigen::Vector3d target = Eigen::Vector3d::Zero();  // where it reads the set-point
    Eigen::Vector3d direction = Eigen::Vector3d(1, 0, 0);
    double units_per_mm = 10;
    bool quantised = true;
  };

  std::vector<Attribute> attributes;
  std::vector<ActuatorRequest> commands;  // every command received (state names not kept)
  std::vector<std::string> command_states;
  int reads = 0;
  Eigen::Vector3d pose = Eigen::Vector3d::Zero();
  std::function<void(SensorReply&, int read_number)> fault;   // may spoil a reply
  std::function<int(const ActuatorRequest&)> actuator_fault;  // returns a code (99: none)
  std::size_t count_override = 0;                             // 0: the right count

  SensorReply read(const SensorRequest& request) override {
    ++reads;
    SensorReply reply;
    reply.count = 0;
    for (const Attribute& a : attributes) {
      if (a.address != request.address || a.activation != request.activation) continue;
      double value = a.set_point - a.units_per_mm * a.direction.dot(a.target - pose);
      if (a.quantised) value = std::round(value);
      reply.values[a.index] = value;
      reply.count = std::max(reply.count, a.index + 1);
    }
    if (reply.count == 0) reply.terminator = device_code::no_such_device;
    if (fault) fault(reply, reads);
    return reply;
  }

  ActuatorReply command(const ActuatorRequest& request) override {
    commands.push_back(request);
    command_states.emplace_back(request.state);
    if (actuator_fault) {
      const int code = actuator_fault(request);
      if (code != device_success) return {code, {}};
    }
    switch (request.command) {
      case ActuatorCommand::move_to_state:
      case ActuatorCommand::move_to_state_joint:
      case ActuatorCommand::move_to_state_line:
        pose = request.pose.translation();
        break;
      case ActuatorCommand::move_by:
        pose += request.correction.translation;
        break;
      case ActuatorCommand::report_pose:
      case ActuatorCommand::define_state:
        return {device_success, Pose(pose.x(), pose.y(), pose.z(), 0, 0, 0)};
      default:
        break;
    }
    return {};
  }

  int count(ActuatorCommand command) const {
    int n = 0;
    for (const ActuatorRequest& r : commands) n += r.command == command ? 1 : 0;
    return n;
  }
  // The commands after the last move: what the engine did when it stopped.
  std::vector<ActuatorCommand> last_commands(std::size_t n) const {
    std::vector<ActuatorCommand> last;
    for (std::size_t i = commands.size() >= n ? commands.size() - n : 0; i < commands.size(); ++i) {
      last.push_back(commands[i].command);
    }
    return last;
  }
};

// Keeps every record and alarm.
class Recorder final : public EngineObserver {
 public:
  std::vector<ServoRecord> records;
  std::vector<Alarm> alarms;
  void servo_cycle(const ServoRecord& record) override { records.push_back(record); }
  void alarm(const Alarm& alarm) override { alarms.push_back(alarm); }
};

}  // namespace slp::test

#include "runtime/simulated_cell.hpp"

namespace slp::test {

// A run of the engine on the simulated line cell.
struct SimulatedRun {
  InstalledTask task;
  StateTable states;
  SimulatedCell cell;
  Recorder recorder;
  Engine engine;

  explicit SimulatedRun(const LineCellOptions& cell_options = {}, EngineOptions options = {},
                        std::uint64_t seed = 1)
      : task(line_task(cell_options)),
        states(line_states(cell_options)),
        cell(task, states, seed),
        engine(task, states, cell, &cell, std::move(options)) {
    engine.set_observer(&recorder);
  }

  const Actuator& arm() const { return *task.find_actuator("arm"); }
  const Sensor& cam() const { return *task.find_sensor("cam"); }
  const Sensor& probe() const { return *task.find_sensor("probe"); }
  State& P() { return *states.find("P"); }
  State& Q() { return *states.find("Q"); }
  ServoCondition edge(double set_point = 128) const { return {&cam(), 0, set_point}; }

  // The truth without noise: no measurement, actuator or system noise anywhere.
  void make_noiseless() {
    for (const Sensor& sensor : task.sensors())
      cell.simulate_measurement_noise(sensor.name(), Vector6::Zero());
    for (const Actuator& actuator : task.actuators())
      cell.simulate_actuator_noise(actuator.name(), Vector6::Zero());
    for (const State& state : states)
      cell.simulate_system_noise(state.name(), Vector6::Zero(), Vector6::Zero());
  }

  // One program cycle: MOVE arm TO P; (the start error); MOVE arm ACHIEVING edge; MOVE arm TO Q.
  // Returns the true error in x when the arm arrived at P, before the servo.
  double cycle(int n) {
    engine.begin_program_cycle(n);
    engine.move_to(arm(), P());
    const double start_error = cell.true_error("arm", "P")[0];
    const ServoCondition condition = edge();
    engine.servo(arm(), std::span(&condition, 1));
    engine.move_to(arm(), Q());
    engine.end_program_cycle();
    return start_error;
  }
};

inline double rms(const std::vector<double>& values) {
  double sum = 0;
  for (const double v : values) sum += v * v;
  return values.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(values.size()));
}

}  // namespace slp::test
