#include "runtime/world_correction.hpp"

#include <array>

#include <catch2/catch.hpp>

#include "layup_cell.hpp"

namespace slp {
namespace {

double max_difference(const Vector6& a, const Vector6& b) { return (a - b).cwiseAbs().maxCoeff(); }

// The lay-up puma at START (layup.pos) and turned by 90 degrees about world z.
const Pose X_world_puma_start(450, 0, 150, 0, 0, 0);
const Pose X_world_puma_turned(450, 0, 150, 90, 0, 0);

Eigen::Isometry3d X_world_sensor(const InstalledTask& task, std::string_view sensor,
                                 const Pose& X_world_puma) {
  return *task.sensor_to_world("puma", sensor, X_world_puma.transform());
}

}  // namespace

TEST_CASE("sensor-frame motions: translation, turn about the origin, turn about a point",
          "[world_correction]") {
  const Eigen::Isometry3d shift = sensor_motion({Eigen::Vector3d(0, 1, 0), Eigen::Vector3d::Zero()}, -2.5);
  CHECK((shift.translation() - Eigen::Vector3d(0, -2.5, 0)).norm() < 1e-15);
  CHECK(shift.linear() == Eigen::Matrix3d::Identity());
  const Eigen::Isometry3d turn = sensor_motion({Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 1)}, 90);
  CHECK((turn * Eigen::Vector3d(1, 0, 0) - Eigen::Vector3d(0, 1, 0)).norm() < 1e-12);
  // About the axis z through (1, 0, 0): that point stays, the origin swings to (1, -1, 0).
  const Eigen::Isometry3d pivot = sensor_motion({Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, 1)}, 90);
  CHECK((pivot * Eigen::Vector3d(1, 0, 0) - Eigen::Vector3d(1, 0, 0)).norm() < 1e-12);
  CHECK((pivot * Eigen::Vector3d::Zero() - Eigen::Vector3d(1, -1, 0)).norm() < 1e-12);
  const Eigen::Isometry3d none = sensor_motion({}, 5);
  CHECK(none.matrix() == Eigen::Matrix4d::Identity());
}

TEST_CASE("the camera's btow error becomes a world x move at START", "[world_correction]") {
  const InstalledTask task = test::layup_task();
  const Sensor& camera = *task.find_sensor("camera");
  // 10 pixels per mm: reading 100 against 128 is 2.8 mm along the attribute's correction (1, 0, 0).
  const Correction c =
      attribute_world_correction(camera, 0, 128, 100, X_world_sensor(task, "camera", X_world_puma_start),
                                 X_world_puma_start.translation());
  CHECK(max_difference(c.vector(), Vector6{2.8, 0, 0, 0, 0, 0}) < 1e-12);
  // wtob's correction is (-1, 0, 0).
  const Correction w =
      attribute_world_correction(camera, 1, 128, 100, X_world_sensor(task, "camera", X_world_puma_start),
                                 X_world_puma_start.translation());
  CHECK(max_difference(w.vector(), Vector6{-2.8, 0, 0, 0, 0, 0}) < 1e-12);
}

TEST_CASE("a dynamic sensor's correction follows the actuator's orientation", "[world_correction]") {
  const InstalledTask task = test::layup_task();
  const Sensor& camera = *task.find_sensor("camera");
  const Sensor& force = *task.find_sensor("force");
  const Correction c = world_correction(camera.attribute(0).correction, 1.0,
                                        X_world_sensor(task, "camera", X_world_puma_turned),
                                        X_world_puma_turned.translation());
  CHECK(max_difference(c.vector(), Vector6{0, 1, 0, 0, 0, 0}) < 1e-12);
  // The force sensor turns about its x axis, which is the puma's -x: world -x at START, world -y
  // once the puma has turned by 90 degrees about z.
  const Correction at_start =
      world_correction(force.attribute(0).correction, 1.0, X_world_sensor(task, "force", X_world_puma_start),
                       X_world_puma_start.translation());
  const Correction turned =
      world_correction(force.attribute(0).correction, 1.0, X_world_sensor(task, "force", X_world_puma_turned),
                       X_world_puma_turned.translation());
  CHECK((at_start.rotation - Eigen::Vector3d(-1, 0, 0)).norm() < 1e-12);
  CHECK((turned.rotation - Eigen::Vector3d(0, -1, 0)).norm() < 1e-12);
}

TEST_CASE("a turn about the offset force pivot also moves the puma's origin", "[world_correction]") {
  const InstalledTask task = test::layup_task();
  const Sensor& force = *task.find_sensor("force");
  // The pivot (the sensor origin) is 15 mm below the puma's origin, at (450, 0, 135): turning the
  // puma by 1 degree about world -x there swings its origin by 15 sin 1° in y and 15 (cos 1° − 1) in z.
  const Correction c =
      world_correction(force.attribute(0).correction, 1.0, X_world_sensor(task, "force", X_world_puma_start),
                       X_world_puma_start.translation());
  const double angle = 1.0 * radians_per_degree;
  CHECK(max_difference(c.vector(), Vector6{0, 15 * std::sin(angle), 15 * (std::cos(angle) - 1), -1, 0, 0}) <
        1e-12);
  // Applied to the pose, it is the motion about the pivot: the pivot stays where it was.
  const Pose moved = X_world_puma_start + c;
  const Eigen::Vector3d p_world_pivot = moved.transform() * Eigen::Vector3d(0, 0, -15);
  CHECK((p_world_pivot - Eigen::Vector3d(450, 0, 135)).norm() < 1e-12);
}

TEST_CASE("a static sensor's correction does not depend on the actuator's orientation",
          "[world_correction]") {
  Sensor areacam("areacam", SensorMounting::static_sensor, 100, 20, 2, {"xcofg", "ycofg"},
                 {{Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero()},
                  {Eigen::Vector3d(0, 1, 0), Eigen::Vector3d::Zero()}},
                 Vector6{0.1, 0.1, 0, 0, 0, 0});
  Eigen::Isometry3d X_world_areacam = Eigen::Isometry3d::Identity();
  X_world_areacam.translation() = Eigen::Vector3d(0, 0, 1000);
  const Correction c =
      attribute_world_correction(areacam, 1, 50, 47, X_world_areacam, X_world_puma_turned.translation());
  CHECK(max_difference(c.vector(), Vector6{0, 3, 0, 0, 0, 0}) < 1e-12);
}

TEST_CASE("H marks every component a used attribute's unit correction moves", "[world_correction]") {
  const InstalledTask task = test::layup_task();
  const std::array<std::size_t, 1> btow{0};
  const std::array<std::size_t, 2> both{0, 1};
  const std::array<std::size_t, 1> angle{0};
  const Vector6 H_camera = measurement_matrix(*task.find_sensor("camera"), both,
                                              X_world_sensor(task, "camera", X_world_puma_start),
                                              X_world_puma_start.translation());
  CHECK(H_camera == Vector6{1, 0, 0, 0, 0, 0});
  const Vector6 H_turned = measurement_matrix(*task.find_sensor("camera"), btow,
                                              X_world_sensor(task, "camera", X_world_puma_turned),
                                              X_world_puma_turned.translation());
  CHECK(H_turned == Vector6{0, 1, 0, 0, 0, 0});
  // The offset pivot: the turn about x also moves the origin in y and z.
  const Vector6 H_force =
      measurement_matrix(*task.find_sensor("force"), angle, X_world_sensor(task, "force", X_world_puma_start),
                         X_world_puma_start.translation());
  CHECK(H_force == Vector6{0, 1, 1, 1, 0, 0});
}

}  // namespace slp

namespace slp {

TEST_CASE("a mask zeroes the components it leaves out and scales the kept part back", "[world_correction]") {
  // docs/definitions.md, `mask`: a translation along (0.6, -0.8, 0) that may correct x alone moves
  // 1 / 0.6 in x, which changes the reading as the whole move did (0.6 of an x move is read).
  Attribute tilted{"gap",
                   {Eigen::Vector3d(0.6, 0.8, 0), Eigen::Vector3d::Zero()},
                   {},
                   std::nullopt,
                   0.0,
                   std::nullopt,
                   std::nullopt,
                   std::nullopt,
                   {}};
  const Vector6 whole{0.6, -0.8, 0, 0, 0, 0};
  CHECK(masked(tilted, whole) == whole);  // no mask: as it is
  tilted.mask = Vector6{1, 0, 0, 0, 0, 0};
  const Vector6 kept = masked(tilted, whole);
  CHECK(max_difference(kept, Vector6{0.6 / 0.36, 0, 0, 0, 0, 0}) < 1e-12);
  CHECK(std::abs(whole.dot(kept) - whole.squaredNorm()) < 1e-12);
  CHECK_FALSE(masked_away(tilted, whole));
  // A turn about a pivot masked to its turn keeps the turn and loses the swing.
  Attribute angle{"angle",
                  {Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0)},
                  {},
                  std::nullopt,
                  0.0,
                  std::nullopt,
                  std::nullopt,
                  Vector6{0, 0, 0, 1, 0, 0},
                  {}};
  CHECK(max_difference(masked(angle, Vector6{0, 0.26, 0, 1, 0, 0}), Vector6{0, 0, 0, 1, 0, 0}) < 1e-12);
  // A mask that keeps nothing of what the attribute measures leaves nothing to correct.
  tilted.mask = Vector6{0, 0, 1, 1, 1, 1};
  CHECK(masked_away(tilted, whole));
  CHECK(masked(tilted, whole) == Vector6::Zero());
}

}  // namespace slp
