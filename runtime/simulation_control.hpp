#pragma once
// The simulator's side channel (simulation.md): what the simulated cell must be told that a real
// cell learns from physics, the simulation statements, and the truth that studies compare against.
// Real devices have none of it: the engine holds a `SimulationControl*` that is null on devices and
// goes through Devices (device.hpp) for everything a real cell also does.
//
// The channel is one call (docs/devices.md, "The simulator's side channel"): a SimulationCall is a
// plain value (an operation, up to three names, up to thirteen numbers), answered by a
// SimulationAnswer. The in-process cell carries a call out itself (SimulatedCell::call); on the bus
// the same value travels to a slave, which hands it to its own cell's `call` (bus/dds_cell.hpp). The
// typed methods below only build a call.
//
// Devices, sensors and states are named as defined (ignoring case). A name the simulated cell does
// not know is a programming error of the caller (the interpreter checks names before running) and
// throws std::invalid_argument naming it. None of these calls is on the feedback hot path.

#include <array>
#include <cstddef>
#include <string_view>

#include "runtime/pose.hpp"
#include "runtime/vector6.hpp"

namespace slp {

// The simulator's true noises for a (state, sensor, actuator) use, in the shape of the runtime's
// estimates (model.md §8), for the `oracle` weighting: the engine turns `measurement` into the
// world frame and adds `actuator` for a dynamic sensor exactly as it does for its estimates.
struct TrueNoise {
  Vector6 system_variance = Vector6::Zero();  // the state's cycle-to-cycle deviation (correction space)
  Vector6 system_mean = Vector6::Zero();      // the state's drift per cycle
  Vector6 measurement = Vector6::Zero();      // the sensor's measurement noise variance, sensor frame
  Vector6 actuator = Vector6::Zero();         // the actuator's repeatability noise variance
  Vector6 offset = Vector6::Zero();  // the state's true location less its taught one (SIMULATE OFFSET)
};

// The operations of a call, by their number on the bus (rt/slp/simulation_request's `operation`).
enum class SimulationOperation : int {
  start = 1,  // names[0]: a seed in decimal; a slave builds its simulated cell afresh (bus only)
  working_at = 2,
  set_point = 3,  // values[0]
  new_cycle = 4,
  teach = 5,  // values[0..5]: the taught pose
  index = 6,
  advance_working_copy = 7,
  end_indexing = 8,
  simulate_measurement_noise = 9,  // values[0..5]
  simulate_system_noise = 10,      // values[0..5] variance, values[6..11] mean
  simulate_actuator_noise = 11,    // values[0..5]
  simulate_offset = 12,            // values[0..5]
  simulate_failure = 13,           // values[0]: 1 failed, 0 recovered
  true_location = 14,              // answer values[0..5]
  true_pose = 15,                  // answer values[0..5]
  true_error = 16,                 // answer values[0..5]
  true_noise = 17,        // answer values[0..29]: system variance, mean, measurement, actuator, offset
  time = 18,              // answer values[0]: simulated seconds
  wait = 19,              // values[0]: seconds
  arrived = 20,           // working_at(names[0], names[1]), then new_cycle(names[1])
  simulate_contact = 21,  // names: sensor, attribute, state
  // names: I/O device, channel; values[0]: the level (1 on, 0 off), values[1]: after how many
  // simulated seconds the input takes it (0: at once)
  simulate_input = 24,
  program_cycle = 30,  // values[0]: the program cycle that begins (a slave counts its test faults by it)
  // A slave's hold of its cell (bus only, docs/devices.md "One run at a time"): the holder lets go;
  // who holds it (the answer's values[0] held, [1] the holder alive, [2] seconds, its words in the
  // reply's text); an operator breaks it.
  release = 31,
  holder = 32,
  break_hold = 33,
  // A real cell's slave's hold (bus only): names[1] the holder's words, names[2] the slave's (the
  // hold's calls with names[2] are addressed to that slave alone).
  hold = 34,
};

// "working at", "SIMULATE OFFSET", ...: an operation in words, for messages.
std::string_view to_string(SimulationOperation operation);

inline constexpr std::size_t simulation_call_names = 3;
inline constexpr std::size_t simulation_call_values = 13;
inline constexpr std::size_t simulation_answer_values = 30;

// One call. The names are views: the caller keeps them alive for the duration of the call.
struct SimulationCall {
  SimulationOperation operation = SimulationOperation::time;
  std::array<std::string_view, simulation_call_names> names{};
  std::array<double, simulation_call_values> values{};

  // ---- What the engine tells the simulator

  // Readings from now on are of the true error between `actuator`'s pose and `state`'s true
  // location: the state of the statement being executed, or the last state reached (an empty name:
  // none, readings then see zero error).
  static SimulationCall working_at(std::string_view actuator, std::string_view state);
  // The set-point of `attribute` of `sensor` in the statement being executed; readings are centred
  // on it (zero error reads as the set-point) until it is set again (0 before any).
  static SimulationCall set_point(std::string_view sensor, std::string_view attribute, double value);
  // An actuator has arrived at `state` for a new cycle of the state (the approach of a MOVE TO has
  // ended): the state's drift grows by its mean (from its second cycle on) and a fresh deviation is
  // drawn.
  static SimulationCall new_cycle(std::string_view state);
  // working_at(actuator, state) and new_cycle(state) in one call: what the engine says when a move
  // to a state (or a straight line's first node) begins a cycle of it.
  static SimulationCall arrived(std::string_view actuator, std::string_view state);
  // TEACH or a positions file gave `state` this taught value: the truth is anchored to it. A state
  // the cell does not know yet is added (no system noise). (DEFINE STATE needs no call: the
  // controller's command 4 anchors the truth where it stands.)
  static SimulationCall teach(std::string_view state, const Pose& X_taught);
  // `INDEX state BY index_state`: the program moved the state on by a pitch, and the truth moves
  // with it by the index state's true value (its taught coordinates plus its simulated offset).
  static SimulationCall index(std::string_view state, std::string_view index_state);
  // The same for the working copy of `MOVE ... INDEXED BY` (model.md §12) ...
  static SimulationCall advance_working_copy(std::string_view state, std::string_view index_state);
  // ... which `END INDEXING` discards.
  static SimulationCall end_indexing(std::string_view state);

  // ---- The simulation statements (language.md)

  // True measurement noise variance, sensor frame (mm², deg²).
  static SimulationCall simulate_measurement_noise(std::string_view sensor, const Vector6& variance);
  // True cycle-to-cycle variance of the state's location, and its drift per cycle.
  static SimulationCall simulate_system_noise(std::string_view state, const Vector6& variance,
                                              const Vector6& mean);
  // True repeatability variance of every move of the actuator.
  static SimulationCall simulate_actuator_noise(std::string_view actuator, const Vector6& variance);
  // The true location differs from the taught one by this fixed correction.
  static SimulationCall simulate_offset(std::string_view state, const Vector6& offset);
  // FAILURE (true) / RECOVERY (false): the sensor's slave answers with an error code.
  static SimulationCall simulate_failure(std::string_view sensor, bool failed);
  // `SIMULATE CONTACT OF attribute OF sensor AT state`: from now on the attribute reads a contact
  // with a rigid surface through the state's true location (simulation.md, *Contacts*).
  static SimulationCall simulate_contact(std::string_view sensor, std::string_view attribute,
                                         std::string_view state);
  // `SIMULATE INPUT channel OF device AS ON|OFF [AFTER t SECONDS]`: the input reads `on` from
  // `after_s` simulated seconds from now (docs/simulation.md, *Digital inputs and outputs*).
  static SimulationCall simulate_input(std::string_view device, std::string_view channel, bool on,
                                       double after_s);
  // `WAIT n SECONDS`.
  static SimulationCall wait(double seconds);
  // Program cycle `n` (1, 2, ...) begins. The simulated cell has nothing to do; `slp slave` counts
  // the moments of its test faults by it (docs/devices.md, "Faults on purpose").
  static SimulationCall program_cycle(int n);

  // ---- The truth (never used by the model except for `oracle` weighting and reports)

  static SimulationCall true_location(std::string_view state);
  static SimulationCall true_pose(std::string_view actuator);
  // The trace's error columns (cli.md): the actuator's true pose minus the state's true location,
  // as a correction vector (X_location + error = X_actuator).
  static SimulationCall true_error(std::string_view actuator, std::string_view state);
  static SimulationCall true_noise(std::string_view state, std::string_view sensor,
                                   std::string_view actuator);
  // Simulated seconds since the start of the run (simulation.md "Time").
  static SimulationCall time();
};

// What a call returns: the numbers its operation names (SimulationOperation), zero otherwise.
struct SimulationAnswer {
  std::array<double, simulation_answer_values> values{};

  Vector6 six(std::size_t first = 0) const;  // values[first .. first + 5]
  Pose pose() const { return Pose(six()); }
  TrueNoise true_noise() const;
};

class SimulationControl {
 public:
  virtual ~SimulationControl() = default;

  // The one way in: carries out `call`, or throws (std::invalid_argument for a name the cell does
  // not know; a bus driver std::runtime_error for a call nobody answered).
  virtual SimulationAnswer call(const SimulationCall& call) = 0;

  // The calls by their types, each one `call` (what SimulationCall's constructors say).
  void working_at(std::string_view actuator, std::string_view state) {
    call(SimulationCall::working_at(actuator, state));
  }
  void set_point(std::string_view sensor, std::string_view attribute, double value) {
    call(SimulationCall::set_point(sensor, attribute, value));
  }
  void new_cycle(std::string_view state) { call(SimulationCall::new_cycle(state)); }
  void arrived(std::string_view actuator, std::string_view state) {
    call(SimulationCall::arrived(actuator, state));
  }
  void teach(std::string_view state, const Pose& X_taught) { call(SimulationCall::teach(state, X_taught)); }
  void index(std::string_view state, std::string_view index_state) {
    call(SimulationCall::index(state, index_state));
  }
  void advance_working_copy(std::string_view state, std::string_view index_state) {
    call(SimulationCall::advance_working_copy(state, index_state));
  }
  void end_indexing(std::string_view state) { call(SimulationCall::end_indexing(state)); }
  void simulate_measurement_noise(std::string_view sensor, const Vector6& variance) {
    call(SimulationCall::simulate_measurement_noise(sensor, variance));
  }
  void simulate_system_noise(std::string_view state, const Vector6& variance, const Vector6& mean) {
    call(SimulationCall::simulate_system_noise(state, variance, mean));
  }
  void simulate_actuator_noise(std::string_view actuator, const Vector6& variance) {
    call(SimulationCall::simulate_actuator_noise(actuator, variance));
  }
  void simulate_offset(std::string_view state, const Vector6& offset) {
    call(SimulationCall::simulate_offset(state, offset));
  }
  void simulate_failure(std::string_view sensor, bool failed) {
    call(SimulationCall::simulate_failure(sensor, failed));
  }
  void simulate_contact(std::string_view sensor, std::string_view attribute, std::string_view state) {
    call(SimulationCall::simulate_contact(sensor, attribute, state));
  }
  void simulate_input(std::string_view device, std::string_view channel, bool on, double after_s) {
    call(SimulationCall::simulate_input(device, channel, on, after_s));
  }
  void wait(double seconds) { call(SimulationCall::wait(seconds)); }
  Pose true_location(std::string_view state) { return call(SimulationCall::true_location(state)).pose(); }
  Pose true_pose(std::string_view actuator) { return call(SimulationCall::true_pose(actuator)).pose(); }
  Vector6 true_error(std::string_view actuator, std::string_view state) {
    return call(SimulationCall::true_error(actuator, state)).six();
  }
  TrueNoise true_noise(std::string_view state, std::string_view sensor, std::string_view actuator) {
    return call(SimulationCall::true_noise(state, sensor, actuator)).true_noise();
  }
  double time_s() { return call(SimulationCall::time()).values[0]; }
};

}  // namespace slp
