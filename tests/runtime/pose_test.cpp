#include "runtime/pose.hpp"

#include <random>

#include <catch2/catch.hpp>

namespace slp {
namespace {

double max_difference(const Eigen::Matrix4d& A, const Eigen::Matrix4d& B) {
  return (A - B).cwiseAbs().maxCoeff();
}

}  // namespace

TEST_CASE("a pose's matrix is Trans(x,y,z) Rz(o) Ry(a) Rz(t)", "[pose]") {
  const Pose X(10, -20, 30, 90, 90, 0);
  // Rz(90) Ry(90): approach column along world y, n along world z... written out by hand.
  Eigen::Matrix4d expected;
  expected << 0, -1, 0, 10,  //
      0, 0, 1, -20,          //
      -1, 0, 0, 30,          //
      0, 0, 0, 1;
  CHECK(max_difference(X.transform().matrix(), expected) < 1e-12);
}

TEST_CASE("pose to matrix to pose round-trips away from the singular case", "[pose]") {
  std::mt19937_64 engine(7);
  std::uniform_real_distribution<double> angle(-179.0, 179.0);
  std::uniform_real_distribution<double> tilt(1.0, 179.0);
  std::uniform_real_distribution<double> length(-1000.0, 1000.0);
  for (int i = 0; i < 1000; ++i) {
    const Pose X(length(engine), length(engine), length(engine), angle(engine), tilt(engine), angle(engine));
    const Pose back = Pose::from_transform(X.transform());
    INFO("pose " << X.vector().transpose());
    CHECK((back.vector() - X.vector()).cwiseAbs().maxCoeff() < 1e-9);
  }
}

TEST_CASE("at a = 0 the whole turn goes into t and the matrix is the same", "[pose]") {
  const Pose X(1, 2, 3, 30, 0, 45);
  const Pose back = Pose::from_transform(X.transform());
  CHECK(back.vector()[3] == 0.0);
  CHECK(back.vector()[4] == 0.0);
  CHECK(back.vector()[5] == Approx(75.0).margin(1e-9));
  CHECK(max_difference(back.transform().matrix(), X.transform().matrix()) < 1e-12);
}

TEST_CASE("at a = 180 o is 0, a is 180, and the matrix is the same", "[pose]") {
  const Pose X(1, 2, 3, 30, 180, 45);
  const Pose back = Pose::from_transform(X.transform());
  CHECK(back.vector()[3] == 0.0);
  CHECK(back.vector()[4] == 180.0);
  // Rz(o) Ry(180) Rz(t) = Ry(180) Rz(t - o).
  CHECK(back.vector()[5] == Approx(15.0).margin(1e-9));
  CHECK(max_difference(back.transform().matrix(), X.transform().matrix()) < 1e-12);
}

TEST_CASE("angles outside the canonical ranges give the same matrix back", "[pose]") {
  const Pose X(0, 0, 0, 200, -30, 400);
  const Pose back = Pose::from_transform(X.transform());
  CHECK(back.vector()[4] == Approx(30.0));
  CHECK(back.vector()[3] > -180.0);
  CHECK(back.vector()[3] <= 180.0);
  CHECK(max_difference(back.transform().matrix(), X.transform().matrix()) < 1e-12);
}

}  // namespace slp

namespace slp {

TEST_CASE("roll-pitch-yaw reads the turns about the fixed x, y and z axes", "[pose][readable]") {
  // A turn of 1 degree about x is o -90, a 1, t 90 in Z-Y-Z angles.
  const Eigen::Vector3d about_x = roll_pitch_yaw(Pose(0, 0, 0, -90, 1, 90));
  CHECK(about_x.x() == Approx(1).margin(1e-12));
  CHECK(about_x.y() == Approx(0).margin(1e-12));
  CHECK(about_x.z() == Approx(0).margin(1e-12));
  // About y: a alone; about z: o + t alone.
  const Eigen::Vector3d about_y = roll_pitch_yaw(Pose(0, 0, 0, 0, 30, 0));
  CHECK(about_y.x() == Approx(0).margin(1e-12));
  CHECK(about_y.y() == Approx(30));
  CHECK(about_y.z() == Approx(0).margin(1e-12));
  const Eigen::Vector3d about_z = roll_pitch_yaw(Pose(0, 0, 0, 20, 0, 25));
  CHECK(about_z.x() == Approx(0).margin(1e-12));
  CHECK(about_z.y() == Approx(0).margin(1e-12));
  CHECK(about_z.z() == Approx(45));
  // Pitch 90: roll is 0 and the turn about z goes to yaw.
  const Eigen::Vector3d locked = roll_pitch_yaw(Pose(0, 0, 0, 40, 90, 0));
  CHECK(locked.x() == Approx(0).margin(1e-9));
  CHECK(locked.y() == Approx(90));
  // Whatever the angles, Rz(yaw) Ry(pitch) Rx(roll) is the pose's rotation.
  std::mt19937_64 engine(11);
  std::uniform_real_distribution<double> angle(-180.0, 180.0);
  for (int i = 0; i < 200; ++i) {
    const Pose X(0, 0, 0, angle(engine), angle(engine) / 2 + 90, angle(engine));
    const Eigen::Vector3d rpy = roll_pitch_yaw(X) * radians_per_degree;
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    CHECK((R - X.rotation()).cwiseAbs().maxCoeff() < 1e-9);
    CHECK(std::abs(rpy.y()) <= 90 * radians_per_degree + 1e-12);
  }
}

TEST_CASE("numbers and poses for people have six digits and no rounding residue", "[pose][readable]") {
  CHECK(readable_number(16.666666666666664) == "16.6667");
  CHECK(readable_number(449.4958860759494) == "449.496");
  CHECK(readable_number(89.99999999999999) == "90");
  CHECK(readable_number(1.4999998387501785) == "1.5");
  CHECK(readable_number(-0.0) == "0");
  CHECK(readable_number(3e-15) == "0");
  CHECK(readable_number(0.000123) == "0.000123");
  CHECK(readable_number(100000) == "100000");
  CHECK(readable_vector(Vector6(1, -2, 0.5, 0, 0, 1e-13)) == "(1, -2, 0.5, 0, 0, 0)");
  // An unturned pose is six numbers; a turning one has its roll-pitch-yaw beside them.
  CHECK(readable_pose(Pose(450, 0, 170, 0, 0, 0)) == "(450, 0, 170, 0, 0, 0)");
  CHECK(readable_pose(Pose(0, 0, 0, -90, 1, 90)) == "(0, 0, 0, -90, 1, 90) rpy (1, 0, 0)");
  // A zero shift of (.., 90, 0, 0) comes back from the matrix as t = 90 (a = 0: the turn is all t).
  const Pose shifted = Pose::from_transform(Pose(0, 0, 0, 90, 0, 0).transform());
  CHECK(readable_pose(shifted) == "(0, 0, 0, 0, 0, 90) rpy (0, 0, 90)");
}

}  // namespace slp
