#include "runtime/installed_task.hpp"

#include <catch2/catch.hpp>

#include "layup_cell.hpp"
#include "runtime/definition_error.hpp"

namespace slp {
namespace {

InstalledTask areacam_task() {
  InstalledTask task;
  task.add_sensor(Sensor("areacam", SensorMounting::static_sensor, 100, 20, 2, {"xcofg", "ycofg"},
                         {{Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero()},
                          {Eigen::Vector3d(0, 1, 0), Eigen::Vector3d::Zero()}},
                         Vector6{0.1, 0.1, 0, 0, 0, 0}));
  task.add_sensor(test::layup_force());
  task.add_actuator(Actuator("puma", 80, {0.2, 0.01}, {0.1, 0.005}));
  return task;
}

std::string message_of(InstalledTask& task, std::string_view first, std::string_view sensor,
                       const Eigen::Matrix4d& M) {
  try {
    task.add_relationship(first, sensor, M);
  } catch (const DefinitionError& e) {
    CHECK(e.kind() == DefinitionKind::relationship);
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("the lay-up task loads and relates both sensors to the puma", "[installed_task]") {
  const InstalledTask task = test::layup_task();
  CHECK(task.can_servo("PUMA", "camera"));
  CHECK(task.can_servo("puma", "Force"));
  CHECK_FALSE(task.can_servo("table", "camera"));  // not applicable: no block
  CHECK_FALSE(task.X_actuator_sensor("table", "force").has_value());
  const Eigen::Isometry3d X_puma_force = *task.X_actuator_sensor("puma", "force");
  CHECK(X_puma_force.matrix() == test::puma_force_matrix());
  CHECK(task.find_actuator("Puma")->name() == "puma");
}

TEST_CASE("a dynamic sensor's frame follows the actuator's pose", "[installed_task]") {
  const InstalledTask task = test::layup_task();
  const Eigen::Isometry3d X_world_puma = Pose(450, 0, 150, 0, 0, 0).transform();
  const Eigen::Isometry3d X_world_force = *task.sensor_to_world("puma", "force", X_world_puma);
  CHECK((X_world_force.translation() - Eigen::Vector3d(450, 0, 135)).norm() < 1e-12);
  CHECK(X_world_force.linear() == test::puma_force_matrix().topLeftCorner<3, 3>());
}

TEST_CASE("a static sensor relates to the world whatever actuator it servos", "[installed_task]") {
  InstalledTask task = areacam_task();
  task.add_relationship("WORLD", "areacam", Eigen::Matrix4d::Identity());
  task.check_complete();
  CHECK(task.can_servo("puma", "areacam"));
  const auto X_world_sensor = task.sensor_to_world("puma", "areacam", Pose(1, 2, 3, 4, 5, 6).transform());
  CHECK(X_world_sensor->matrix() == Eigen::Matrix4d::Identity());
}

TEST_CASE("a non-orthonormal relationship is rejected naming the block", "[installed_task]") {
  InstalledTask task = test::layup_task();
  Eigen::Matrix4d M = test::puma_camera_matrix();
  M(1, 1) = -0.9;
  task.add_actuator(Actuator("arm", 81, {0.2, 0.01}, {0.1, 0.005}));
  CHECK(message_of(task, "arm", "camera", M) ==
        "relationship `arm camera`: the rotation part is not orthonormal (RᵀR differs from the identity by "
        "up to "
        "0.19; at most 0.001 is allowed)");
}

TEST_CASE("three-decimal rotations are accepted and made exactly orthonormal", "[installed_task]") {
  InstalledTask task = test::layup_task();
  task.add_actuator(Actuator("arm", 81, {0.2, 0.01}, {0.1, 0.005}));
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M.topLeftCorner<2, 2>() << 0.707, -0.707, 0.707, 0.707;
  task.add_relationship("arm", "camera", M);
  const Eigen::Matrix3d R = task.X_actuator_sensor("arm", "camera")->linear();
  CHECK((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-12);
  CHECK(R(0, 0) == Approx(std::sqrt(0.5)));
}

TEST_CASE("a bad bottom row or a reflection is rejected naming the block", "[installed_task]") {
  InstalledTask task = test::layup_task();
  task.add_actuator(Actuator("arm", 81, {0.2, 0.01}, {0.1, 0.005}));
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M(3, 2) = 1;
  CHECK(message_of(task, "arm", "camera", M) ==
        "relationship `arm camera`: the bottom row is (0, 0, 1, 1); it must be (0, 0, 0, 1)");
  M = Eigen::Matrix4d::Identity();
  M(2, 2) = -1;
  CHECK(message_of(task, "arm", "camera", M) ==
        "relationship `arm camera`: the rotation part is a reflection (determinant -1), not a rotation");
}

TEST_CASE("relationships naming unknown items or the wrong kind of frame are rejected", "[installed_task]") {
  InstalledTask task = areacam_task();
  const Eigen::Matrix4d I = Eigen::Matrix4d::Identity();
  CHECK(message_of(task, "robot", "force", I) ==
        "relationship `robot force`: no actuator `robot` is defined");
  CHECK(message_of(task, "puma", "camera", I) == "relationship `puma camera`: no sensor `camera` is defined");
  CHECK(
      message_of(task, "puma", "areacam", I) ==
      "relationship `puma areacam`: `areacam` is a static sensor: relate it to `world`, not to an actuator");
  CHECK(message_of(task, "world", "Force", I) ==
        "relationship `world Force`: `force` is a dynamic sensor: relate it to the actuator that carries it, "
        "not "
        "to `world`");
  task.add_relationship("puma", "force", I);
  CHECK(message_of(task, "Puma", "force", I) == "relationship `Puma force`: the block is given twice");
}

TEST_CASE("a static sensor without its world block and count mismatches are rejected", "[installed_task]") {
  const InstalledTask task = areacam_task();
  CHECK_THROWS_WITH(task.check_complete(),
                    "static sensor `areacam` has no `world areacam` relationship block");
  CHECK_THROWS_WITH(task.check_counts(3, 1), "the installed task declares 3 sensors but defines 2");
  CHECK_THROWS_WITH(task.check_counts(2, 2), "the installed task declares 2 actuators but defines 1");
  CHECK_NOTHROW(task.check_counts(2, 1));
}

TEST_CASE("duplicate sensor and actuator names are rejected ignoring case", "[installed_task]") {
  InstalledTask task = areacam_task();
  CHECK_THROWS_WITH(task.add_actuator(Actuator("PUMA", 81, {0.2, 0.01}, {0.1, 0.005})),
                    "actuator `PUMA` is defined twice (first as `puma`)");
  CHECK_THROWS_WITH(task.add_sensor(test::layup_force()),
                    "sensor `force` is defined twice (first as `force`)");
}

TEST_CASE("each task built has its own stamp and a copy the original one, and names have an index",
          "[installed_task]") {
  const InstalledTask first = areacam_task();
  const InstalledTask second = areacam_task();
  CHECK(first.stamp() != second.stamp());  // a binding of one is not taken for the other's
  const InstalledTask copy = first;
  CHECK(copy.stamp() == first.stamp());  // the same tables
  const std::size_t before = first.sensors().lookups();
  REQUIRE(first.sensors().index_of("FORCE") == std::optional<std::size_t>(1));
  CHECK(first.sensors().at(1).name() == "force");
  CHECK_FALSE(first.actuators().index_of("table").has_value());
  CHECK(first.sensors().lookups() == before + 1);  // every search by name counts
}

TEST_CASE("each sensor and actuator knows its place in the task, which a copy keeps", "[installed_task]") {
  const InstalledTask task = test::layup_task();
  std::size_t place = 0;
  for (const Actuator& a : task.actuators()) CHECK(a.slot() == place++);
  place = 0;
  for (const Sensor& s : task.sensors()) CHECK(s.slot() == place++);
  const InstalledTask copy = task;
  CHECK(copy.find_actuator("table")->slot() == task.find_actuator("table")->slot());
  CHECK(copy.find_sensor("force")->slot() == 1);
}

}  // namespace slp
