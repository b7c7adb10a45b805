#pragma once
// Six-component vectors, always ordered (x, y, z, o, a, t) for poses and
// (dx, dy, dz, δx, δy, δz) for corrections. Units: mm and degrees.

#include <array>
#include <numbers>
#include <string_view>

#include <Eigen/Core>

namespace slp {

using Vector6 = Eigen::Matrix<double, 6, 1>;

// Angles are written in degrees everywhere (spec README); Eigen works in radians.
inline constexpr double radians_per_degree = std::numbers::pi / 180.0;
inline constexpr double degrees_per_radian = 180.0 / std::numbers::pi;

inline constexpr std::array<std::string_view, 6> component_names = {"x", "y", "z", "o", "a", "t"};

// The index of component `name` (`x y z o a t`, lower case), or -1.
int component_index(std::string_view name);

}  // namespace slp
