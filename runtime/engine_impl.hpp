#pragma once
// The engine's inside, shared by engine.cpp (statements, bookkeeping, learned model), transfer.cpp
// (model.md §4 and straight-line motion), engine_pairs.cpp (the pairs' §8–§11 bookkeeping) and the
// servo (servo.hpp: §5, §6, §7 and the state filter's side). Not part of the API.

#include <chrono>
#include <cstddef>
#include <deque>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "runtime/alarm.hpp"
#include "runtime/engine.hpp"
#include "runtime/long_term_feedback.hpp"
#include "runtime/state_filter.hpp"

namespace slp {

// `X` when it is finite; otherwise throws ServoError (not_finite): "state `START`: <cause> makes its
// estimate (inf, 0, 150, 0, 0, 0), which is not finite". Every change of a state's estimate or
// working copy goes through it, so that no later motion is computed from a pose that is not finite.
const Pose& finite_estimate(const State& state, const Pose& X, std::string_view cause);

// The engine's records of the task's actuators and sensors, the states it has used and the pairs it
// has made (docs/style.md, *Slots*): each is found from its definition by the definition's slot, a
// pair by its state (or actuator) and sensor; they refer to each other by reference or pointer, and
// a record's `index` is its place in its table (the pairs' key, a sensor's frames by actuator).
struct Engine::Impl {
  struct PairSlot;

  struct ActuatorSlot {
    std::size_t index = 0;  // in `actuators`: the task's order (Actuator::slot())
    const Actuator* definition = nullptr;
    ActuatorIdentity identity;
    Vector6 resolution = Vector6::Zero();
    Vector6 noise = Vector6::Zero();  // estimate, world frame (model.md §8, §9.5)
    NoiseWatch watch;
    Eigen::Isometry3d X_world_actuator = Eigen::Isometry3d::Identity();  // where it was sent
    bool pose_known = false;
    State* last_state = nullptr;  // the state it last reached (model.md §5)
    bool at_state = false;        // it stands at last_state (a leave phase starts there, §4)
    double preset_speed = 100.0;  // SET SPEED: the gross-motion speed
    std::optional<double> sent_speed;
  };

  struct SensorSlot {
    std::size_t index = 0;  // in `sensors`: the task's order (Sensor::slot())
    const Sensor* definition = nullptr;
    SensorIdentity identity;  // views into the definition
    SensorRequest request;
    bool is_static = false;
    std::optional<Eigen::Isometry3d> X_world_sensor;                  // static
    std::vector<std::optional<Eigen::Isometry3d>> X_actuator_sensor;  // dynamic, by ActuatorSlot::index
    Vector6 noise = Vector6::Zero();                                  // estimate, sensor frame
    NoiseWatch watch;
    // Its reading as a part of a compound sensor (read_checked), kept until the compound is combined.
    SensorReply as_part;
    // Switched off by the program (`SENSOR s OFF`, docs/language.md): read_checked refuses it, with
    // `off_at` (where it was switched off) in its fault.
    bool off = false;
    std::string off_at;

    // Whether the installed task relates the sensor to the actuator (files.md): its world block for
    // a static sensor, an `ACTUATOR SENSOR` block for a dynamic one.
    bool relates(const ActuatorSlot& actuator) const {
      return is_static ? X_world_sensor.has_value() : X_actuator_sensor[actuator.index].has_value();
    }
  };

  struct StateSlot {
    std::size_t index = 0;  // in `state_slots`: the order of first use
    State* state = nullptr;
    Vector6 noise = Vector6::Zero();  // the state's system-noise estimate (§9.5), seeds new pairs' u
    NoiseWatch watch;
    LongTermFeedback feedback;
    const PairSlot* last_pair = nullptr;  // its most recently used pair (none yet): the confidence of §3
    // Where its searches found the part (absolute x y, mm; oldest first, at most
    // search_memory_finds): what SEARCH ... REMEMBERING looks at first (docs/model.md).
    std::deque<Eigen::Vector2d> search_finds;
  };

  // A pair: what the engine shows of it (ServoPair, public) and what it needs beyond, one record.
  struct PairSlot : ServoPair {
    PairSlot(ServoPair shown, SensorSlot& sensor, StateSlot* state)
        : ServoPair(std::move(shown)), sensor_slot(sensor), state_slot(state) {}
    SensorSlot& sensor_slot;
    StateSlot* state_slot;          // null for an (actuator, sensor) pair
    int cycles = 0;                 // all cycles, including those of resumed runs
    std::vector<Vector6> moves;     // D₁ … D_W of the current cycle (capacity kept)
    std::vector<Vector6> readings;  // y₁ … y_N: each reading's correction plus the moves before it
                                    // (their mean is the published servo's finding, for feedback)
    // The default weighting's filter (state_filter.hpp): one channel per attribute of the sensor,
    // made at the pair's first servo. Empty for the published equations
    // (thesis, `--estimator published`).
    std::optional<StateFilter> channels;
    std::vector<double> moved_along;  // per channel: the cycle's moves so far, kept between a line's nodes
    // The oracle: the truth it was last told of (a change restarts its levels: restart_levels).
    std::optional<TrueNoise> told;
  };

  class Servo;  // servo.hpp: the servo and feed-forward

  Impl(const InstalledTask& task, StateTable& states, Devices& devices, SimulationControl* simulation,
       EngineOptions options);

  // ---- Lookups (never on the feedback hot path)
  // The slot of a sensor or an actuator of the task; ServoError (invalid_request) for another task's.
  SensorSlot& sensor_slot(const Sensor& sensor);
  const SensorSlot& sensor_slot(const Sensor& sensor) const;
  ActuatorSlot& actuator_slot(const Actuator& actuator);
  const ActuatorSlot& actuator_slot(const Actuator& actuator) const;
  // The state's slot, made at its first use; ServoError (invalid_request) for another table's state.
  StateSlot& state_slot(const State& state);
  // The state's slot, null when it has none yet.
  StateSlot* known_state_slot(const State& state);
  const StateSlot* known_state_slot(const State& state) const;
  // The pair of (state, sensor), or without a state of (actuator, sensor); null when not made yet.
  PairSlot* find_pair(const StateSlot* state, const ActuatorSlot* actuator, const SensorSlot& sensor);
  const PairSlot* find_pair(const StateSlot* state, const ActuatorSlot* actuator,
                            const SensorSlot& sensor) const;
  PairSlot& make_pair(StateSlot* state, const ActuatorSlot& actuator, SensorSlot& sensor,
                      const Eigen::Isometry3d& X_world_sensor);
  // The key of a pair in pair_index: its state's index, or without a state its actuator's with the
  // top bit set, and its sensor's.
  static std::uint64_t pair_key(const StateSlot* state, const ActuatorSlot* actuator,
                                const SensorSlot& sensor);
  Estimator estimator() const {
    return options.weighting == Weighting::thesis ? Estimator::published : options.estimator;
  }
  // Whether servos are weighted by the state filter (estimation.md): `adaptive` or `oracle`
  // weighting with the filter estimator (the default) and the default or no long-term feedback.
  bool uses_state_filter() const {
    const bool weighting = options.weighting == Weighting::oracle || options.weighting == Weighting::adaptive;
    return weighting && options.estimator == Estimator::filter && options.feedback != FeedbackMode::thesis;
  }
  // The state filter's settings for a pair at a state (`at_state`) or of an actuator.
  StateFilterSettings filter_settings(bool at_state) const {
    StateFilterSettings settings;
    settings.learn_level = options.feedback == FeedbackMode::default_mode && at_state;
    settings.estimate_noise = options.weighting != Weighting::oracle;
    return settings;
  }

  // ---- Devices
  ActuatorReply command(ActuatorSlot& actuator, const ActuatorRequest& request);
  void send_speed(ActuatorSlot& actuator, double percent);  // command 1 when it changes
  void ensure_pose(ActuatorSlot& actuator);                 // command 7 when unknown
  const SensorReply& read_checked(const SensorSlot& sensor, SensorReply& reply);
  // ServoError (invalid_request) unless `attribute` is an index into the sensor's attributes.
  void check_attribute(const Sensor& sensor, std::size_t attribute) const;
  void halt_all(bool emergency) noexcept;
  void simple_command(const Actuator& actuator, ActuatorCommand command);  // 11, 12, 13

  // Runs `body`; on any exception halts every actuator first (model.md §11: command 13 when the
  // failure happened during motion, else 12), then lets the exception go on to the caller.
  // A stop asked for from outside halts with command 12 (an orderly stop: nothing failed), or 13
  // when it is an emergency.
  // Nested (a guard's reading during a guarded motion), only the outermost halts. A fault the
  // program stopped a motion for (ServoError::controlled) halts with command 12.
  template <class Body>
  auto guarded(bool during_motion, Body&& body) {
    if (guarded_depth > 0) return body();
    struct Depth {
      int& depth;
      explicit Depth(int& d) : depth(d) { ++depth; }
      ~Depth() { --depth; }
    } depth{guarded_depth};
    try {
      return body();
    } catch (const StopError& stop) {
      halt_all(stop.emergency());
      throw;
    } catch (const ServoError& fault) {
      halt_all(during_motion && !fault.controlled());
      throw;
    } catch (...) {
      halt_all(during_motion);
      throw;
    }
  }
  int guarded_depth = 0;
  // Throws StopError when options.stop asks for a stop (before every device command and reading).
  void check_stop() const {
    if (options.stop && options.stop->requested() != 0) throw_stop();
  }
  [[noreturn]] void throw_stop() const;

  // ---- Motion (transfer.cpp)
  double fine_speed(const StateSlot& state, const Correction& departure) const;  // s(X), §3
  // §4: the three phases to X₂; returns s(X₂), the approach speed.
  double transfer(ActuatorSlot& actuator, StateSlot& state, const Pose& X2);
  void move_straight(ActuatorSlot& actuator, StateSlot& state, int steps,
                     std::span<const ServoCondition> conditions, const MotionGuard* guard = nullptr);
  // Guarded motion (transfer.cpp): the number of increments for a motion, then a straight line
  // (command 10) to X_to in that many, the guard asked after each; true when it stopped the line.
  // The last increment carries `name` (a state's name, or empty).
  int increments_for(const Correction& motion, const MotionGuard& guard) const;
  bool guarded_line(ActuatorSlot& actuator, const Pose& X_to, std::string_view name, const MotionGuard& guard,
                    int increments, GuardOutcome& outcome);
  // The transfer of §4 with every phase a guarded line; returns s(X₂), or none when the guard
  // stopped it (the actuator then stands where it stopped, at no state).
  std::optional<double> guarded_transfer(ActuatorSlot& actuator, StateSlot& state, const Pose& X2,
                                         const MotionGuard& guard, GuardOutcome& outcome);
  // The fault of a guarded motion that ended without its UNTIL test holding.
  [[noreturn]] void guard_not_met(const ActuatorSlot& actuator, const MotionGuard& guard,
                                  const GuardOutcome& outcome) const;

  // ---- The pairs (engine_pairs.cpp), shared by the servo and feed-forward
  // §10 after a servo at a state: what it found into the state's estimate (the state filter's level
  // and drift, or the published rules).
  void long_term_feedback(StateSlot& state, const Pose& X_start, const Correction& found);
  // The record of a feed-forward: its error is the corrected estimate's (the actuator did not move).
  void record_feed_forward(PairSlot& pair, const ActuatorSlot& actuator, int moves, double servo_time_s,
                           StateSlot& state, const ServoEnd& end = {});
  // §8 at the start of a pair's cycle: its gain, in oracle weighting from the simulator's truth.
  const Vector6& begin_pair_cycle(ServoPair& pair, const State* state, const SensorSlot& sensor,
                                  const ActuatorSlot& actuator, const Eigen::Isometry3d& X_world_sensor,
                                  const Vector6& H);
  // The state filter's levels of a state start again where its estimate is now (StateFilter::
  // restart_level): after a SEARCH moved the estimate to where it found the part, the translating
  // channels with the variance of that find (`found_variance`, mm²); for the oracle told of a
  // change of the truth (`found_variance` none), every channel with the truth's remaining offset.
  // The oracle's level prior is the truth's in both. `actuator` carries or faces the sensors.
  void restart_levels(StateSlot& state, const ActuatorSlot& actuator, std::optional<double> found_variance);
  // §9.5 and §11 after a pair's cycle.
  void split_noise(const PairSlot& pair, const CycleEstimate& estimate,
                   const Eigen::Isometry3d& X_world_sensor);
  void raise_alarm(Alarm::Kind kind, const std::string& name, int component, double value, double initial,
                   int limit = 0, std::string reason = {});
  // Statistics, the record and the observer after a pair's cycle.
  void record_cycle(PairSlot& pair, const ActuatorSlot& actuator, int iterations, double servo_time_s,
                    double speed_in, const ServoEnd& end = {});
  Eigen::Isometry3d X_world_sensor(const SensorSlot& sensor, const ActuatorSlot& actuator) const;
  double now_s() const;

  // ---- The simulator's side channel (simulation_control.hpp): the engine's only ways to it.
  // Nothing on real devices (`simulation` null). A state name every move to a state carries
  // tells the cell the rest (device.hpp, and DEFINE STATE's command 4 anchors the truth itself).
  void tell(const SimulationCall& call) const {
    if (simulation) simulation->call(call);
  }
  // The truth's answer; none on real devices.
  std::optional<SimulationAnswer> ask(const SimulationCall& call) const {
    if (!simulation) return std::nullopt;
    return simulation->call(call);
  }
  // The true noises of a use of `sensor` with `actuator` at `state`, or (no state: an (actuator,
  // sensor) pair, whose truth does not depend on the state asked for) at any state of the table.
  std::optional<TrueNoise> true_noise(const State* state, const Sensor& sensor,
                                      const ActuatorSlot& actuator) const;

  // ---- Learned model (engine.cpp)
  LearnedModel learned_model() const;
  void restore(const LearnedModel& model, std::string_view source);

  const InstalledTask& task;
  StateTable& states;
  Devices& devices;
  SimulationControl* simulation;
  EngineOptions options;
  EngineObserver* observer = nullptr;
  int program_cycle = 1;
  // Where the pose a record's error is measured against lies from the actuator's (taken off the
  // simulator's true error): at a straight line's intermediate node the node from the line's end
  // (the error is against the node, not the end); after a feed-forward the actuator from the
  // state's corrected estimate (the error is the estimate's, the actuator did not move).
  std::optional<Correction> error_reference;
  std::int64_t program_cycles_completed = 0;  // over every run the learned model has seen
  std::uint64_t task_fingerprint = 0;
  std::uint64_t states_fingerprint = 0;
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();

  std::vector<SensorSlot> sensors;
  std::vector<ActuatorSlot> actuators;
  std::deque<StateSlot> state_slots;  // a deque: a slot stays where it is as others are added
  std::deque<PairSlot> pairs;         // likewise
  std::vector<Alarm> alarms;
  // A state's slot by its slot in the state table (State::slot()), null when it has none yet.
  std::vector<StateSlot*> state_index;
  std::unordered_map<std::uint64_t, PairSlot*> pair_index;  // pair_key(state, actuator, sensor)

  std::unique_ptr<Servo> servo;  // made by the constructor (engine.cpp)
};

}  // namespace slp
