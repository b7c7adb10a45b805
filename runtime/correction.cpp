#include "runtime/correction.hpp"

namespace slp {

Vector6 Correction::vector() const {
  Vector6 v;
  v << translation, rotation;
  return v;
}

Eigen::Matrix3d rotation_of(const Eigen::Vector3d& rotation_vector_deg) {
  const double angle_deg = rotation_vector_deg.norm();
  if (angle_deg == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle_deg * radians_per_degree, rotation_vector_deg / angle_deg)
      .toRotationMatrix();
}

Eigen::Vector3d rotation_vector_of(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd turn(R);
  return turn.axis() * (turn.angle() * degrees_per_radian);
}

Pose apply(const Pose& X, const Correction& d) {
  Eigen::Isometry3d X_moved = Eigen::Isometry3d::Identity();
  X_moved.linear() = rotation_of(d.rotation) * X.rotation();
  X_moved.translation() = X.translation() + d.translation;
  return Pose::from_transform(X_moved);
}

Correction difference(const Pose& X_to, const Pose& X_from) {
  return Correction(X_to.translation() - X_from.translation(),
                    rotation_vector_of(X_to.rotation() * X_from.rotation().transpose()));
}

Eigen::Isometry3d motion_at(const Correction& c, const Eigen::Vector3d& point) {
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  motion.linear() = rotation_of(c.rotation);
  motion.translation() = point + c.translation - motion.linear() * point;
  return motion;
}

Correction correction_at(const Eigen::Isometry3d& motion, const Eigen::Vector3d& point) {
  return Correction(motion * point - point, rotation_vector_of(motion.linear()));
}

Eigen::Isometry3d change_frame(const Eigen::Isometry3d& X_b_a, const Eigen::Isometry3d& motion_a) {
  return X_b_a * motion_a * X_b_a.inverse();
}

Correction change_frame(const Eigen::Isometry3d& X_b_a, const Correction& c_a) {
  return correction_at(change_frame(X_b_a, motion_at(c_a, Eigen::Vector3d::Zero())), Eigen::Vector3d::Zero());
}

}  // namespace slp
