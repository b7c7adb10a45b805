#pragma once
// The lay-up cell of /work/shared/fixtures/layup (itask, taskrt, layup.pos) built from its numbers,
// with the size functions and ranges of the fixtures' README.

#include <Eigen/Core>

#include "runtime/installed_task.hpp"
#include "runtime/state.hpp"

namespace slp::test {

inline Sensor layup_camera() {
  Sensor camera("camera", SensorMounting::dynamic_sensor, 83, 10, 2, {"btow", "wtob"},
                {{Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero()},
                 {Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d::Zero()}},
                Vector6{0.1, 0, 0, 0, 0, 0});
  camera.set_size_function([](double error) { return error / 10; });
  camera.set_range("btow", 1, 255);
  camera.set_range("wtob", 1, 255);
  return camera;
}

inline Sensor layup_force() {
  Sensor force("force", SensorMounting::dynamic_sensor, 83, 20, 1, {"angle"},
               {{Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0)}}, Vector6{0, 0, 0, 1.0, 0, 0});
  force.set_size_function([](double error) { return error * 0.5; });
  force.set_range("angle", 0, 60);
  return force;
}

inline Eigen::Matrix4d puma_camera_matrix() {
  Eigen::Matrix4d M;
  M << 1, 0, 0, 0,  //
      0, -1, 0, 0,  //
      0, 0, -1, 0,  //
      0, 0, 0, 1;
  return M;
}

inline Eigen::Matrix4d puma_force_matrix() {
  Eigen::Matrix4d M;
  M << -1, 0, 0, 0,   //
      0, 0, -1, 0,    //
      0, -1, 0, -15,  //
      0, 0, 0, 1;
  return M;
}

inline InstalledTask layup_task() {
  InstalledTask task;
  task.add_sensor(layup_camera());
  task.add_sensor(layup_force());
  task.add_actuator(Actuator("puma", 80, {0.2, 0.01}, {0.1, 0.005}));
  task.add_actuator(Actuator("table", 82, {0, 0.1}, {0, 0.01}));
  task.add_relationship("puma", "camera", puma_camera_matrix());
  task.add_relationship("puma", "force", puma_force_matrix());
  task.check_counts(2, 2);
  task.check_complete();
  return task;
}

inline StateTable layup_states() {
  StateTable states;
  const Vector6 none = Vector6::Zero();
  const Vector6 ones = Vector6::Ones();
  states.add(State("STACK", Correction(Vector6{0, 0, 50, 0, 0, 0}), none, ones));
  states.add(State("SAFE", Correction(none), none, ones));
  states.add(State("START", Correction(Vector6{0, 0, 20, 0, 0, 0}), Vector6{1, 1, 1, 0, 0, 0},
                   Vector6{0.1, 1, 1, 1, 1, 1}));
  states.add(State("END", Correction(Vector6{-5, 0, 10, 0, 0, 0}), Vector6{1, 1, 1, 0, 0, 0},
                   Vector6{0.1, 1, 1, 1, 1, 1}));
  states.teach("STACK", Pose(500, -300, 100, 0, 0, 0));
  states.teach("SAFE", Pose(400, 0, 400, 0, 0, 0));
  states.teach("START", Pose(450, 0, 150, 0, 0, 0));
  states.teach("END", Pose(950, 0, 150, 0, 0, 0));
  return states;
}

}  // namespace slp::test
