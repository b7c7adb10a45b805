#pragma once
// Noise variances between frames, a new pair's measurement noise (model.md §8), and the split of
// an estimated noise between sensor, actuator and state (model.md §9.5).

#include <Eigen/Core>

#include "runtime/vector6.hpp"

namespace slp {

// diag(R Σ Rᵀ) for the translational and the rotational halves of a diagonal variance Σ written
// in frame a, with R = R_b_a: the same variances in frame b. The noise model is diagonal, so
// this keeps only the diagonal; for the axis-aligned rotations of the example cells it is exact
// and noise_to_frame(R_b_aᵀ, ·) undoes it.
Vector6 noise_to_frame(const Eigen::Matrix3d& R_b_a, const Vector6& variance_a);

// model.md §8: v of a new pair = the sensor noise turned into the world frame, plus, for a
// dynamic sensor, the actuator noise (pass zero for a static sensor).
Vector6 initial_measurement_noise(const Eigen::Matrix3d& R_world_sensor, const Vector6& sensor_noise_sensor,
                                  const Vector6& actuator_noise);

// World-frame variances of a dynamic sensor and the actuator carrying it.
struct SensorActuatorNoise {
  Vector6 sensor;    // f
  Vector6 actuator;  // e
};

// model.md §9.5, dynamic sensor: f ← ½ (v̂ f/(f+e) + f), e ← ½ (v̂ e/(f+e) + e), in the components
// where `estimated` is non-zero (those the pair's v̂ was updated in) and f + e > 0.
SensorActuatorNoise split_dynamic(const Vector6& v_hat, const SensorActuatorNoise& before,
                                  const Vector6& estimated);

// World-frame variances of a static sensor, the actuator it servos and the state it servos at.
struct StaticNoise {
  Vector6 sensor;    // f
  Vector6 actuator;  // e
  Vector6 state;     // the state's system noise u
};

// model.md §9.5, static sensor: f ← v̂; the actuator noise is part of the system noise:
// e ← ½ (û e/(e+u) + e), u ← ½ (û u/(e+u) + u); in the components where `estimated` is non-zero,
// e and u where e + u > 0.
StaticNoise split_static(const Vector6& v_hat, const Vector6& u_hat, const StaticNoise& before,
                         const Vector6& estimated);

}  // namespace slp
