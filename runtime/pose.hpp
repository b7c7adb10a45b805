#pragma once
// A pose: where a state is or where an actuator stands (model.md §1).

#include <Eigen/Geometry>

#include "runtime/vector6.hpp"

namespace slp {

// (x, y, z) in mm and the Z-Y-Z Euler angles (o, a, t) in degrees: rotate by o about z, then by a
// about the new y, then by t about the new z. The matrix is Trans(x,y,z) · Rz(o) · Ry(a) · Rz(t).
//
// Conventions of from_transform(): o and t in (-180, 180], a in [0, 180]. Where sin a is
// numerically zero (|sin a| < singular_sin_a) the split between o and t is not unique: o = 0 and
// the whole turn is in t. Any six numbers make a pose; those outside the ranges above give the
// same matrix as the canonical angles from_transform() returns.
class Pose {
 public:
  static constexpr double singular_sin_a = 1e-9;

  Pose() = default;  // the origin of the frame
  explicit Pose(const Vector6& xyzoat) : xyzoat_(xyzoat) {}
  Pose(double x, double y, double z, double o, double a, double t) : xyzoat_{x, y, z, o, a, t} {}

  static Pose from_transform(const Eigen::Isometry3d& X);

  Eigen::Isometry3d transform() const;
  Eigen::Matrix3d rotation() const;
  Eigen::Vector3d translation() const { return xyzoat_.head<3>(); }
  const Vector6& vector() const { return xyzoat_; }  // (x, y, z, o, a, t)

  friend bool operator==(const Pose&, const Pose&) = default;

 private:
  Vector6 xyzoat_ = Vector6::Zero();
};

// The rotation Rz(o) · Ry(a) · Rz(t), angles in degrees.
Eigen::Matrix3d zyz_rotation(double o, double a, double t);

}  // namespace slp
