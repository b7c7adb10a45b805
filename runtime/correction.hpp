#pragma once
// A correction: a small relative motion (model.md §1). Sensor-derived moves, noises, tolerances,
// departure vectors, resolutions and Kalman gains all live in this space, never in Euler angles.

#include <Eigen/Geometry>

#include "runtime/pose.hpp"
#include "runtime/vector6.hpp"

namespace slp {

// (dx, dy, dz) in mm and a rotation vector (δx, δy, δz) in degrees: the turn of |δ| degrees about
// the axis δ / |δ|.
//
// A correction is referred to a point: the translation is how far that point moves and the turn
// is about that point (axes of the frame the correction is written in). Applied to a pose, the
// point is the pose's origin (model.md §1, `X + d`); a sensor-frame correction of §2 is referred
// to the sensor's origin. motion_at() and correction_at() convert between a correction referred
// to a point and the rigid motion (a homogeneous transform acting on coordinates) it stands for.
struct Correction {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  // mm
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();     // rotation vector, degrees

  Correction() = default;
  Correction(const Eigen::Vector3d& translation_mm, const Eigen::Vector3d& rotation_deg)
      : translation(translation_mm), rotation(rotation_deg) {}
  explicit Correction(const Vector6& v) : translation(v.head<3>()), rotation(v.tail<3>()) {}

  Vector6 vector() const;  // (dx, dy, dz, δx, δy, δz)

  friend bool operator==(const Correction&, const Correction&) = default;
};

// The rotation of a rotation vector in degrees (identity for the zero vector).
Eigen::Matrix3d rotation_of(const Eigen::Vector3d& rotation_vector_deg);
// The rotation vector (degrees, length in [0, 180]) of a rotation.
Eigen::Vector3d rotation_vector_of(const Eigen::Matrix3d& R);

// X + d of model.md §1: translate X's origin by d's translation and pre-multiply X's rotation by
// the rotation of d's rotation vector. Equals motion_at(d, X.translation()) · X.
Pose apply(const Pose& X, const Correction& d);
inline Pose operator+(const Pose& X, const Correction& d) { return apply(X, d); }

// The correction d with X_from + d = X_to (translation difference, turn R_to · R_fromᵀ).
Correction difference(const Pose& X_to, const Pose& X_from);

// The rigid motion of correction c referred to `point` (same frame): x ↦ R (x − point) + point + t.
Eigen::Isometry3d motion_at(const Correction& c, const Eigen::Vector3d& point);
// The correction, referred to `point`, of a rigid motion: how far `point` moves, and the turn.
Correction correction_at(const Eigen::Isometry3d& motion, const Eigen::Vector3d& point);

// Change of frame of a motion (model.md §2.4): with X_b_a taking a-coordinates to b-coordinates,
// the same physical motion written in b is X_b_a · motion_a · X_b_a⁻¹.
Eigen::Isometry3d change_frame(const Eigen::Isometry3d& X_b_a, const Eigen::Isometry3d& motion_a);
// The same for a correction referred to a's origin; the result is referred to b's origin.
Correction change_frame(const Eigen::Isometry3d& X_b_a, const Correction& c_a);

}  // namespace slp
