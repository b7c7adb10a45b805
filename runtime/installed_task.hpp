#pragma once
// The installed task: the sensors and actuators in use and how their frames relate (files.md
// "Installed task file").

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include <Eigen/Geometry>

#include "runtime/actuator.hpp"
#include "runtime/digital_io.hpp"
#include "runtime/named_table.hpp"
#include "runtime/pose.hpp"
#include "runtime/sensor.hpp"

namespace slp {

// A relationship block: X_actuator_sensor for a dynamic sensor, X_world_sensor for a static one.
struct Relationship {
  std::string header;                // "puma camera", "world areacam": as written, for messages
  std::string actuator;              // the actuator's name as defined; empty for `world`
  std::string sensor;                // the sensor's name as defined
  Eigen::Isometry3d X_frame_sensor;  // sensor coordinates to actuator (or world) coordinates
};

// Checks a relationship matrix (bottom row 0 0 0 1, rotation orthonormal to 1e-3 and not a
// reflection) and returns it as a rigid transform with its rotation made exactly orthonormal
// (the nearest rotation, so written 3-decimal values such as 0.707 are accepted). Throws
// DefinitionError naming `header`.
Eigen::Isometry3d checked_rigid_transform(const std::string& header, const Eigen::Matrix4d& M);

class InstalledTask {
 public:
  InstalledTask();

  // Different for every task built (a copy keeps it: the same tables): the checks' bindings of
  // names (grammar/ast.hpp Binding) hold the stamp of the task they were resolved in.
  std::uint64_t stamp() const { return stamp_; }

  // Throw DefinitionError on a duplicate name (ignoring case).
  Sensor& add_sensor(Sensor sensor);
  Actuator& add_actuator(Actuator actuator);
  // A compound sensor (Sensor::compound) whose parts are sensors of this task: it is mounted where
  // its first part is and takes that part's relationship blocks (docs/definitions.md, "Compound
  // sensors"), so it can servo what its first part can. Throws DefinitionError as add_sensor, and
  // for a mounting other than its first part's.
  Sensor& add_compound(Sensor compound);

  // A relationship block `FIRST SENSOR` with its 4×4 matrix: FIRST is `world` (any case) for a
  // static sensor, else the name of an actuator carrying a dynamic sensor. Throws
  // DefinitionError naming the block for an unknown actuator or sensor, a static sensor related
  // to an actuator, a dynamic sensor related to world, a block given twice, or a bad matrix.
  void add_relationship(std::string_view first, std::string_view sensor, const Eigen::Matrix4d& M);

  // A digital input or output (docs/definitions.md, "Digital I/O"). Throws DefinitionError when its
  // device is a sensor's name, when a channel of an actuator is named like a pose component (x, y,
  // z, o, a, t: `x OF puma` is where the arm is), or as IoChannels::add.
  const IoChannel& add_io_channel(IoChannel channel);
  const IoChannels& io_channels() const { return io_channels_; }

  // The counts the file declares must match what it lists.
  void check_counts(std::size_t declared_sensors, std::size_t declared_actuators) const;
  // Every static sensor has its `world` block.
  void check_complete() const;

  const Sensor* find_sensor(std::string_view name) const { return sensors_.find(name); }
  const Actuator* find_actuator(std::string_view name) const { return actuators_.find(name); }
  const NamedTable<Sensor>& sensors() const { return sensors_; }
  const NamedTable<Actuator>& actuators() const { return actuators_; }
  const std::map<std::pair<std::string, std::string>, Relationship>& relationships() const {
    return relationships_;
  }

  // X_actuator_sensor of a dynamic sensor's block; none when the pair is not applicable.
  std::optional<Eigen::Isometry3d> X_actuator_sensor(std::string_view actuator,
                                                     std::string_view sensor) const;
  // X_world_sensor of a static sensor's block; none when it has no block.
  std::optional<Eigen::Isometry3d> X_world_sensor(std::string_view sensor) const;
  // Whether `sensor` can servo `actuator`: a static sensor with its world block, or a dynamic
  // sensor with an `ACTUATOR SENSOR` block.
  bool can_servo(std::string_view actuator, std::string_view sensor) const;

  // T of model.md §2.4 for servoing `actuator` standing at X_world_actuator: the installed world
  // transform of a static sensor, X_world_actuator · X_actuator_sensor for a dynamic one. None
  // when the pair is not applicable.
  std::optional<Eigen::Isometry3d> sensor_to_world(std::string_view actuator, std::string_view sensor,
                                                   const Eigen::Isometry3d& X_world_actuator) const;

 private:
  std::uint64_t stamp_;
  NamedTable<Sensor> sensors_{DefinitionKind::sensor};
  NamedTable<Actuator> actuators_{DefinitionKind::actuator};
  IoChannels io_channels_;
  // Keyed by (actuator key or "" for world, sensor key).
  std::map<std::pair<std::string, std::string>, Relationship> relationships_;
};

}  // namespace slp
