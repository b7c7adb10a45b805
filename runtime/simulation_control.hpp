#pragma once
// The simulator's side channel (simulation.md): what the simulated cell must be told that a real
// cell learns from physics, the simulation statements, and the truth that studies compare against.
// Real devices have none of it: the engine holds a `SimulationControl*` that is null on devices and
// goes through Devices (device.hpp) for everything a real cell also does.
//
// Devices, sensors and states are named as defined (ignoring case). A name the simulated cell does
// not know is a programming error of the caller (the interpreter checks names before running) and
// throws std::invalid_argument naming it. None of these calls is on the feedback hot path.

#include <optional>
#include <stdexcept>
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

class SimulationControl {
 public:
  virtual ~SimulationControl() = default;

  // ---- What the engine tells the simulator

  // Readings from now on are of the true error between `actuator`'s pose and `state`'s true
  // location: the state of the statement being executed, or the last state reached (an empty name:
  // none, readings then see zero error).
  virtual void working_at(std::string_view actuator, std::string_view state) = 0;
  // The set-point of `attribute` of `sensor` in the statement being executed; readings are centred
  // on it (zero error reads as the set-point) until it is set again (0 before any).
  virtual void set_point(std::string_view sensor, std::string_view attribute, double value) = 0;
  // An actuator has arrived at `state` for a new cycle of the state (the approach of a MOVE TO has
  // ended): the state's drift grows by its mean (from its second cycle on) and a fresh deviation is
  // drawn.
  virtual void new_cycle(std::string_view state) = 0;
  // TEACH or a positions file gave `state` this taught value: the truth is anchored to it. A state
  // the cell does not know yet is added (no system noise).
  virtual void teach(std::string_view state, const Pose& X_taught) = 0;
  // `INDEX state BY index_state`: the program moved the state on by a pitch, and the truth moves
  // with it by the index state's true value (its taught coordinates plus its simulated offset).
  virtual void index(std::string_view state, std::string_view index_state) = 0;
  // The same for the working copy of `MOVE ... INDEXED BY` (model.md §12) ...
  virtual void advance_working_copy(std::string_view state, std::string_view index_state) = 0;
  // ... which `END INDEXING` discards.
  virtual void end_indexing(std::string_view state) = 0;

  // ---- The simulation statements (language.md)

  // True measurement noise variance, sensor frame (mm², deg²).
  virtual void simulate_measurement_noise(std::string_view sensor, const Vector6& variance) = 0;
  // True cycle-to-cycle variance of the state's location, and its drift per cycle.
  virtual void simulate_system_noise(std::string_view state, const Vector6& variance,
                                     const Vector6& mean) = 0;
  // True repeatability variance of every move of the actuator.
  virtual void simulate_actuator_noise(std::string_view actuator, const Vector6& variance) = 0;
  // The true location differs from the taught one by this fixed correction.
  virtual void simulate_offset(std::string_view state, const Vector6& offset) = 0;
  // FAILURE (true) / RECOVERY (false): the sensor's slave answers with an error code.
  virtual void simulate_failure(std::string_view sensor, bool failed) = 0;
  // `SIMULATE CONTACT OF attribute OF sensor AT state`: from now on the attribute reads a contact
  // with a rigid surface through the state's true location (simulation.md, *Contacts*). A cell
  // that cannot simulate one (the cell on the bus) throws std::invalid_argument saying so.
  virtual void simulate_contact(std::string_view sensor, std::string_view attribute, std::string_view state) {
    (void)sensor;
    (void)attribute;
    (void)state;
    throw std::invalid_argument("this cell does not simulate contacts (SIMULATE CONTACT)");
  }

  // ---- The truth (never used by the model except for `oracle` weighting and reports)

  virtual Pose true_location(std::string_view state) const = 0;
  virtual Pose true_pose(std::string_view actuator) const = 0;
  // The trace's error columns (cli.md): the actuator's true pose minus the state's true location,
  // as a correction vector (X_location + error = X_actuator).
  virtual Vector6 true_error(std::string_view actuator, std::string_view state) const = 0;
  virtual TrueNoise true_noise(std::string_view state, std::string_view sensor,
                               std::string_view actuator) const = 0;

  // ---- Time (simulation.md "Time")

  // Simulated seconds since the start of the run.
  virtual double time_s() const = 0;
  // `WAIT n SECONDS`.
  virtual void wait(double seconds) = 0;
};

}  // namespace slp
