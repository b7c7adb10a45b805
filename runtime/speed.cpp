#include "runtime/speed.hpp"

#include <algorithm>

namespace slp {

Vector6 sensitivity(const Vector6& tolerance) { return (Vector6::Ones() + tolerance).cwiseInverse(); }

Vector6 tolerance_from_sensitivity(const Vector6& sensitivity) {
  return (Vector6::Ones() - sensitivity).cwiseQuotient(sensitivity);
}

Vector6 confidence(const Vector6& covariance) { return (Vector6::Ones() + covariance).cwiseInverse(); }

Vector6 normalised_velocity(const Vector6& sensitivity, const Vector6& confidence) {
  return (Vector6::Ones() - sensitivity).cwiseProduct(confidence);
}

double fine_motion_speed(const Vector6& normalised_velocity, const Correction& departure) {
  const Vector6 d = departure.vector();
  const double length = d.norm();
  if (length == 0.0) return 100.0;
  // The component-wise product: opposite-signed components cannot cancel (model.md §3).
  return std::clamp(100.0 * normalised_velocity.cwiseProduct(d).norm() / length, 1.0, 100.0);
}

}  // namespace slp
