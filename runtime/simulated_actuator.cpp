#include "runtime/simulated_actuator.hpp"

#include <cmath>

#include "names/names.hpp"

namespace slp {
namespace {

// The rotation of a rotation vector in degrees (as rotation_of), by Rodrigues' formula with the
// series of sin θ / θ and (1 − cos θ) / θ² below 0.01 rad, where they are exact to double
// precision (the next terms are below 1e-20): repeatability errors are turns of thousandths of a
// degree, and this saves the trigonometry on every move.
Eigen::Matrix3d small_turn(const Eigen::Vector3d& rotation_vector_deg) {
  const Eigen::Vector3d w = rotation_vector_deg * radians_per_degree;
  const double theta2 = w.squaredNorm();
  if (theta2 >= 1e-4) return rotation_of(rotation_vector_deg);
  const double sin_over = 1.0 - theta2 / 6.0 * (1.0 - theta2 / 20.0 * (1.0 - theta2 / 42.0));
  const double one_minus_cos_over =
      0.5 * (1.0 - theta2 / 12.0 * (1.0 - theta2 / 30.0 * (1.0 - theta2 / 56.0)));
  Eigen::Matrix3d W;
  W << 0, -w.z(), w.y(),  //
      w.z(), 0, -w.x(),   //
      -w.y(), w.x(), 0;
  return Eigen::Matrix3d::Identity() + sin_over * W + one_minus_cos_over * (W * W);
}

}  // namespace

Pose quantised(const Pose& X, const Vector6& resolution) {
  Vector6 v = X.vector();
  for (int i = 0; i < 6; ++i) {
    if (resolution[i] > 0.0) v[i] = std::round(v[i] / resolution[i]) * resolution[i];
  }
  return Pose(v);
}

SimulatedActuator::SimulatedActuator(const Actuator& definition)
    : name_(definition.name()),
      address_(definition.address()),
      resolution_(definition.resolution().six()),
      reach_(definition.reach()) {
  exact_ = (resolution_.array() == 0.0).all();
  set_noise(definition.initial_noise());
}

void SimulatedActuator::set_noise(const Vector6& variance) {
  noise_ = variance.cwiseMax(0.0);
  noise_sd_ = noise_.cwiseSqrt();
  noiseless_ = (noise_.array() == 0.0).all();
}

void SimulatedActuator::move_to(const Pose& target, Random& random) { land(target.transform(), random); }

void SimulatedActuator::move_by(const Correction& d, Random& random) {
  if (d.rotation == Eigen::Vector3d::Zero() && angles_known_) {
    // A pure translation keeps the (already rounded) angles: round the position only.
    for (int i = 0; i < 3; ++i) {
      const double x = commanded_[i] + d.translation[i];
      commanded_[i] = resolution_[i] > 0.0 ? std::round(x / resolution_[i]) * resolution_[i] : x;
    }
    X_commanded_.translation() = commanded_.head<3>();
    add_repeatability_error(random);
    return;
  }
  // X + d (model.md §1): translate the origin, pre-multiply the rotation.
  Eigen::Isometry3d X_target = X_commanded_;
  X_target.translation() += d.translation;
  if (d.rotation != Eigen::Vector3d::Zero())
    X_target.linear() = rotation_of(d.rotation) * X_commanded_.linear();
  land(X_target, random);
}

void SimulatedActuator::land(const Eigen::Isometry3d& X_target, Random& random) {
  if (exact_) {
    X_commanded_ = X_target;
    angles_known_ = false;
  } else {
    commanded_ = quantised(Pose::from_transform(X_target), resolution_).vector();
    X_commanded_ = Pose(commanded_).transform();
    angles_known_ = true;
  }
  add_repeatability_error(random);
}

void SimulatedActuator::add_repeatability_error(Random& random) {
  X_true_ = X_commanded_;
  if (noiseless_) return;
  // The repeatability error, drawn per component in a fixed order (only where it is not 0).
  Vector6 error = Vector6::Zero();
  for (int i = 0; i < 6; ++i) {
    if (noise_sd_[i] > 0.0) error[i] = noise_sd_[i] * random.normal();
  }
  X_true_.translation() += error.head<3>();
  if (error.tail<3>() != Eigen::Vector3d::Zero()) {
    X_true_.linear() = small_turn(error.tail<3>()) * X_commanded_.linear();
  }
}

const Pose* SimulatedActuator::stored_state(std::string_view state) const {
  for (const auto& [name, X] : stored_states_) {
    if (same_name(name, state)) return &X;
  }
  return nullptr;
}

void SimulatedActuator::store_state(std::string_view state, const Pose& X) {
  for (auto& [name, stored] : stored_states_) {
    if (same_name(name, state)) {
      stored = X;
      return;
    }
  }
  stored_states_.emplace_back(std::string(state), X);
}

}  // namespace slp
