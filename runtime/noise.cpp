#include "runtime/noise.hpp"

namespace slp {

Vector6 noise_to_frame(const Eigen::Matrix3d& R_b_a, const Vector6& variance_a) {
  // diag(R diag(σ) Rᵀ)_i = Σ_j R_ij² σ_j.
  const Eigen::Matrix3d R2 = R_b_a.cwiseProduct(R_b_a);
  Vector6 variance_b;
  variance_b << R2 * variance_a.head<3>(), R2 * variance_a.tail<3>();
  return variance_b;
}

Vector6 initial_measurement_noise(const Eigen::Matrix3d& R_world_sensor, const Vector6& sensor_noise_sensor,
                                  const Vector6& actuator_noise) {
  return noise_to_frame(R_world_sensor, sensor_noise_sensor) + actuator_noise;
}

SensorActuatorNoise split_dynamic(const Vector6& v_hat, const SensorActuatorNoise& before,
                                  const Vector6& estimated) {
  SensorActuatorNoise after = before;
  for (int i = 0; i < 6; ++i) {
    const double f = before.sensor[i];
    const double e = before.actuator[i];
    if (estimated[i] == 0.0 || f + e <= 0.0) continue;
    after.sensor[i] = 0.5 * (v_hat[i] * f / (f + e) + f);
    after.actuator[i] = 0.5 * (v_hat[i] * e / (f + e) + e);
  }
  return after;
}

StaticNoise split_static(const Vector6& v_hat, const Vector6& u_hat, const StaticNoise& before,
                         const Vector6& estimated) {
  StaticNoise after = before;
  for (int i = 0; i < 6; ++i) {
    if (estimated[i] == 0.0) continue;
    after.sensor[i] = v_hat[i];
    const double e = before.actuator[i];
    const double u = before.state[i];
    if (e + u <= 0.0) continue;
    after.actuator[i] = 0.5 * (u_hat[i] * e / (e + u) + e);
    after.state[i] = 0.5 * (u_hat[i] * u / (e + u) + u);
  }
  return after;
}

}  // namespace slp
