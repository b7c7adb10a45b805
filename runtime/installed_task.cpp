#include "runtime/installed_task.hpp"

#include <fmt/format.h>
#include <Eigen/SVD>

#include <atomic>
#include <vector>

#include "names/names.hpp"
#include "runtime/definition_error.hpp"

namespace slp {

InstalledTask::InstalledTask() {
  static std::atomic<std::uint64_t> tasks_built{0};
  stamp_ = ++tasks_built;
}

namespace {

// files.md: the rotation part must be orthonormal to 1e-3.
constexpr double orthonormal_tolerance = 1e-3;

[[noreturn]] void fail_block(const std::string& header, const std::string& what) {
  throw DefinitionError(DefinitionKind::relationship, header,
                        fmt::format("relationship `{}`: {}", header, what));
}

}  // namespace

Eigen::Isometry3d checked_rigid_transform(const std::string& header, const Eigen::Matrix4d& M) {
  if (!M.allFinite()) fail_block(header, "the matrix has an entry that is not a number");
  if (M.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) {
    fail_block(header, fmt::format("the bottom row is ({}, {}, {}, {}); it must be (0, 0, 0, 1)", M(3, 0),
                                   M(3, 1), M(3, 2), M(3, 3)));
  }
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  const double deviation = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (deviation > orthonormal_tolerance) {
    fail_block(header,
               fmt::format("the rotation part is not orthonormal (RᵀR differs from the identity by up to "
                           "{:.3g}; at most {} is allowed)",
                           deviation, orthonormal_tolerance));
  }
  if (R.determinant() < 0.0) {
    fail_block(header, "the rotation part is a reflection (determinant -1), not a rotation");
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  if (deviation > 1e-12) {
    // The nearest rotation (in the Frobenius norm): U Vᵀ of the singular value decomposition.
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
    X.linear() = svd.matrixU() * svd.matrixV().transpose();
  }
  X.translation() = M.topRightCorner<3, 1>();
  return X;
}

Sensor& InstalledTask::add_sensor(Sensor sensor) { return sensors_.add(std::move(sensor)); }

Sensor& InstalledTask::add_compound(Sensor compound) {
  const Sensor& frame = sensors_.at(compound.parts().at(0));
  if (frame.mounting() != compound.mounting()) {
    throw DefinitionError(DefinitionKind::sensor, compound.name(),
                          fmt::format("compound sensor `{}` is mounted as its first part `{}` is ({})",
                                      compound.name(), frame.name(), to_string(frame.mounting())));
  }
  const std::string frame_key = fold_case(frame.name());
  Sensor& added = sensors_.add(std::move(compound));
  const std::string key = fold_case(added.name());
  std::vector<std::pair<std::pair<std::string, std::string>, Relationship>> copies;
  for (const auto& [pair, relationship] : relationships_) {
    if (pair.second != frame_key) continue;
    Relationship copy = relationship;
    copy.sensor = added.name();
    copies.emplace_back(std::make_pair(pair.first, key), std::move(copy));
  }
  for (auto& [pair, relationship] : copies) relationships_.emplace(std::move(pair), std::move(relationship));
  return added;
}

Actuator& InstalledTask::add_actuator(Actuator actuator) { return actuators_.add(std::move(actuator)); }

void InstalledTask::add_relationship(std::string_view first, std::string_view sensor_name,
                                     const Eigen::Matrix4d& M) {
  const std::string header = fmt::format("{} {}", first, sensor_name);
  const bool to_world = same_name(first, "world");
  const Sensor* sensor = sensors_.find(sensor_name);
  if (sensor == nullptr) fail_block(header, fmt::format("no sensor `{}` is defined", sensor_name));
  const Actuator* actuator = nullptr;
  if (!to_world) {
    actuator = actuators_.find(first);
    if (actuator == nullptr) fail_block(header, fmt::format("no actuator `{}` is defined", first));
    if (sensor->is_static()) {
      fail_block(header, fmt::format("`{}` is a static sensor: relate it to `world`, not to an actuator",
                                     sensor->name()));
    }
  } else if (!sensor->is_static()) {
    fail_block(header,
               fmt::format("`{}` is a dynamic sensor: relate it to the actuator that carries it, not to "
                           "`world`",
                           sensor->name()));
  }
  auto key =
      std::make_pair(to_world ? std::string() : fold_case(actuator->name()), fold_case(sensor->name()));
  if (relationships_.contains(key)) fail_block(header, "the block is given twice");
  relationships_.emplace(std::move(key), Relationship{header, to_world ? std::string() : actuator->name(),
                                                      sensor->name(), checked_rigid_transform(header, M)});
}

const IoChannel& InstalledTask::add_io_channel(IoChannel channel) {
  if (const Sensor* sensor = sensors_.find(channel.device)) {
    throw DefinitionError(DefinitionKind::io_channel, channel.name,
                          fmt::format("the {} belongs to `{}`, which is a sensor: a channel's device is "
                                      "an I/O device or an actuator",
                                      channel.description(), sensor->name()));
  }
  if (const Actuator* actuator = actuators_.find(channel.device)) {
    const std::string key = fold_case(channel.name);
    if (key.size() == 1 && std::string_view("xyzoat").find(key[0]) != std::string_view::npos) {
      throw DefinitionError(DefinitionKind::io_channel, channel.name,
                            fmt::format("a channel of actuator `{}` may not be called `{}`: `{} OF {}` is "
                                        "a component of its pose",
                                        actuator->name(), channel.name, channel.name, actuator->name()));
    }
    channel.device = actuator->name();  // spelled as the actuator is
  }
  return io_channels_.add(std::move(channel));
}

void InstalledTask::check_counts(std::size_t declared_sensors, std::size_t declared_actuators) const {
  if (declared_sensors != sensors_.size()) {
    throw DefinitionError(DefinitionKind::task, "sensors",
                          fmt::format("the installed task declares {} sensors but defines {}",
                                      declared_sensors, sensors_.size()));
  }
  if (declared_actuators != actuators_.size()) {
    throw DefinitionError(DefinitionKind::task, "actuators",
                          fmt::format("the installed task declares {} actuators but defines {}",
                                      declared_actuators, actuators_.size()));
  }
}

void InstalledTask::check_complete() const {
  for (const Sensor& sensor : sensors_) {
    if (sensor.is_static() && !X_world_sensor(sensor.name())) {
      throw DefinitionError(DefinitionKind::sensor, sensor.name(),
                            fmt::format("static sensor `{}` has no `world {}` relationship block",
                                        sensor.name(), sensor.name()));
    }
  }
}

std::optional<Eigen::Isometry3d> InstalledTask::X_actuator_sensor(std::string_view actuator,
                                                                  std::string_view sensor) const {
  const auto found = relationships_.find(std::make_pair(fold_case(actuator), fold_case(sensor)));
  if (found == relationships_.end()) return std::nullopt;
  return found->second.X_frame_sensor;
}

std::optional<Eigen::Isometry3d> InstalledTask::X_world_sensor(std::string_view sensor) const {
  const auto found = relationships_.find(std::make_pair(std::string(), fold_case(sensor)));
  if (found == relationships_.end()) return std::nullopt;
  return found->second.X_frame_sensor;
}

bool InstalledTask::can_servo(std::string_view actuator, std::string_view sensor) const {
  const Sensor* s = sensors_.find(sensor);
  if (s == nullptr || actuators_.find(actuator) == nullptr) return false;
  return s->is_static() ? X_world_sensor(sensor).has_value()
                        : X_actuator_sensor(actuator, sensor).has_value();
}

std::optional<Eigen::Isometry3d> InstalledTask::sensor_to_world(
    std::string_view actuator, std::string_view sensor, const Eigen::Isometry3d& X_world_actuator) const {
  const Sensor* s = sensors_.find(sensor);
  if (s == nullptr) return std::nullopt;
  if (s->is_static()) return X_world_sensor(sensor);
  const auto X_actuator_sensor_block = X_actuator_sensor(actuator, sensor);
  if (!X_actuator_sensor_block) return std::nullopt;
  return X_world_actuator * *X_actuator_sensor_block;
}

}  // namespace slp
