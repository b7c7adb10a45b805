#pragma once
// The simulated work cell (simulation.md), the embedded default backend: the same Devices as the
// real bus, plus the SimulationControl side channel. It holds the truth — each state's true
// location, each actuator's true pose — and lets the runtime see it only through readings.
// docs/simulation.md describes the behaviour and the choices made where the spec is silent.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>

#include "runtime/clock.hpp"
#include "runtime/device.hpp"
#include "runtime/installed_task.hpp"
#include "runtime/random.hpp"
#include "runtime/simulated_actuator.hpp"
#include "runtime/simulated_reading.hpp"
#include "runtime/simulation_control.hpp"
#include "runtime/state.hpp"

namespace slp {

class SimulatedCell final : public Devices, public SimulationControl {
 public:
  // The cell of an installed task, with the states' taught values as the anchors of the truth.
  // Defaults of the simulated truth: each sensor's defined noise, each actuator's initial noise
  // (repeatability² / 3 + resolution² / 12), each state's defined system noise with mean 0, no
  // offsets, no failures. Throws DefinitionError for a sensor with more attributes than a reply
  // carries (max_sensor_attributes).
  SimulatedCell(const InstalledTask& task, const StateTable& states,
                std::uint64_t seed = Random::default_seed, const ClockCosts& costs = {});

  // ---- Devices (device.hpp). Allocation-free for readings and for commands 1, 2, 5, 7, 11–13.
  SensorReply read(const SensorRequest& request) override;
  ActuatorReply command(const ActuatorRequest& request) override;

  // ---- SimulationControl (simulation_control.hpp): the one way in, also a slave's (bus/slave.hpp).
  // Carries a call out with the methods below. `start` is a slave's own and is refused here.
  SimulationAnswer call(const SimulationCall& call) override;

  // The calls by their types (SimulationCall says what each does).
  void working_at(std::string_view actuator, std::string_view state);
  void set_point(std::string_view sensor, std::string_view attribute, double value);
  void new_cycle(std::string_view state);
  void arrived(std::string_view actuator, std::string_view state);
  void teach(std::string_view state, const Pose& X_taught);
  void index(std::string_view state, std::string_view index_state);
  void advance_working_copy(std::string_view state, std::string_view index_state);
  void end_indexing(std::string_view state);

  void simulate_measurement_noise(std::string_view sensor, const Vector6& variance);
  void simulate_system_noise(std::string_view state, const Vector6& variance, const Vector6& mean);
  void simulate_actuator_noise(std::string_view actuator, const Vector6& variance);
  void simulate_offset(std::string_view state, const Vector6& offset);
  void simulate_failure(std::string_view sensor, bool failed);
  void simulate_contact(std::string_view sensor, std::string_view attribute, std::string_view state);
  // The input reads `on` from `after_s` simulated seconds on (a later call replaces one not yet due).
  void simulate_input(std::string_view device, std::string_view channel, bool on, double after_s);

  Pose true_location(std::string_view state) const;
  Pose true_pose(std::string_view actuator) const;
  Vector6 true_error(std::string_view actuator, std::string_view state) const;
  TrueNoise true_noise(std::string_view state, std::string_view sensor, std::string_view actuator) const;

  double time_s() const { return clock_.now_s(); }
  void wait(double seconds) { clock_.advance(seconds); }

  const SimulatedClock& clock() const { return clock_; }

 private:
  // A relationship block and its inverse, X_frame_sensor and X_sensor_frame.
  struct Frames {
    Eigen::Isometry3d X_frame_sensor;
    Eigen::Isometry3d X_sensor_frame;
  };

  struct SimSensor {
    std::string name;
    int address = 0;
    int activation = 0;
    bool is_static = false;
    std::shared_ptr<const Sensor> definition;  // owns the size functions the attributes call
    std::vector<SimulatedAttribute> attributes;
    // Each attribute's last set-point; before any, its nominal reading (SimulatedAttribute).
    std::array<double, max_sensor_attributes> set_points{};
    std::array<bool, max_sensor_attributes> set_point_given{};  // a condition has set one
    // Static: the world block. Dynamic: the block with each actuator, by actuator index (none:
    // not applicable).
    std::optional<Frames> world;
    std::vector<std::optional<Frames>> on_actuator;
    bool any_turns = false;  // some attribute needs the turn of the error (a rotation vector)
    Vector6 noise = Vector6::Zero();
    Vector6 noise_sd = Vector6::Zero();
    bool failed = false;
    // SIMULATE CONTACT: per attribute, the state whose true location the contact surface passes
    // through (-1: none, the attribute reads the error as usual).
    std::array<int, max_sensor_attributes> contact_state{};
    bool any_contact = false;
  };

  // A compound sensor (docs/simulation.md, "Compound sensors"): no slave; its set-points are its
  // parts', its true noise derived from theirs.
  struct SimCompound {
    std::shared_ptr<const Sensor> definition;
    std::vector<int> part_of_slot;  // by task slot: the part's index in sensors_ (−1: no part)
  };

  struct SimState {
    std::string name;
    Pose taught;
    Vector6 offset = Vector6::Zero();      // SIMULATE OFFSET
    Vector6 drift = Vector6::Zero();       // the means added so far, once per cycle after the first
    Vector6 deviation = Vector6::Zero();   // this cycle's draw
    Vector6 relocation = Vector6::Zero();  // INDEX steps
    Vector6 working = Vector6::Zero();     // INDEXED BY steps of the working copy
    Vector6 variance = Vector6::Zero();    // SIMULATE SYSTEM NOISE
    Vector6 mean = Vector6::Zero();
    int cycles = 0;
    Eigen::Isometry3d X_true = Eigen::Isometry3d::Identity();
  };

  // The truth's correction from the taught value, and the cached true location.
  static void update_truth(SimState& state);
  // The sensor-frame error correction for a reading (zero without a context or relationship).
  Correction sensor_error(const SimSensor& sensor) const;
  // The same between an actuator's true pose and a state's true location (by index).
  Correction sensor_error(const SimSensor& sensor, int actuator, int state) const;
  // The actuator a contact presses the sensor with: the context's when it carries the sensor, else
  // the first that does (for a static sensor, the context's); -1: none.
  int contact_actuator(const SimSensor& sensor) const;
  // The true value of an offset state taken as a correction (model.md §12).
  Vector6 true_offset(const SimState& index_state) const;

  // The compound sensor of that name; null for another name.
  const SimCompound* compound_named(std::string_view name) const;
  SimSensor& sensor_named(std::string_view name);
  const SimSensor& sensor_named(std::string_view name) const;
  SimulatedActuator& actuator_named(std::string_view name);
  const SimulatedActuator& actuator_named(std::string_view name) const;
  SimState& state_named(std::string_view name);
  const SimState& state_named(std::string_view name) const;
  int index_of(const std::unordered_map<std::string, int>& table, std::string_view name,
               const char* kind) const;

  ActuatorReply move_to(SimulatedActuator& actuator, const ActuatorRequest& request);

  // A digital channel (docs/simulation.md, *Digital inputs and outputs*): an output remembers what was set,
  // an input reads what SIMULATE INPUT said, from the time it said.
  struct SimIo {
    IoChannel definition;
    bool level = false;
    bool pending = false;  // a SIMULATE INPUT ... AFTER not yet due
    bool pending_level = false;
    double pending_at_s = 0.0;
  };
  // Commands 14 and 15.
  ActuatorReply io_command(const ActuatorRequest& request);
  SimIo& io_named(std::string_view device, std::string_view channel);
  std::vector<SimIo> io_;
  std::vector<std::string> failed_io_devices_;  // name keys: SIMULATE FAILURE OF an I/O device

  Random random_;
  SimulatedClock clock_;
  std::vector<SimSensor> sensors_;
  std::vector<SimCompound> compounds_;
  std::shared_ptr<const InstalledTask> task_;  // the compounds' parts, by slot
  std::vector<SimulatedActuator> actuators_;
  std::vector<SimState> states_;
  std::unordered_map<std::string, int> sensor_index_, actuator_index_, state_index_;  // by fold_case
  std::array<int, 256> actuator_by_address_{};                                        // −1: none
  int context_actuator_ = -1;
  int context_state_ = -1;
};

}  // namespace slp
