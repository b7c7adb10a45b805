#include "runtime/pose.hpp"

#include <fmt/format.h>

#include <cmath>

namespace slp {

Eigen::Matrix3d zyz_rotation(double o, double a, double t) {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  return (AngleAxisd(o * radians_per_degree, Vector3d::UnitZ()) *
          AngleAxisd(a * radians_per_degree, Vector3d::UnitY()) *
          AngleAxisd(t * radians_per_degree, Vector3d::UnitZ()))
      .toRotationMatrix();
}

Eigen::Matrix3d Pose::rotation() const { return zyz_rotation(xyzoat_[3], xyzoat_[4], xyzoat_[5]); }

Eigen::Isometry3d Pose::transform() const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = rotation();
  X.translation() = translation();
  return X;
}

Pose Pose::from_transform(const Eigen::Isometry3d& X) {
  // model.md §1: columns n, s, c of the rotation (c is the approach column).
  const Eigen::Matrix3d R = X.linear();
  const Eigen::Vector3d n = R.col(0);
  const Eigen::Vector3d s = R.col(1);
  const Eigen::Vector3d c = R.col(2);
  double o = 0.0;
  double a = 0.0;
  if (std::hypot(c.x(), c.y()) < singular_sin_a) {
    // Approach along ±z: o = 0, a is 0 or 180, and the whole turn goes into t.
    a = c.z() > 0.0 ? 0.0 : 180.0;
  } else {
    o = std::atan2(c.y(), c.x());
    a = std::atan2(std::cos(o) * c.x() + std::sin(o) * c.y(), c.z()) * degrees_per_radian;
  }
  const double so = std::sin(o);
  const double co = std::cos(o);
  const double t = std::atan2(-so * n.x() + co * n.y(), -so * s.x() + co * s.y());
  const Eigen::Vector3d p = X.translation();
  return Pose(p.x(), p.y(), p.z(), o * degrees_per_radian, a, t * degrees_per_radian);
}

Eigen::Vector3d roll_pitch_yaw(const Pose& X) {
  const Eigen::Matrix3d R = X.rotation();
  const double cos_pitch = std::hypot(R(0, 0), R(1, 0));
  const double pitch = std::atan2(-R(2, 0), cos_pitch);
  double roll = 0.0;
  double yaw = 0.0;
  if (cos_pitch < Pose::singular_sin_a) {
    yaw = std::atan2(-R(0, 1), R(1, 1));  // gimbal lock: roll 0, the turn about z in yaw
  } else {
    roll = std::atan2(R(2, 1), R(2, 2));
    yaw = std::atan2(R(1, 0), R(0, 0));
  }
  const auto half_open = [](double degrees) { return degrees == -180.0 ? 180.0 : degrees; };
  return {half_open(roll * degrees_per_radian), pitch * degrees_per_radian,
          half_open(yaw * degrees_per_radian)};
}

std::string readable_number(double value) {
  if (std::abs(value) < 1e-9) value = 0.0;  // also -0
  return fmt::format("{:.6g}", value);
}

std::string readable_vector(const Vector6& v) {
  return fmt::format("({}, {}, {}, {}, {}, {})", readable_number(v[0]), readable_number(v[1]),
                     readable_number(v[2]), readable_number(v[3]), readable_number(v[4]),
                     readable_number(v[5]));
}

std::string readable_pose(const Pose& X) {
  const Vector6& v = X.vector();
  std::string text = readable_vector(v);
  if (readable_number(v[3]) == "0" && readable_number(v[4]) == "0" && readable_number(v[5]) == "0")
    return text;
  const Eigen::Vector3d rpy = roll_pitch_yaw(X);
  return text + fmt::format(" rpy ({}, {}, {})", readable_number(rpy[0]), readable_number(rpy[1]),
                            readable_number(rpy[2]));
}

}  // namespace slp
