#pragma once
// From an attribute error to a world correction, and the measurement matrix H (model.md §2).

#include <cstddef>
#include <span>

#include <Eigen/Geometry>

#include "runtime/correction.hpp"
#include "runtime/sensor.hpp"
#include "runtime/vector6.hpp"

namespace slp {

// model.md §2.3: the sensor-frame motion of a move of `size` (mm or degrees) along an attribute's
// correction: translate by size · p (q = 0); turn size degrees about the axis q through the
// sensor origin (p = 0) or through the point p; the identity when both are zero.
Eigen::Isometry3d sensor_motion(const AttributeCorrection& correction, double size);

// model.md §2.3–2.5 for a move of `size`: C_w = T · C_s · T⁻¹ with T = X_world_sensor, expressed
// as a correction referred to `p_world_point`, the point it will be applied at (the actuator's
// origin while servoing), so that pose + correction performs the motion C_w exactly.
// Allocation-free.
Correction world_correction(const AttributeCorrection& correction, double size,
                            const Eigen::Isometry3d& X_world_sensor, const Eigen::Vector3d& p_world_point);

// docs/definitions.md, `mask ATTR: x y`: the world correction `c` of `attribute` with the
// components its mask leaves out set to 0, the rest scaled so that the move still changes the
// attribute's reading as much as `c` does (the kept part h_M of the half the attribute measures,
// h, its translation when it translates, its turn when it turns: c_M |h|² / (h · h_M)). Without a
// mask, `c` itself. Zero when the mask keeps nothing of h (masked_away).
Vector6 masked(const Attribute& attribute, const Vector6& c);
// Whether the mask of `attribute` keeps nothing of what its unit world correction `unit` measures
// (h · h_M ≤ 10⁻⁹ |h|²): nothing is left for it to correct (a check error where the check sees it, a
// servo's invalid request at run time). False without a mask.
bool masked_away(const Attribute& attribute, const Vector6& unit);

// model.md §2.1–2.5: e = desired − reading, m = the sensor's size of e, then as above.
Correction attribute_world_correction(const Sensor& sensor, std::size_t attribute, double desired,
                                      double reading, const Eigen::Isometry3d& X_world_sensor,
                                      const Eigen::Vector3d& p_world_point);

// What a sensing channel measures of its unit world correction `unit` (docs/model.md, "The state
// filter"): the translation along its direction for a translating attribute (q = 0), the turn about
// its axis for a turning one; the other half zero, so that h · unit = 1.
inline Vector6 channel_direction(const Vector6& unit, bool translating) {
  Vector6 h = Vector6::Zero();
  if (translating) {
    h.head<3>() = unit.head<3>();
  } else {
    h.tail<3>() = unit.tail<3>();
  }
  return h;
}

// model.md §2, H: 1 in every component where the unit world correction (size 1) of any of the used
// attributes is non-zero (beyond 1e-9), else 0.
Vector6 measurement_matrix(const Sensor& sensor, std::span<const std::size_t> attributes,
                           const Eigen::Isometry3d& X_world_sensor, const Eigen::Vector3d& p_world_point);

}  // namespace slp
