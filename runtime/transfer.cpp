// Transfers between states (model.md §4) and straight-line motion in equal segments with a servo
// at every node (language.md, MOVE ... STRAIGHT TO ... IN n STEPS ACHIEVING).

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <Eigen/Geometry>

#include "runtime/engine_impl.hpp"
#include "runtime/servo.hpp"
#include "runtime/speed.hpp"

namespace slp {
namespace {

bool is_zero(const Correction& c) { return c.translation.isZero(0.0) && c.rotation.isZero(0.0); }

// The pose a fraction `f` of the way from X_from to X_to along the straight line: translation
// interpolated linearly, rotation along the shortest turn (slerp).
Eigen::Isometry3d interpolate(const Eigen::Isometry3d& X_from, const Eigen::Isometry3d& X_to, double f) {
  const Eigen::Quaterniond q_from(X_from.linear());
  const Eigen::Quaterniond q_to(X_to.linear());
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q_from.slerp(f, q_to).toRotationMatrix();
  X.translation() = X_from.translation() + f * (X_to.translation() - X_from.translation());
  return X;
}

}  // namespace

double Engine::Impl::fine_speed(const StateSlot& state, const Correction& departure) const {
  // model.md §3: confidence from the P of the state's most recently used pair (1 if never servoed).
  const Vector6 P = state.last_pair ? state.last_pair->filter.covariance() : Vector6::Zero();
  return fine_motion_speed(normalised_velocity(sensitivity(state.state->tolerance()), confidence(P)),
                           departure);
}

double Engine::Impl::transfer(ActuatorSlot& actuator, StateSlot& state, const Pose& X2) {
  const int address = actuator.identity.address;
  const Correction& d2 = state.state->departure();

  // 1. Leave along the departure of the state the actuator stands at, at s(X₁). The leave starts
  //    where the actuator actually is (its servo may have moved it off the estimate), so that it
  //    is a pure motion along d₁.
  if (actuator.at_state && actuator.last_state && actuator.pose_known) {
    const State& X1 = *actuator.last_state;
    if (!is_zero(X1.departure())) {
      StateSlot& from = state_slot(X1);
      send_speed(actuator, fine_speed(from, X1.departure()));
      const Pose leave = Pose::from_transform(actuator.X_world_actuator) + X1.departure();
      command(actuator, ActuatorRequest::move_to(address, {}, leave, ActuatorCommand::move_to_state_line));
      actuator.X_world_actuator = leave.transform();
    }
  }
  // The actuator is between states from here until the approach ends.
  actuator.at_state = false;

  // 2. Gross motion to X₂.INT at the preset speed (straight to X₂ when it has no departure).
  const bool fine_phase = !is_zero(d2);
  send_speed(actuator, actuator.preset_speed);
  if (fine_phase) {
    const Pose intermediate = X2 + d2;
    command(actuator, ActuatorRequest::move_to(address, {}, intermediate, ActuatorCommand::move_to_state));
  } else {
    command(actuator,
            ActuatorRequest::move_to(address, state.state->name(), X2, ActuatorCommand::move_to_state));
  }

  // 3. Approach X₂ along its departure vector at s(X₂).
  const double approach_speed = fine_speed(state, d2);
  if (fine_phase) {
    send_speed(actuator, approach_speed);
    command(actuator,
            ActuatorRequest::move_to(address, state.state->name(), X2, ActuatorCommand::move_to_state_line));
  }
  actuator.X_world_actuator = X2.transform();
  actuator.pose_known = true;
  actuator.last_state = state.state;
  actuator.at_state = true;
  return approach_speed;
}

int Engine::Impl::increments_for(const Correction& motion, const MotionGuard& guard) const {
  if (guard.increments > 0) return guard.increments;
  const double by_length = motion.translation.norm() / options.guard_step_mm;
  const double by_turn = motion.rotation.norm() / options.guard_step_deg;
  const double n = std::ceil(std::max({by_length, by_turn, 1.0}) - 1e-9);
  // A motion of a kilometre is a million increments: a bound, not a case (language.md).
  return static_cast<int>(std::min(n, 1e6));
}

bool Engine::Impl::guarded_line(ActuatorSlot& actuator, const Pose& X_to, std::string_view name,
                                const MotionGuard& guard, int increments, GuardOutcome& outcome) {
  const Eigen::Isometry3d X_from = actuator.X_world_actuator;
  for (int i = 1; i <= increments; ++i) {
    const Pose node =
        i == increments ? X_to
                        : Pose::from_transform(interpolate(X_from, X_to.transform(), double(i) / increments));
    command(actuator,
            ActuatorRequest::move_to(actuator.identity.address, i == increments ? name : std::string_view(),
                                     node, ActuatorCommand::move_to_state_line));
    actuator.X_world_actuator = node.transform();
    ++outcome.increments;
    if (guard.stop()) {
      outcome.met = true;
      return true;
    }
  }
  return false;
}

std::optional<double> Engine::Impl::guarded_transfer(ActuatorSlot& actuator, StateSlot& state, const Pose& X2,
                                                     const MotionGuard& guard, GuardOutcome& outcome) {
  ensure_pose(actuator);
  if (guard.stop()) {
    outcome.met = true;
    return std::nullopt;
  }
  const auto line = [&](const Pose& X_to, std::string_view name) {
    const Correction motion = difference(X_to, Pose::from_transform(actuator.X_world_actuator));
    return guarded_line(actuator, X_to, name, guard, increments_for(motion, guard), outcome);
  };
  const Correction& d2 = state.state->departure();
  // 1. Leave, as transfer() does.
  if (actuator.at_state && actuator.last_state) {
    const State& X1 = *actuator.last_state;
    if (!is_zero(X1.departure())) {
      StateSlot& from = state_slot(X1);
      send_speed(actuator, fine_speed(from, X1.departure()));
      actuator.at_state = false;
      if (line(Pose::from_transform(actuator.X_world_actuator) + X1.departure(), {})) return std::nullopt;
    }
  }
  actuator.at_state = false;
  // 2. The gross motion, as a straight line: a guard can only be read along a known path.
  const bool fine_phase = !is_zero(d2);
  send_speed(actuator, actuator.preset_speed);
  if (line(fine_phase ? X2 + d2 : X2, fine_phase ? std::string_view() : state.state->name()))
    return std::nullopt;
  // 3. The approach.
  const double approach_speed = fine_speed(state, d2);
  if (fine_phase) {
    send_speed(actuator, approach_speed);
    if (line(X2, state.state->name())) return std::nullopt;
  }
  actuator.X_world_actuator = X2.transform();
  actuator.last_state = state.state;
  actuator.at_state = true;
  return approach_speed;
}

void Engine::Impl::guard_not_met(const ActuatorSlot& actuator, const MotionGuard& guard,
                                 const GuardOutcome& outcome) const {
  const Vector6 at = Pose::from_transform(actuator.X_world_actuator).vector();
  throw ServoError(
      ServoError::Kind::guard_not_met,
      fmt::format("guarded motion of `{}` ended without `{}` holding ({} increment{}); it stopped "
                  "at ({:.6g}, {:.6g}, {:.6g}, {:.6g}, {:.6g}, {:.6g})",
                  actuator.identity.name, guard.until, outcome.increments, outcome.increments == 1 ? "" : "s",
                  at[0], at[1], at[2], at[3], at[4], at[5]));
}

void Engine::Impl::move_straight(ActuatorSlot& actuator, StateSlot& state, int steps,
                                 std::span<const ServoCondition> conditions, const MotionGuard* guard) {
  if (steps < 1) {
    throw ServoError(
        ServoError::Kind::invalid_request,
        fmt::format("a straight move to `{}` needs at least 1 step, not {}", state.state->name(), steps));
  }
  State& target = *state.state;
  ensure_pose(actuator);
  const Pose X_start = target.current();
  const Eigen::Isometry3d X_from = actuator.X_world_actuator;
  const Eigen::Isometry3d X_to = X_start.transform();
  // The state's part is presented once for the whole line (its fresh deviation holds at every node).
  tell(SimulationCall::arrived(actuator.identity.name, target.name()));
  actuator.at_state = false;
  send_speed(actuator, actuator.preset_speed);

  // A correction found at a node carries on: each node is reached by the nominal step from where
  // the previous node's servo left the actuator.
  Eigen::Isometry3d X_nominal_previous = X_from;
  Correction found_by_filter;
  for (int node = 1; node <= steps; ++node) {
    const Eigen::Isometry3d X_nominal =
        node == steps ? X_to : interpolate(X_from, X_to, double(node) / steps);
    const Eigen::Isometry3d step = X_nominal * X_nominal_previous.inverse();  // world-frame motion
    const Eigen::Isometry3d X_node = step * actuator.X_world_actuator;
    X_nominal_previous = X_nominal;
    const Pose node_pose = Pose::from_transform(X_node);
    command(actuator,
            ActuatorRequest::move_to(actuator.identity.address,
                                     node == steps ? std::string_view(target.name()) : std::string_view(),
                                     node_pose, ActuatorCommand::move_to_state_line));
    actuator.X_world_actuator = X_node;
    if (guard) guard->stop();  // safety levels, at every node and after its servo's every move
    if (!conditions.empty()) {
      if (node < steps) error_reference = difference(Pose::from_transform(X_nominal), X_start);
      struct Reset {
        std::optional<Correction>& offset;
        ~Reset() { offset.reset(); }
      } reset{error_reference};
      found_by_filter =
          servo->run(actuator, &state, conditions, actuator.preset_speed, {node == 1, node == steps}, guard);
    }
  }
  actuator.last_state = &target;
  actuator.at_state = true;
  if (!conditions.empty() && uses_state_filter()) {
    // The state filter: the line was one cycle; its level and drift give the next estimate.
    long_term_feedback(state, X_start, found_by_filter);
  } else if (!conditions.empty()) {
    // §10 after the last node: the state was found where the servos left the actuator, relative to
    // where the line was aimed.
    const Eigen::Isometry3d& X_end = actuator.X_world_actuator;
    const Correction found(X_end.translation() - X_to.translation(),
                           rotation_vector_of(X_end.linear() * X_to.linear().transpose()));
    long_term_feedback(state, X_start, found);
  }
}

}  // namespace slp
