#include "runtime/correction.hpp"

#include <catch2/catch.hpp>

namespace slp {
namespace {

double max_difference(const Vector6& a, const Vector6& b) { return (a - b).cwiseAbs().maxCoeff(); }

Eigen::Isometry3d translation(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

}  // namespace

TEST_CASE("a rotation vector is a turn of its length about its direction", "[correction]") {
  const Eigen::Matrix3d R = rotation_of(Eigen::Vector3d(0, 0, 90));
  CHECK((R * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm() < 1e-12);
  CHECK(rotation_of(Eigen::Vector3d::Zero()) == Eigen::Matrix3d::Identity());
  const Eigen::Vector3d v(3, -4, 12);  // 13 degrees
  CHECK((rotation_vector_of(rotation_of(v)) - v).norm() < 1e-12);
}

TEST_CASE("applying a correction translates the origin and pre-multiplies the rotation", "[correction]") {
  const Pose X(100, 0, 50, 0, 90, 0);  // approach column along world x
  const Pose moved = X + Correction(Vector6{1, 2, 3, 0, 0, 90});
  CHECK((moved.translation() - Eigen::Vector3d(101, 2, 53)).norm() < 1e-12);
  const Eigen::Matrix3d expected = rotation_of(Eigen::Vector3d(0, 0, 90)) * X.rotation();
  CHECK((moved.rotation() - expected).cwiseAbs().maxCoeff() < 1e-12);
  // The approach column turned from world x to world y.
  CHECK((moved.rotation().col(2) - Eigen::Vector3d::UnitY()).norm() < 1e-12);
}

TEST_CASE("a small turn about x stays a small turn about x, not Euler angles", "[correction]") {
  // model.md §1: the Z-Y-Z angles of this turn would be (-90, 2, 90).
  const Pose moved = Pose() + Correction(Vector6{0, 0, 0, 2, 0, 0});
  CHECK(moved.vector()[3] == Approx(-90.0));
  CHECK(moved.vector()[4] == Approx(2.0));
  CHECK(moved.vector()[5] == Approx(90.0));
  CHECK(max_difference(difference(moved, Pose()).vector(), Vector6{0, 0, 0, 2, 0, 0}) < 1e-12);
}

TEST_CASE("difference is the inverse of applying a correction", "[correction]") {
  const Pose from(450, 0, 150, 10, 20, 30);
  const Correction d(Vector6{0.5, -1, 2, 0.3, -0.2, 1.5});
  CHECK(max_difference(difference(from + d, from).vector(), d.vector()) < 1e-12);
}

TEST_CASE("X + d is the motion of d referred to X's origin acting on X", "[correction]") {
  const Pose X(450, 20, 150, 10, 20, 30);
  const Correction d(Vector6{0.5, -1, 2, 3, -2, 1});
  const Eigen::Isometry3d expected = motion_at(d, X.translation()) * X.transform();
  CHECK(((X + d).transform().matrix() - expected.matrix()).cwiseAbs().maxCoeff() < 1e-9);
  CHECK(max_difference(correction_at(motion_at(d, X.translation()), X.translation()).vector(), d.vector()) <
        1e-12);
}

TEST_CASE("a translational correction is unchanged by a pure translation between frames", "[correction]") {
  const Correction c_sensor(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero());
  const Correction c_world = change_frame(translation(450, -20, 135), c_sensor);
  CHECK(max_difference(c_world.vector(), c_sensor.vector()) < 1e-12);
}

TEST_CASE("a turn about an offset axis is changed by a pure translation between frames", "[correction]") {
  // A turn of 1 degree about the sensor's x axis through the sensor origin, which sits at
  // (0, 0, 100) in world: referred to the world origin, the turn also moves the origin.
  const Correction c_sensor(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0));
  const Correction c_world = change_frame(translation(0, 0, 100), c_sensor);
  const double angle = 1.0 * radians_per_degree;
  CHECK((c_world.rotation - Eigen::Vector3d(1, 0, 0)).norm() < 1e-12);
  CHECK(c_world.translation.x() == Approx(0.0).margin(1e-12));
  CHECK(c_world.translation.y() == Approx(100 * std::sin(angle)));
  CHECK(c_world.translation.z() == Approx(100 * (1 - std::cos(angle))));
}

TEST_CASE("a change of frame turns a correction's axes with the frames", "[correction]") {
  Eigen::Isometry3d X_world_sensor = Eigen::Isometry3d::Identity();
  X_world_sensor.linear() = rotation_of(Eigen::Vector3d(0, 0, 90));
  const Correction c_sensor(Vector6{1, 0, 0, 0, 2, 0});
  const Correction c_world = change_frame(X_world_sensor, c_sensor);
  CHECK(max_difference(c_world.vector(), Vector6{0, 1, 0, -2, 0, 0}) < 1e-12);
  // And back.
  CHECK(max_difference(change_frame(X_world_sensor.inverse(), c_world).vector(), c_sensor.vector()) < 1e-12);
}

}  // namespace slp
