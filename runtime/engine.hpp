#pragma once
// The servo engine: sensor-level motion made real (model.md §4–7, §9.5, §10–13). One Engine per run
// (no globals). It holds what the run learns — every (state, sensor) pair's Kalman filter, the
// sensor, actuator and state noises, the long-term feedback of every state — and talks to the cell
// only through Devices (device.hpp); on the simulated cell it also tells the simulator, through
// SimulationControl, what a real cell would learn from physics.
//
// Every statement-level operation that fails halts every actuator first (command 12, or 13 when
// the failure happened during a motion statement: move_to, servo, move_by, move_straight), then
// throws: DeviceError (device.hpp) for a slave's fault, ServoError for a servo that cannot do what
// it was asked, LearnedModelError (learned_model.hpp) for a model file that cannot be written or
// read. A stop asked for from outside (EngineOptions::stop) unwinds the same way as
// StopError (stop_request.hpp), with command 12 (13 only for an emergency stop). All derive from
// std::runtime_error with a message in words naming what failed.
//
// Names are resolved by the caller: the operations take references to the definitions (those of
// the InstalledTask and StateTable given to the constructor) and attribute indices. A feedback
// iteration allocates nothing and looks nothing up by name.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "runtime/actuator.hpp"
#include "runtime/alarm.hpp"
#include "runtime/confidence.hpp"
#include "runtime/correction.hpp"
#include "runtime/device.hpp"
#include "runtime/installed_task.hpp"
#include "runtime/kalman_pair.hpp"
#include "runtime/learned_model.hpp"
#include "runtime/long_term_feedback.hpp"
#include "runtime/pose.hpp"
#include "runtime/search_pattern.hpp"
#include "runtime/sensor.hpp"
#include "runtime/simulation_control.hpp"
#include "runtime/state.hpp"
#include "runtime/stop_request.hpp"
#include "runtime/vector6.hpp"

namespace slp {

// One condition of an ACHIEVING clause: `set_point IN attribute OF sensor`. (Named ServoCondition,
// not Condition: grammar/ast.hpp has the syntax node `Condition` in the same namespace.)
struct ServoCondition {
  const Sensor* sensor = nullptr;  // a sensor of the engine's InstalledTask
  std::size_t attribute = 0;       // index into sensor->attributes()
  double set_point = 0.0;          // sensor units
  // The statement's `WITH c % CONFIDENCE` (0 < c < 1, a fraction): the state filter's stop asks
  // for it in place of EngineOptions::confidence. None: the options'. A servo of several
  // conditions asks the highest of theirs.
  std::optional<double> confidence = std::nullopt;
};

struct EngineOptions {
  // simulation.md "Modes of weighting". `thesis` weighting does not by itself choose the thesis
  // long-term feedback: the caller sets `feedback` (cli.md `--weighting thesis` implies it).
  Weighting weighting = Weighting::adaptive;
  FeedbackMode feedback = FeedbackMode::default_mode;  // model.md §10
  // How adaptive and oracle weighting weight and estimate: the state filter (state_filter.hpp, the
  // default) or the published equations' estimators (kalman_pair.hpp); `thesis` weighting is the
  // published equations and always uses Estimator::published.
  Estimator estimator = Estimator::filter;
  int iteration_limit =
      100;  // moves per servo (model.md §5), >= 0; the state filter: readings after the first
  // The state filter's stop rule (docs/model.md, "Stopping by confidence"): a condition is met when
  // the remaining error is within the state's tolerance with at least this probability (0 < C < 1).
  double confidence = default_confidence;
  double alarm_factor = 5.0;  // model.md §11: alarm above factor × initial
  // model.md §13: when set, the learned model is written here at the end of every program cycle
  // (write a new file, fsync, rename over the old).
  std::optional<std::filesystem::path> learned_model;
  // Start from the model at `learned_model` (cli.md `--resume`): read in the constructor, which
  // throws LearnedModelError when it cannot be read or belongs to another task or state set.
  bool resume = false;
  // Asked before every device command and reading and at every servo iteration (stop_request.hpp):
  // when it says stop, every actuator is halted (command 12; 13 for an emergency) and StopError is
  // thrown. Null: nothing stops a run from outside. Must outlive the engine.
  const StopRequest* stop = nullptr;
  // The longest increment of a guarded motion (language.md, *Guarded motion*) when the statement
  // does not give its steps: the guard is read at least every this many mm and degrees.
  double guard_step_mm = 1.0;
  double guard_step_deg = 1.0;
};

// The guard of a motion (language.md, *Guarded motion* and *SAFETY*). `stop()` is asked before
// the motion starts and after each of its increments (and of a servo's, every correction move):
// true stops the motion there (its UNTIL test holds); to halt it on a safety level, `stop()`
// throws ServoError (safety_level). A servo's guard holds safety levels alone. `until` is the
// UNTIL test as written, for the fault of a motion that ends without it holding (guard_not_met);
// empty when the guard holds only safety levels, and the motion then goes on to its end.
// `increments`: how many equal increments the motion is cut into (IN n STEPS); 0: as many as
// EngineOptions' guard step asks for.
struct MotionGuard {
  std::function<bool()> stop;
  std::string until;
  int increments = 0;
};

// What a guarded motion did: whether its guard stopped it, and after how many increments.
struct GuardOutcome {
  bool met = false;
  int increments = 0;
};

// A search for a lost part (language.md, *SEARCH*): the attributes that must read within their
// permitted range where the part is, and the pattern of points to look at around the state.
// (Named SearchReading: grammar/ast.hpp has the syntax node `SearchedAttribute`.)
struct SearchReading {
  const Sensor* sensor = nullptr;  // a sensor of the engine's InstalledTask
  std::size_t attribute = 0;       // index into sensor->attributes()
};

// A sensor's reply at a search's point, as the UNTIL test is given it.
struct SearchPointReading {
  const Sensor* sensor = nullptr;
  const SensorReply* reply = nullptr;
};

struct SearchRequest {
  SearchPattern pattern = SearchPattern::spiral;
  // REMEMBERING (docs/model.md, "The search that remembers"): the points nearest the places the
  // part was found at in past searches of the state first, the pattern's order for the rest.
  bool remembering = false;
  double radius_mm = 0.0;  // the half-width of the square searched (WITHIN)
  double step_mm = 0.0;    // between neighbouring points (STEP)
  std::span<const SearchReading> attributes;
  // The UNTIL test, asked at a point where every attribute reads in range; empty: none. A reading
  // out of range while it is evaluated means the part is not at that point either. It is given the
  // point's readings, one reply per sensor of the attributes, so that it reads those sensors no
  // more (one request per sensor per point: language.md, *SEARCH*).
  std::function<bool(std::span<const SearchPointReading>)> until;
  // What was looked for, for the fault's message: "`xerror OF ircc` in range".
  std::string looked_for;
  // Safety levels around the statement (MotionGuard::stop), asked after every move; or null.
  const MotionGuard* safety = nullptr;
};

// Where a search found the part: after how many points (the state itself is the first), and the
// offset of that point from the state's estimate as it was, by which the estimate has moved.
struct SearchOutcome {
  int points = 0;
  Correction offset;
};

// A servo that cannot do what it was asked (model.md §5, §6), or an operation the definitions do
// not allow. The message names the pair, the component and the conditions.
class ServoError : public std::runtime_error {
 public:
  enum class Kind {
    not_converged,           // more moves than the iteration limit (model.md §5)
    conflicting_conditions,  // non-orthogonal conditions whose tolerance boxes do not meet (§6)
    not_applicable,          // the sensor has no relationship with the actuator
    invalid_request,         // a condition without a sensor, a straight move in 0 steps, ...
    not_finite,              // a state's estimate would become a pose that is not finite
    guard_not_met,           // a guarded motion ended without its UNTIL test holding
    safety_level,            // a SAFETY WHEN test held during a motion: halted there
    search_not_found,        // a SEARCH visited every point of its pattern without finding the part
  };
  ServoError(Kind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  Kind kind() const { return kind_; }
  // The faults that halt the actuators with command 12, even during a motion: nothing failed,
  // the motion was stopped where the program said (language.md, *Guarded motion*).
  bool controlled() const {
    return kind_ == Kind::guard_not_met || kind_ == Kind::safety_level || kind_ == Kind::search_not_found;
  }

 private:
  Kind kind_;
};

// What one servo cycle of one pair did: one row of `--trace` (cli.md).
struct ServoRecord {
  int program_cycle = 0;         // begin_program_cycle()'s n (the trace's `cycle`)
  int pair_cycle = 0;            // 1 for the pair's first cycle
  const State* state = nullptr;  // null for an (actuator, sensor) pair (model.md §5)
  const Actuator* actuator = nullptr;
  const Sensor* sensor = nullptr;
  int iterations = 0;            // moves made in the feedback phase (W of model.md §9)
  double servo_time_s = 0.0;     // simulated seconds on the simulated cell, else wall clock
  double speed_in = 100.0;       // s(X) of the approach before the servo (percent, §3)
  double speed_out = 100.0;      // s(X) after the cycle: the next departure's speed
  Vector6 gain;                  // K of the cycle
  Vector6 covariance;            // P⁺ after the cycle
  Vector6 measurement_noise;     // v after the cycle
  Vector6 system_noise;          // u after the cycle
  Vector6 mean_system_error;     // r̂ after the cycle
  std::optional<Vector6> error;  // simulation only: true pose − true location (correction)
  int readings = 0;              // sensor readings the servo (or feed-forward) took
  // The state filter only: the posterior standard deviation of the remaining error at the servo's
  // end (the arm's pose against where the part is; after a feed-forward the estimate's) per
  // component, NaN where no channel measures it; and the lowest confidence of its channels that the
  // error is within tolerance (docs/model.md, "Stopping by confidence").
  std::optional<Vector6> sd;
  std::optional<double> confidence;
  std::optional<bool>
      within_tolerance;  // simulation: |error| ≤ tolerance where a sensor measures (sd, else K ≠ 0)
  std::optional<Vector6> share;  // a fused servo: the pair's share per component (ServoEnd::share)
};

// What a servo's end says beyond its moves, for the record (the state filter's).
struct ServoEnd {
  int readings = 0;
  std::optional<Vector6> sd;
  std::optional<double> confidence;
  double asked = default_confidence;  // the confidence the servo asked (its statement's, or the options')
  // A fused servo (docs/model.md, "Several sensors on one state"): the pair's share of the reading
  // information in each component its group measures, NaN elsewhere; none: nothing fused.
  std::optional<Vector6> share;
  int gated = 0;  // the pair's readings its gate rejected in the servo (`gate ATTR: P`)
};

// Per-pair aggregates for `--summary json` and the human report (cli.md).
struct PairStatistics {
  int cycles = 0;
  long long iterations_total = 0;
  int iterations_max = 0;
  double servo_time_total_s = 0.0;
  double servo_time_max_s = 0.0;
  int error_samples = 0;                        // cycles with a true error (simulation)
  Vector6 error_sum_squares = Vector6::Zero();  // Σ error², per component
  Vector6 error_max_abs = Vector6::Zero();      // max |error|, per component
  long long readings_total = 0;                 // sensor readings over every cycle
  int within_samples = 0;                       // cycles with a true error and a tolerance to test
  int within_tolerance = 0;                     // of them, ends within tolerance (simulation)
  int confidence_samples = 0;                   // cycles with a confidence (the state filter)
  double confidence_total = 0.0;
  int unconfirmed = 0;  // servos that reached the iteration limit short of the confidence asked
  // Fused servos: per component, the ends where the pair shared a fused estimate and its shares' sum.
  Vector6 share_samples = Vector6::Zero();
  Vector6 share_total = Vector6::Zero();
  long long gated = 0;  // readings rejected by a fused servo's gate

  double readings_mean() const { return cycles ? double(readings_total) / cycles : 0.0; }
  double within_share() const { return within_samples ? double(within_tolerance) / within_samples : 0.0; }
  double confidence_mean() const { return confidence_samples ? confidence_total / confidence_samples : 0.0; }

  double iterations_mean() const { return cycles ? double(iterations_total) / cycles : 0.0; }
  double servo_time_mean_s() const { return cycles ? servo_time_total_s / cycles : 0.0; }
  Vector6 error_rms() const;  // zero without samples
};

// A (state, sensor) pair, or an (actuator, sensor) pair before the actuator reached a state.
struct ServoPair {
  const State* state = nullptr;        // null: an (actuator, sensor) pair
  const Actuator* actuator = nullptr;  // that actuator; for a state pair, the last one to servo
  const Sensor* sensor = nullptr;
  KalmanPair filter;  // K, P, u, v, r̂, Y, Y'
  PairStatistics statistics;
};

// Told of every servo record and alarm as it happens (`--trace`, warnings).
class EngineObserver {
 public:
  virtual ~EngineObserver() = default;
  virtual void servo_cycle(const ServoRecord& /*record*/) {}
  virtual void alarm(const Alarm& /*alarm*/) {}
};

class Engine {
 public:
  // `simulation` is null on real devices. The definitions, the devices and the observer must
  // outlive the engine. Throws LearnedModelError when options.resume cannot be honoured.
  Engine(const InstalledTask& task, StateTable& states, Devices& devices, SimulationControl* simulation,
         EngineOptions options = {});
  ~Engine();
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  void set_observer(EngineObserver* observer);  // null: none

  // ---- Sensor-level motion (language.md)

  // MOVE act TO state [INDEXED BY index] [ACHIEVING conds]: the transfer of model.md §4 (leave
  // along the current state's departure at s(X₁) when the actuator stands at a state, gross motion
  // to X₂.INT at the preset speed, approach to X₂ at s(X₂); the first move of a run starts at the
  // gross phase; command 1 before a phase whose speed differs from the last one sent), then with
  // conditions the servo of §5/§6 as one cycle of every (state, sensor) pair involved, then
  // long-term feedback (§10). With `index_state`, X₂ is the state's working copy, advanced by the
  // index state after the move and its servo (§12).
  //
  // With a `guard`, every phase of the transfer is a straight line (command 10) cut into
  // increments, the guard asked after each; stopped by it, the actuator stands where it stopped
  // (not at the state: no servo, no new cycle of the state); ended without its UNTIL test
  // holding, ServoError (guard_not_met). A guard of safety levels alone also watches the servo:
  // asked after every one of its correction moves (the transfer's last increment is the look
  // before its first).
  GuardOutcome move_to(const Actuator& actuator, State& state,
                       std::span<const ServoCondition> conditions = {}, const State* index_state = nullptr,
                       const MotionGuard* guard = nullptr);
  // MOVE act ACHIEVING conds: no transfer; the pair is (state last reached, sensor), or
  // (actuator, sensor) before the actuator has reached any state. A guard (safety levels) is
  // asked before the servo's first move and after every one of its correction moves.
  void servo(const Actuator& actuator, std::span<const ServoCondition> conditions,
             const MotionGuard* guard = nullptr);
  // MOVE act BY vector: one relative move (command 5), world frame; with a guard, equal relative
  // moves of at most the guard step, the guard asked after each.
  GuardOutcome move_by(const Actuator& actuator, const Correction& correction,
                       const MotionGuard* guard = nullptr);
  // MOVE act STRAIGHT TO state [IN n STEPS ACHIEVING conds]: straight-line motion (command 10) in
  // `steps` equal segments from the current pose to the state's estimate; with conditions a servo
  // at every node including the end, each one cycle of the (state, sensor) pairs; a correction
  // found at a node carries on to the following nodes. Long-term feedback after the last node.
  // With a guard the nodes are its increments (guard->increments, IN n STEPS), or without steps
  // given increments of at most the guard step; stopped early, the actuator is not at the state.
  // With conditions and a guard (safety levels), the guard is asked at every node and after every
  // correction move of the node's servo.
  GuardOutcome move_straight(const Actuator& actuator, State& state, int steps = 1,
                             std::span<const ServoCondition> conditions = {},
                             const MotionGuard* guard = nullptr);
  // SEARCH act AROUND state IN pattern WITHIN r STEP s FOR attributes [UNTIL test] (search.cpp,
  // language.md *SEARCH*): the transfer to the state's estimate as MOVE TO does (guarded by the
  // safety levels when there are some), then the pattern's points in the plane x–y of the world
  // through the estimate, each a straight line (command 10) from the last at the speed of the
  // approach; at the state and after every move one reading of each sensor named, until every
  // attribute reads within its range (and the UNTIL test holds). There the actuator stays, and the
  // state's estimate moves by the point's offset (as SHIFT would), the actuator standing at it: the
  // next MOVE TO the state servos from where the part is. Not found at any point: ServoError
  // (search_not_found), the actuators halted with command 12. Bounds that search_bounds_problem
  // refuses: ServoError (invalid_request).
  SearchOutcome search(const Actuator& actuator, State& state, const SearchRequest& request);
  // FEED-FORWARD ERROR BETWEEN attribute OF sensor AND set_point TO state (model.md §7): one
  // reading, X ← X + K ⊙ c on the state's current value (the working copy while indexing), one
  // cycle of the (state, sensor) pair with the single move K ⊙ c. Nothing moves. For a dynamic
  // sensor (and for the simulator's context) `actuator` is the one carrying or facing the sensor;
  // null: the only actuator related to the sensor (ServoError when there is none or several).
  void feed_forward(const Sensor& sensor, std::size_t attribute, double set_point, State& state,
                    const Actuator* actuator = nullptr);
  // FEED-FORWARD ERROR BETWEEN a OF sensor AND s₁, b OF sensor AND s₂, ... TO state: as above with
  // every attribute (`components`, each a set-point of one attribute, all of one sensor, no
  // attribute twice) taken from the same readings, one cycle of the pair that corrects the state
  // by the sum of the attributes' corrections. ServoError (invalid_request) for no components, two
  // sensors or an attribute twice; (conflicting_conditions) when two attributes' corrections are
  // not independent (not pairwise orthogonal, model.md §6): the cycle could not tell them apart.
  void feed_forward(std::span<const ServoCondition> components, State& state,
                    const Actuator* actuator = nullptr);
  // `attribute OF sensor`: one reading, checked (count, terminator, range); returns the value. The
  // simulator centres it on the attribute's last set-point.
  double read(const Sensor& sensor, std::size_t attribute);
  // One reading of every attribute of `sensor` into `reply`, checked (count, terminator): what
  // the language's reading scope keeps for a statement (language.md, *Expressions*).
  void read(const Sensor& sensor, SensorReply& reply);
  // SENSOR sensor OFF / ON (docs/language.md): a sensor switched off is never read; every read of it
  // (a servo's, a feed-forward's, a search's, an expression's) is a DeviceError (switched_off)
  // naming `where` (`SENSOR edge OFF` at line 12), and a fused servo goes on without it with the
  // `dropped` alarm. Every sensor is on when the run starts; a switch lasts until the next, from
  // one program cycle to the next (as an output's level does).
  void switch_sensor(const Sensor& sensor, bool on, std::string where = {});
  bool sensor_on(const Sensor& sensor) const;
  // The value of `attribute` in a reply read() took, checked against the attribute's range (a
  // DeviceError, after halting every actuator, when outside it).
  double attribute_value(const Sensor& sensor, const SensorReply& reply, std::size_t attribute);
  // The same value as the sensor reported it, inside its range or not (a safety level compares
  // that: language.md, *SAFETY WHEN*); the attribute must be one the reply carries.
  double reported_value(const Sensor& sensor, const SensorReply& reply, std::size_t attribute);

  // ---- Low-level motion and state arithmetic

  void set_speed(const Actuator& actuator, double percent);         // command 1 now; the preset speed
  void set_acceleration(const Actuator& actuator, double percent);  // command 2
  void initialise(const Actuator& actuator);                        // command 11
  void halt(const Actuator& actuator);                              // command 12
  void emergency_stop(const Actuator& actuator);                    // command 13
  // Every actuator of the task, command 13 (emergency) or 12; never throws (a fault is already
  // being reported when this is called). Used by ABORT and on every error.
  void halt_all(bool emergency) noexcept;
  // DEFINE state AS POSITION OF actuator: command 4; the reply's pose is taught to the state.
  void define_state(State& state, const Actuator& actuator);
  // TEACH state AS pose: taught value and estimate; the simulator's truth is anchored to it.
  void teach(State& state, const Pose& X_taught);
  // SHIFT state BY correction: the estimate moves by it.
  void shift(State& state, const Correction& correction);
  // INDEX state BY index_state: the estimate moves by the index state's estimate as a correction.
  void index(State& state, const State& index_state);
  // END INDEXING state: the working copy is discarded.
  void end_indexing(State& state);

  // ---- Program cycles (cli.md --cycles)

  void begin_program_cycle(int n);  // n = 1, 2, ...: the `cycle` of records and alarms
  // Writes the learned model when options.learned_model is set (LearnedModelError on failure).
  void end_program_cycle();
  int program_cycle() const { return program_cycle_; }
  // Program cycles ended so far, counting those of the runs a resumed learned model comes from.
  std::int64_t program_cycles_completed() const;

  // ---- The learned model (model.md §13, learned_model.hpp)

  LearnedModel learned_model() const;
  // Replaces what the engine has learned; throws LearnedModelError when the model's fingerprints
  // are not those of this engine's task and states, or it names unknown items.
  void restore(const LearnedModel& model);
  void write_learned_model(const std::filesystem::path& path) const;
  void load_learned_model(const std::filesystem::path& path);

  // ---- Observability (cli.md trace, summary and report)

  // Every pair, in order of first use. References stay valid as pairs are added.
  std::vector<const ServoPair*> pairs() const;
  const ServoPair* find_pair(const State& state, const Sensor& sensor) const;
  const ServoPair* find_pair(const Actuator& actuator, const Sensor& sensor) const;
  const std::vector<Alarm>& alarms() const;
  // The current estimates of the noises (mm², deg²): a sensor's in its own frame, an actuator's and
  // a state's in the world frame (model.md §9.5).
  const Vector6& sensor_noise(const Sensor& sensor) const;
  const Vector6& actuator_noise(const Actuator& actuator) const;
  const Vector6& state_noise(const State& state) const;
  const LongTermFeedback& feedback(const State& state) const;
  // Where the engine believes the actuator is (none before its pose is known).
  std::optional<Pose> pose(const Actuator& actuator) const;
  // `x OF act`: where the actuator is, asked with command 7 when the engine does not know yet.
  Pose current_pose(const Actuator& actuator);
  // The state the actuator last reached (null before any).
  const State* last_state(const Actuator& actuator) const;
  // Simulated seconds since the start (none on real devices).
  std::optional<double> simulated_time_s() const;
  const EngineOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int program_cycle_ = 1;
};

}  // namespace slp
