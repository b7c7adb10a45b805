#pragma once
// One simulated actuator (simulation.md "Truth and estimate"): its controller, which knows where it
// was told to go, and its true pose, which also carries the repeatability error the controller
// cannot see.

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "runtime/actuator.hpp"
#include "runtime/correction.hpp"
#include "runtime/pose.hpp"
#include "runtime/random.hpp"
#include "runtime/vector6.hpp"

namespace slp {

// Each pose component rounded to the nearest multiple of its resolution (translational for
// x y z, rotational for o a t; a resolution of 0 leaves the component exact). The angles are
// those of Pose::from_transform (o, t in (−180, 180], a in [0, 180]).
Pose quantised(const Pose& X, const Vector6& resolution);

class SimulatedActuator {
 public:
  // Starts at the origin of its frame, at 100 % speed and acceleration, with the repeatability
  // noise of its definition (model.md §8: repeatability² / 3 + resolution² / 12).
  explicit SimulatedActuator(const Actuator& definition);

  const std::string& name() const { return name_; }
  int address() const { return address_; }
  const Vector6& resolution() const { return resolution_; }
  // Its definition's reach (docs/definitions.md, "Reach"): the controller refuses a target beyond it.
  const Reach& reach() const { return reach_; }

  // Where the controller believes it stands: the last commanded pose rounded to the resolution.
  const Eigen::Isometry3d& X_commanded() const { return X_commanded_; }
  Pose commanded_pose() const {
    return angles_known_ ? Pose(commanded_) : Pose::from_transform(X_commanded_);
  }
  // Where it really stands: the commanded pose plus this move's repeatability error.
  const Eigen::Isometry3d& X_true() const { return X_true_; }

  // Commands 3, 9, 10: go to `target`. Commands 5: move by `d` (world frame, referred to the
  // actuator's origin, model.md §1) from where the controller believes it stands. Either way the
  // controller rounds the target to its resolution and the arm lands there with a fresh
  // repeatability error of the simulated variance (errors of successive moves do not add up).
  void move_to(const Pose& target, Random& random);
  void move_by(const Correction& d, Random& random);

  // `SIMULATE ACTUATOR NOISE`: variance per component (mm², deg²) of every later move's error.
  void set_noise(const Vector6& variance);
  const Vector6& noise() const { return noise_; }

  double speed_percent = 100.0;         // command 1: the speed of motions to states
  double acceleration_percent = 100.0;  // command 2: kept, does not change the simulated time
  bool stopped = false;                 // command 13 until command 11

  // The coordinates the controller holds under a state's name (commands 3, 4, 6, 8, 9, 10).
  const Pose* stored_state(std::string_view state) const;
  void store_state(std::string_view state, const Pose& X);

 private:
  void land(const Eigen::Isometry3d& X_target, Random& random);
  void add_repeatability_error(Random& random);

  std::string name_;
  int address_;
  Vector6 resolution_;
  Reach reach_;
  bool exact_ = true;  // every resolution is 0: no rounding, no Euler angles needed
  Vector6 noise_;
  Vector6 noise_sd_;
  bool noiseless_ = true;
  Eigen::Isometry3d X_commanded_ = Eigen::Isometry3d::Identity();
  // The commanded pose as rounded (x y z o a t), when known: a move that does not turn keeps the
  // angles, so it needs no conversion between matrix and Euler angles (the servo's hot path).
  Vector6 commanded_ = Vector6::Zero();
  bool angles_known_ = true;
  Eigen::Isometry3d X_true_ = Eigen::Isometry3d::Identity();
  std::vector<std::pair<std::string, Pose>> stored_states_;
};

}  // namespace slp
