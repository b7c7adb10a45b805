#include "runtime/world_correction.hpp"

#include <cmath>

namespace slp {
namespace {

// A component of a unit correction smaller than this is rounding, not a measured component.
constexpr double measured_threshold = 1e-9;

// What a correction measures of `c`: its translation or its turn, the other half 0.
Vector6 measured_half(const Attribute& attribute, const Vector6& c) {
  Vector6 h = Vector6::Zero();
  if (attribute.correction.q.isZero(0.0)) {
    h.head<3>() = c.head<3>();
  } else {
    h.tail<3>() = c.tail<3>();
  }
  return h;
}

}  // namespace

Vector6 masked(const Attribute& attribute, const Vector6& c) {
  if (!attribute.mask) return c;
  const Vector6& M = *attribute.mask;
  const Vector6 h = measured_half(attribute, c);
  const double whole = h.squaredNorm();
  const double kept = h.dot(h.cwiseProduct(M));
  if (!(whole > 0.0)) return c.cwiseProduct(M);
  if (!(kept > measured_threshold * whole)) return Vector6::Zero();
  return (whole / kept) * c.cwiseProduct(M);
}

bool masked_away(const Attribute& attribute, const Vector6& unit) {
  if (!attribute.mask) return false;
  const Vector6 h = measured_half(attribute, unit);
  return !(h.dot(h.cwiseProduct(*attribute.mask)) > measured_threshold * h.squaredNorm());
}

Eigen::Isometry3d sensor_motion(const AttributeCorrection& correction, double size) {
  Eigen::Isometry3d C_sensor = Eigen::Isometry3d::Identity();
  if (correction.q == Eigen::Vector3d::Zero()) {
    C_sensor.translation() = size * correction.p;  // pure translation (p is a unit vector)
    return C_sensor;
  }
  // A turn about the axis q through the point p (the sensor origin when p = 0): x ↦ R (x − p) + p.
  C_sensor.linear() =
      Eigen::AngleAxisd(size * radians_per_degree, correction.q.normalized()).toRotationMatrix();
  C_sensor.translation() = correction.p - C_sensor.linear() * correction.p;
  return C_sensor;
}

Correction world_correction(const AttributeCorrection& correction, double size,
                            const Eigen::Isometry3d& X_world_sensor, const Eigen::Vector3d& p_world_point) {
  const Eigen::Isometry3d C_world = change_frame(X_world_sensor, sensor_motion(correction, size));
  return correction_at(C_world, p_world_point);
}

Correction attribute_world_correction(const Sensor& sensor, std::size_t attribute, double desired,
                                      double reading, const Eigen::Isometry3d& X_world_sensor,
                                      const Eigen::Vector3d& p_world_point) {
  const double error = desired - reading;             // §2.1
  const double size = sensor.size(attribute, error);  // §2.2
  const Attribute& a = sensor.attribute(attribute);
  return Correction(masked(a, world_correction(a.correction, size, X_world_sensor, p_world_point).vector()));
}

Vector6 measurement_matrix(const Sensor& sensor, std::span<const std::size_t> attributes,
                           const Eigen::Isometry3d& X_world_sensor, const Eigen::Vector3d& p_world_point) {
  Vector6 H = Vector6::Zero();
  for (const std::size_t attribute : attributes) {
    const Attribute& a = sensor.attribute(attribute);
    const Vector6 unit =
        masked(a, world_correction(a.correction, 1.0, X_world_sensor, p_world_point).vector());
    for (int i = 0; i < 6; ++i) {
      if (std::abs(unit[i]) > measured_threshold) H[i] = 1.0;
    }
  }
  return H;
}

}  // namespace slp
