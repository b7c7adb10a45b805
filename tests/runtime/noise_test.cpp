#include "runtime/noise.hpp"

#include <catch2/catch.hpp>

#include "layup_cell.hpp"

namespace slp {
namespace {

const Vector6 x_only{1, 0, 0, 0, 0, 0};

}  // namespace

TEST_CASE("splitting measured noise between a dynamic sensor and the robot (reference values)", "[noise]") {
  // reference-values.md: robot 1.0, camera 2.0, tactile 4.0 (mm², one component).
  SensorActuatorNoise tactile_robot{Vector6::Constant(4.0), Vector6::Constant(1.0)};
  tactile_robot = split_dynamic(Vector6::Constant(6.0), tactile_robot, x_only);
  CHECK(tactile_robot.actuator[0] == Approx(1.1));
  CHECK(tactile_robot.sensor[0] == Approx(4.4));
  SensorActuatorNoise camera_robot{Vector6::Constant(2.0), tactile_robot.actuator};
  camera_robot = split_dynamic(Vector6::Constant(4.0), camera_robot, x_only);
  CHECK(camera_robot.actuator[0] == Approx(1.2597).margin(5e-5));
  CHECK(camera_robot.sensor[0] == Approx(2.2903).margin(5e-5));
  // Components that were not estimated are left alone.
  CHECK(camera_robot.actuator[1] == 1.0);
  CHECK(camera_robot.sensor[1] == 2.0);
}

TEST_CASE("splitting with a zero denominator leaves the component unchanged", "[noise]") {
  const SensorActuatorNoise none{Vector6::Zero(), Vector6::Zero()};
  const SensorActuatorNoise after = split_dynamic(Vector6::Constant(3.0), none, Vector6::Ones());
  CHECK(after.sensor == Vector6::Zero());
  CHECK(after.actuator == Vector6::Zero());
}

TEST_CASE("a static sensor takes v-hat and the actuator shares the system noise with the state", "[noise]") {
  const StaticNoise before{Vector6::Constant(0.1), Vector6::Constant(1.0), Vector6::Constant(3.0)};
  const StaticNoise after = split_static(Vector6::Constant(0.2), Vector6::Constant(8.0), before, x_only);
  CHECK(after.sensor[0] == 0.2);
  CHECK(after.actuator[0] == Approx(0.5 * (8.0 * 1.0 / 4.0 + 1.0)));
  CHECK(after.state[0] == Approx(0.5 * (8.0 * 3.0 / 4.0 + 3.0)));
  CHECK(after.sensor[1] == 0.1);
  CHECK(after.state[1] == 3.0);
}

TEST_CASE("sensor noise turns into the world frame with the sensor's rotation", "[noise]") {
  // The lay-up force sensor: noise in its x rotation; the puma at START has the identity
  // rotation, so R_world_force is the block's rotation: sensor x is world -x.
  const Eigen::Matrix3d R_world_force = test::puma_force_matrix().topLeftCorner<3, 3>();
  const Vector6 sensor_frame{0.5, 0, 0.25, 1.0, 0, 0};
  const Vector6 world = noise_to_frame(R_world_force, sensor_frame);
  // Rows: world x = -sensor x, world y = -sensor z, world z = -sensor y.
  CHECK(world == Vector6{0.5, 0.25, 0, 1.0, 0, 0});
  CHECK(noise_to_frame(R_world_force.transpose(), world) == sensor_frame);
  // A turn of 45 degrees about z mixes x and y equally.
  const Eigen::Matrix3d R45 =
      Eigen::AngleAxisd(std::numbers::pi / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Vector6 mixed = noise_to_frame(R45, Vector6{1, 0, 0, 0, 0, 0});
  CHECK(mixed[0] == Approx(0.5));
  CHECK(mixed[1] == Approx(0.5));
}

TEST_CASE("a new pair's v adds the actuator noise to the world-frame sensor noise", "[noise]") {
  const Vector6 v = initial_measurement_noise(Eigen::Matrix3d::Identity(), Vector6{0.1, 0, 0, 0, 0, 0},
                                              Vector6::Constant(0.01));
  CHECK(v[0] == Approx(0.11));
  CHECK(v[5] == Approx(0.01));
}

}  // namespace slp
