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
