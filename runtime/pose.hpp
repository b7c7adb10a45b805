#pragma once
// A pose: where a state is or where an actuator stands (model.md §1).

#include <Eigen/Geometry>

#include <string>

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

// The rotation of `X` as roll, pitch and yaw in degrees: turns about the fixed x, then y, then z
// axis, R = Rz(yaw) · Ry(pitch) · Rx(roll). Roll and yaw in (-180, 180], pitch in [-90, 90]; at
// pitch ±90 (|cos pitch| < Pose::singular_sin_a) roll is 0 and the whole turn about z is in yaw.
Eigen::Vector3d roll_pitch_yaw(const Pose& X);

// --- For people: --verbose, --step, messages, reports, the REPL ---------------------------------
// Machine outputs (the JSON summary, the trace) keep full precision; these do not.

// Six significant digits, and no residue of a computation: a magnitude below 1e-9 (mm, degrees)
// is 0, and so is -0 (`16.6667`, `449.496`, `90` for 89.99999999999999, `0.000123`).
std::string readable_number(double value);

// `(a, b, c, d, e, f)`, each as readable_number().
std::string readable_vector(const Vector6& v);

// `(x, y, z, o, a, t)` as readable_vector() and, when the pose turns, its rotation as roll-pitch-
// yaw beside it: `(0, 0, 0, -90, 1, 90) rpy (1, 0, 0)` is a turn of 1 degree about x.
std::string readable_pose(const Pose& X);

}  // namespace slp
