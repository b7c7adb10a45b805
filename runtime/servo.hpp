#pragma once
// The servo (model.md §5, §6) and feed-forward (§7): what runs when a statement says which sensor
// readings must hold at an actuator's pose. Internal to the engine (engine_impl.hpp owns one).
//
// A servo is one cycle of every (state, sensor) pair its conditions name, in three parts:
//  - set_up:  each condition's sensor and attribute, the pair of (state, sensor), the world
//             correction a unit of the attribute asks for at the start pose (§2, §6), and the start
//             of each pair's cycle: the state filter's channels (state_filter.hpp; the default and
//             oracle), or §8's gain (the published weighting);
//  - iterate: read every sensor, turn each condition's error into its world correction, weight it
//             (the channel's gain for the whole six-vector, or K ⊙ c as published) and move by the
//             sum, until every condition is met or the move falls within tolerance or resolution;
//             The state filter instead stops by confidence (iterate_confident): it moves to the
//             posterior mean where that helps and reads again in place where it does not;
//  - finish:  the end of each pair's cycle (the filter's level, drift and noises, or §8–§9.5),
//             the records.
// A straight line's nodes are one cycle of the filter (Span): the first node begins it, the last
// ends it. Allocation-free once the first servos have sized its buffers.

#include <cmath>
#include <span>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "runtime/engine_impl.hpp"
#include "runtime/fusion.hpp"

namespace slp {

// c of model.md §2 for one reading: the world correction of a move of `size` along the attribute
// (servo.cpp). A translating attribute (q = 0) moves by R_world_sensor · (m p) wherever the point is;
// the general case goes through the change of frame about `p_world_point`.
Vector6 servo_world_correction(const Attribute& attribute, bool translating, double size,
                               const Eigen::Isometry3d& X_world_sensor, const Eigen::Vector3d& p_world_point);

// What a reading of the attribute measures of a world move at the start (channel_direction of its
// unit world correction before its mask, which h · unit = 1 holds for once the mask rescaled it).
Vector6 servo_channel_direction(const Attribute& attribute, bool translating,
                                const Eigen::Isometry3d& X_world_sensor,
                                const Eigen::Vector3d& p_world_point);

// A prior the cycle's readings contradict by more than its own spread (z² > 1) is not used for the
// stop (StateFilter::remaining; docs/model.md, "A wrong prior is found out").
extern const double prior_gate;

class Engine::Impl::Servo {
 public:
  explicit Servo(Impl& engine) : engine_(engine) {}

  // Which part of a filter cycle a servo is: the whole of it at a state, or a line's node.
  struct Span {
    bool begins;
    bool ends;
  };
  // The servo at the actuator's current pose. `state` is null for an (actuator, sensor) pair.
  // Returns what it found for the state's estimate: the filter's move of the level, or (published)
  // the mean of the readings referred to the start pose in the measured components. `watch`: the
  // safety levels around the statement (MotionGuard::stop, which throws to halt the servo), asked
  // after every correction move; its answer is not used (a servo has no UNTIL test). Null: none.
  Correction run(ActuatorSlot& actuator, StateSlot* state, std::span<const ServoCondition> conditions,
                 double speed_in, Span span = {true, true}, const MotionGuard* watch = nullptr);
  // §7: one reading of the components' attributes (all of one sensor) corrects the state's
  // estimate, one cycle of the pair; nothing moves.
  void feed_forward(std::span<const ServoCondition> components, State& state, const Actuator* actuator);
  // After run(), for the published long-term feedback (§10): r̂ of the state's pairs in the servo,
  // each in the components it measures.
  Vector6 mean_system_error(const State& state) const;

 private:
  // One condition of the servo being run.
  struct Condition {
    const ServoCondition* condition = nullptr;
    SensorSlot* sensor_slot = nullptr;
    std::size_t in_use = 0;  // its sensor's entry in sensors_in_use_
    const Attribute* attribute = nullptr;
    bool translating = false;        // q = 0: the world correction is R_world_sensor · (m p)
    Vector6 unit = Vector6::Zero();  // the world correction of one unit of move at the start (§6)
    // What the channel's reading measures of a world move (channel_direction of the unit before
    // its mask: the reading sees every component, whichever the mask lets it correct; h · unit = 1).
    Vector6 along = Vector6::Zero();
    Vector6 touched = Vector6::Zero();     // the components it constrains
    Vector6 correction = Vector6::Zero();  // c of this iteration
    Vector6 move = Vector6::Zero();        // the weighted correction
    bool met = false;
    // The state filter: the gain of the last reading and how far the cycle's moves have gone along
    // `unit`, in the attribute's move units.
    double gain = 1.0;
    double moved_along = 0.0;
    // The stop by confidence (docs/model.md, "Stopping by confidence"), along `unit`: the state's
    // tolerance there, the variance a move adds (the actuator's landing), and after each reading the
    // posterior of the remaining error (mean, standard deviation) and the probability that it is
    // within the tolerance.
    double tolerance_along = 0.0;
    double landing_variance = 0.0;
    double remaining = 0.0;
    double sd = 0.0;
    double confidence = 0.0;
    bool done = false;
    // Fusion (fusion.hpp): the group of conditions whose channels are parallel, measured by more
    // than one sensor or attribute: `group` indexes fused_ (-1: not fused), `lead` the condition
    // whose channel the group's estimate is kept along (its own index when it leads), `scale` α
    // (a move of 1 along this channel is α along the lead's), `jitter` the carrying actuator's
    // share of its reading variance (0: a static sensor), `gate` its sensor's χ² gate (0: none).
    int group = -1;
    std::size_t lead = 0;
    double scale = 1.0;
    double jitter = 0.0;
    double gate = 0.0;
    bool dropped = false;     // its sensor dropped out of the fused servo (out of range, failed)
    double level_move = 0.0;  // the channel's own move of the estimate at the cycle's end
    double seen = 0.0;        // this reading's start error along the channel (size + moved_along)
    int channel() const { return static_cast<int>(condition->attribute); }
    bool fused() const { return group >= 0; }
    bool leads(std::size_t self) const { return group < 0 || lead == self; }
  };

  // A sensor the servo reads, with its pair.
  struct SensorInUse {
    PairSlot* pair = nullptr;
    SensorSlot* sensor_slot = nullptr;
    const Eigen::Isometry3d* X_actuator_sensor = nullptr;  // null: a static sensor
    Eigen::Isometry3d X_world_sensor = Eigen::Isometry3d::Identity();
    SensorReply reply;
    Vector6 H = Vector6::Zero();      // the components its conditions measure (§2)
    Vector6 gain = Vector6::Zero();   // §8's K (published weighting)
    Vector6 moved = Vector6::Zero();  // H ⊙ (D₁ + … + Dⱼ): the moves of this cycle so far
  };

  // A condition's unit world correction, what its channel measures and the components it
  // touches, at X_world_sensor about p_world_point (its attribute set).
  void aim(Condition& c, const Eigen::Isometry3d& X_world_sensor, const Eigen::Vector3d& p_world_point) const;
  // ServoError (invalid_request) for a condition whose attribute's mask keeps nothing of what it
  // corrects here (docs/definitions.md, `mask`), before any pair of the servo is begun.
  void refuse_masked_away(const ServoCondition& condition, const SensorSlot& sensor,
                          const ActuatorSlot& actuator, const StateSlot* state) const;

  // ---- The three parts of run(); the stop by confidence is servo_confident.cpp.
  void set_up(ActuatorSlot& actuator, StateSlot* state, std::span<const ServoCondition> conditions,
              Span span);
  int iterate(ActuatorSlot& actuator, StateSlot* state, std::span<const ServoCondition> conditions,
              const MotionGuard* watch);
  // The state filter's loop: read, and move to the posterior mean where that raises the confidence,
  // else read again in place, until every condition is confident (or the iteration limit: an alarm).
  int iterate_confident(ActuatorSlot& actuator, StateSlot* state, std::span<const ServoCondition> conditions,
                        const MotionGuard* watch);
  // Its steps. Before the first reading: the quantile of the confidence asked, each condition's
  // landing variance and tolerance along its channel.
  void prepare_confident(const ActuatorSlot& actuator, const State* state, const Vector6& tolerance);
  // Each condition's reading of this iteration into its channel (a fused member out of range drops
  // out if others remain).
  void read_conditions(const ActuatorSlot& actuator);
  // Each condition done or not (a fused group by its lead); true when all are.
  bool decide_done(const Vector6& resolution);
  // The move to make: the sum of the moves of the conditions for which moving raises the confidence
  // (§6's intersection centre for dependent conditions); zero to read again in place.
  Vector6 confident_move(const ActuatorSlot& actuator, const State* state, const Vector6& tolerance);
  // Whether reading on in place cannot reach the confidence within the iterations left.
  bool futile_to_read_on(int iteration);
  // The stop at the limit (or a futile one): §5's fault for a condition without a tolerance that is
  // not met, else the servo's end with the confidence alarm.
  void stop_short(const ActuatorSlot& actuator, const State* state,
                  std::span<const ServoCondition> conditions, const Vector6& tolerance, int iteration,
                  bool futile);
  // Every sensor of the servo read once (a dynamic one's frame from the actuator's pose now).
  void read_sensors(const ActuatorSlot& actuator);
  // The correction move D: sent, the believed pose moved, D_j recorded per pair, the moves along
  // each condition's unit correction advanced.
  void correct_by(ActuatorSlot& actuator, const Vector6& D);
  // §6, dependent conditions: the centre of the intersection of the conditions' tolerance boxes
  // about their moves; ServoError (conflicting_conditions) naming the two that cannot be met
  // together.
  Vector6 intersection_centre(const ActuatorSlot& actuator, const State* state, const Vector6& tolerance);
  // After a reading: each condition's posterior of the remaining error and its confidence (its
  // tolerance_along set before the servo's first reading).
  void assess();
  // How many more readings in place the condition needs to reach the confidence asked (whose
  // quantile is one_sided_z_; infinite when its mean lies outside its band).
  double readings_to_confidence(const Condition& c);
  // The variance one more iteration's readings of the condition have (its group's, fused).
  double iteration_variance(const Condition& c);
  // The variance a motion of the actuator adds along the condition's channel (its repeatability and
  // resolution: the oracle's true one).
  double landing_variance(const Condition& c, const ActuatorSlot& actuator, const State* state) const;
  // The record's view of the conditions at the servo's end; raises the confidence alarm when the
  // servo ran out of iterations short of the confidence.
  // `unseen`: per component, the variance of the arm's landing that no channel of the servo sees
  // (in a component a channel touches but does not measure directly: the swing of a turn about a
  // pivot is the arm's translation, which a force angle does not read); zero for a feed-forward.
  // `about_pose`: the sd is the spread of the remaining error about the pose the arm stopped at (its
  // posterior mean may lie off it: a servo stops inside the band where a landing would do worse);
  // false for a feed-forward, whose state moves to the mean.
  ServoEnd servo_end(const State* state, const ActuatorSlot& actuator, bool at_limit,
                     const Vector6& unseen = Vector6::Zero(), bool about_pose = false);
  Vector6 unseen_landing(const ActuatorSlot& actuator, const State* state) const;
  // The actuator's noise the servo's landings add, per component (oracle: the true one).
  Vector6 landing_noise(const ActuatorSlot& actuator, const State* state) const;
  // The simulator's landing of a move, per component: its true noise plus the rounding to the
  // actuator's resolution grid (uniform: resolution² / 12), as simulation.md says a move is made.
  static Vector6 true_landing(const TrueNoise& truth, const ActuatorSlot& actuator);
  // The z² above which a prior is not used for the stop: prior_gate, or never for the oracle.
  double gate() const;
  Correction finish(ActuatorSlot& actuator, StateSlot* state, int moves, double servo_time_s, double speed_in,
                    Span span);
  // ServoError (not_converged): the servo still needed `move`, outside `tolerance` in the
  // components of `measured` it names, after `iterations` (`why`: the iteration limit, or that no
  // move helps).
  [[noreturn]] void not_converged(const ActuatorSlot& actuator, const State* state,
                                  std::span<const ServoCondition> conditions, const Vector6& move,
                                  const Vector6& measured, const Vector6& tolerance, int iterations,
                                  std::string_view why) const;
  // §5's stop: whether the move is below `limit` in every component of `measured`.
  static bool all_below(const Vector6& move, const Vector6& limit, const Vector6& measured) {
    for (int i = 0; i < 6; ++i) {
      if (measured[i] != 0.0 && !(std::abs(move[i]) < limit[i])) return false;
    }
    return true;
  }

  // ---- Fusion (fusion.hpp; docs/model.md, "Several sensors on one state").
  // Groups the conditions whose channels are parallel (the state filter only).
  void group_fused(const ActuatorSlot& actuator, const State* state);
  // Each group's prior: its channels' beliefs and level variances combined by precision, the part's
  // scatter once.
  // A line's later node goes on with the estimate its first node began, widened by the step.
  void begin_fused(bool begins, const ActuatorSlot& actuator, const State* state);
  // This iteration's readings of each group into its estimate (after the channels have read).
  void read_fused();
  // A sensor of the servo that cannot be used (a reading out of range, a failed read): it drops out
  // with an alarm when every condition of it is fused with a sensor still in use; returns whether
  // it dropped (else the fault is the caller's to throw).
  bool drop_out(std::size_t in_use, const std::exception& why);
  // The cycle's end: each group's level moves, combined by precision, move the estimate.
  Vector6 end_fused();
  // The pair's share of each fused component for the records (NaN where it is not fused).
  Vector6 fused_share(const SensorInUse& in_use) const;
  int fused_gated(const SensorInUse& in_use) const;  // its readings the groups' gates rejected

  // ---- The state filter's side.
  // A channel's noises: from the estimates (the definitions' values, then what was learned) or, in
  // oracle weighting, the simulator's truth.
  ChannelNoise channel_noise(const Condition& c, const ActuatorSlot& actuator, const State* state,
                             bool truth);
  void begin_filter_cycle(const SensorInUse& in_use, const ActuatorSlot& actuator, const State* state,
                          bool begins);
  Vector6 end_filter_cycle(const SensorInUse& in_use);  // a fused group's conditions: level_move only
  void keep_filter_cycle(const SensorInUse& in_use);    // a line's node: the moves so far, for the next
  void show_filter_cycle(const SensorInUse& in_use);    // the channels as K, P, u, v for the records
  void keep_channel_noise(const Condition& c, const ChannelNoise& estimate);  // into the estimates (§11)

  // ---- Readings.
  // The condition's attribute in its sensor's latest reply; §11: refused at the edge of the range.
  double condition_reading(const Condition& c) const;
  void record_readings();  // published: y of this iteration for every pair (PairWork::readings)
  std::size_t index_of(const SensorInUse& in_use) const {
    return static_cast<std::size_t>(&in_use - sensors_in_use_.data());
  }

  // ---- Feed-forward, with the state filter and as published.
  // The components must be valid (feed_forward checks them: one sensor, each attribute once).
  void feed_forward_filtered(PairSlot& pair, ActuatorSlot& actuator, StateSlot& state,
                             std::span<const ServoCondition> components,
                             const Eigen::Isometry3d& X_world_sensor);
  void feed_forward_published(PairSlot& pair, ActuatorSlot& actuator, StateSlot& state,
                              std::span<const ServoCondition> components,
                              const Eigen::Isometry3d& X_world_sensor);
  // ServoError unless the components are a feed-forward's: at least one, one sensor, each
  // attribute once, their corrections at the state pairwise orthogonal.
  void check_feed_forward(std::span<const ServoCondition> components, const Eigen::Isometry3d& X_world_sensor,
                          const State& state);

  // The highest confidence the conditions' statements ask (ServoCondition::confidence), else the
  // options'.
  double asked_confidence(std::span<const ServoCondition> conditions) const;

  Impl& engine_;
  // Buffers of the servo being run, kept between servos so that a servo allocates nothing.
  std::vector<Condition> conditions_;
  std::vector<SensorInUse> sensors_in_use_;
  std::vector<Vector6> scratch_unit_, scratch_moves_, scratch_touched_;
  std::vector<FusedEstimate> fused_;  // one per group (its first `groups_` used)
  std::vector<FusedEstimate::Reading> fused_readings_;
  int groups_ = 0;
  Vector6 measured_ = Vector6::Zero();  // the components any sensor of the servo measures
  ServoEnd end_;                        // of the servo being run, for its records
  int readings_ = 0;                    // readings of the servo being run
  double asked_ = default_confidence;   // the confidence the servo being run asks (asked_confidence)
  double quantile_of_ = -1.0;           // the confidence one_sided_z_ is the quantile of
  double one_sided_z_ = 0.0;            // Φ⁻¹(C), for readings_to_confidence
  bool orthogonal_ = true;              // its conditions' corrections are independent (§6)
};

}  // namespace slp
