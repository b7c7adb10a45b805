#include "runtime/simulated_actuator.hpp"

#include <cmath>

namespace slp {
namespace {

bool same_name(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; };
    if (lower(a[i]) != lower(b[i])) return false;
  }
  return true;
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
    : name_(definition.name()), address_(definition.address()), resolution_(definition.resolution().six()) {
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
  // X + d (model.md §1): translate the origin, pre-multiply the rotation.
  Eigen::Isometry3d X_target = X_commanded_;
  X_target.translation() += d.translation;
  if (d.rotation != Eigen::Vector3d::Zero())
    X_target.linear() = rotation_of(d.rotation) * X_commanded_.linear();
  land(X_target, random);
}

void SimulatedActuator::land(const Eigen::Isometry3d& X_target, Random& random) {
  X_commanded_ = exact_ ? X_target : quantised(Pose::from_transform(X_target), resolution_).transform();
  X_true_ = X_commanded_;
  if (noiseless_) return;
  // The repeatability error, drawn per component in a fixed order (only where it is not 0).
  Vector6 error = Vector6::Zero();
  for (int i = 0; i < 6; ++i) {
    if (noise_sd_[i] > 0.0) error[i] = noise_sd_[i] * random.normal();
  }
  X_true_.translation() += error.head<3>();
  if (error.tail<3>() != Eigen::Vector3d::Zero()) {
    X_true_.linear() = rotation_of(error.tail<3>()) * X_commanded_.linear();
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
