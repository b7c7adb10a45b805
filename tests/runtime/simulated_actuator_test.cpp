#include "runtime/simulated_actuator.hpp"

#include <catch2/catch.hpp>

namespace slp {
namespace {

double max_difference(const Vector6& a, const Vector6& b) { return (a - b).cwiseAbs().maxCoeff(); }

const Actuator puma("puma", 80, {0.2, 0.01}, {0.1, 0.005});
const Actuator exact("exact", 81, {0, 0}, {0, 0});

SimulatedActuator noiseless(const Actuator& definition) {
  SimulatedActuator actuator(definition);
  actuator.set_noise(Vector6::Zero());
  return actuator;
}

}  // namespace

TEST_CASE("a pose is rounded per component to the resolution", "[simulated_actuator]") {
  const Vector6 resolution{0.2, 0.2, 0.2, 0.01, 0.01, 0.01};
  const Pose X = quantised(Pose(1.23, -0.31, 0.05, 10.004, 20.006, -0.004), resolution);
  CHECK(max_difference(X.vector(), Vector6{1.2, -0.4, 0.0, 10.0, 20.01, 0.0}) < 1e-12);
  const Vector6 only_x{0.5, 0, 0, 0, 0, 0};
  CHECK(max_difference(quantised(Pose(0.74, 0.123, 0, 0, 0, 0.777), only_x).vector(),
                       Vector6{0.5, 0.123, 0, 0, 0, 0.777}) < 1e-15);
}

TEST_CASE("a commanded move is carried out to the nearest multiple of the resolution",
          "[simulated_actuator]") {
  Random random(1);
  SimulatedActuator actuator = noiseless(puma);
  actuator.move_to(Pose(450.13, -0.29, 150.0, 0.0, 12.3456, 0.0), random);
  CHECK(max_difference(actuator.commanded_pose().vector(), Vector6{450.2, -0.2, 150, 0, 12.35, 0}) < 1e-9);
  CHECK(actuator.X_true().isApprox(actuator.X_commanded()));
  // A relative move smaller than half the resolution leaves the arm where it is.
  actuator.move_by(Correction(Vector6{0.09, 0, 0, 0, 0, 0}), random);
  CHECK(actuator.commanded_pose().vector()[0] == Approx(450.2).margin(1e-9));
  actuator.move_by(Correction(Vector6{0.11, 0, 0, 0, 0, 0}), random);
  CHECK(actuator.commanded_pose().vector()[0] == Approx(450.4).margin(1e-9));
}

TEST_CASE("a relative move is X + d from where the controller believes it stands", "[simulated_actuator]") {
  Random random(1);
  SimulatedActuator actuator = noiseless(exact);
  actuator.move_to(Pose(100, 0, 50, 0, 90, 0), random);
  const Correction d(Vector6{1, 2, 3, 0, 0, 90});
  actuator.move_by(d, random);
  const Pose expected = Pose(100, 0, 50, 0, 90, 0) + d;
  CHECK(actuator.X_commanded().isApprox(expected.transform(), 1e-12));
}

TEST_CASE("repeatability errors have the simulated variance and do not add up", "[simulated_actuator]") {
  Random random(2024);
  SimulatedActuator actuator(exact);
  const Vector6 variance{0.01, 0.04, 0.0, 1e-4, 0.0, 0.0};
  actuator.set_noise(variance);
  const Pose target(300, 20, 100, 0, 0, 0);
  const int n = 20000;
  Vector6 sum = Vector6::Zero(), sum_squares = Vector6::Zero();
  for (int i = 0; i < n; ++i) {
    actuator.move_to(target, random);
    const Vector6 error = Correction(actuator.X_true().translation() - actuator.X_commanded().translation(),
                                     rotation_vector_of(actuator.X_true().linear() *
                                                        actuator.X_commanded().linear().transpose()))
                              .vector();
    sum += error;
    sum_squares += error.cwiseProduct(error);
  }
  const Vector6 mean = sum / n;
  const Vector6 estimated = sum_squares / n;
  for (int i = 0; i < 6; ++i) {
    INFO("component " << i);
    CHECK(std::abs(mean[i]) <= 4 * std::sqrt(variance[i] / n) + 1e-15);
    CHECK(estimated[i] == Approx(variance[i]).epsilon(0.04).margin(1e-15));  // 2 % standard error
  }
  // The controller never sees its error.
  CHECK(actuator.X_commanded().isApprox(target.transform(), 1e-12));
}

TEST_CASE("the repeatability error is the generator's next normals, scaled", "[simulated_actuator]") {
  // Draw order x y z then the three turns, only where the variance is not 0; the turn is exact
  // for small angles (the series path) and for large ones.
  for (const double turn_variance : {1e-4, 400.0}) {
    SimulatedActuator actuator(exact);
    actuator.set_noise(Vector6{0.04, 0, 0.09, turn_variance, 0, 4 * turn_variance});
    Random random(77), replay(77);
    const Pose target(10, 20, 30, 40, 50, 60);
    actuator.move_to(target, random);
    const double dx = 0.2 * replay.normal(), dz = 0.3 * replay.normal();
    const double turn_x = std::sqrt(turn_variance) * replay.normal();
    const double turn_z = 2 * std::sqrt(turn_variance) * replay.normal();
    const Eigen::Vector3d turn(turn_x, 0, turn_z);
    const Eigen::Isometry3d& X_true = actuator.X_true();
    CHECK((X_true.translation() - target.translation() - Eigen::Vector3d(dx, 0, dz)).norm() < 1e-12);
    CHECK((X_true.linear() - rotation_of(turn) * target.rotation()).cwiseAbs().maxCoeff() < 1e-15);
  }
}

TEST_CASE("the default repeatability noise is the actuator's initial noise", "[simulated_actuator]") {
  const SimulatedActuator actuator(puma);
  CHECK(max_difference(actuator.noise(), puma.initial_noise()) == 0.0);
  CHECK(actuator.noise()[0] == Approx(0.01 / 3 + 0.04 / 12));
  CHECK(actuator.speed_percent == 100.0);
  CHECK(actuator.commanded_pose() == Pose());
}

TEST_CASE("the controller keeps states by name, ignoring case", "[simulated_actuator]") {
  SimulatedActuator actuator(puma);
  CHECK(actuator.stored_state("START") == nullptr);
  actuator.store_state("START", Pose(1, 2, 3, 0, 0, 0));
  actuator.store_state("start", Pose(4, 5, 6, 0, 0, 0));
  REQUIRE(actuator.stored_state("Start") != nullptr);
  CHECK(*actuator.stored_state("Start") == Pose(4, 5, 6, 0, 0, 0));
}

}  // namespace slp
