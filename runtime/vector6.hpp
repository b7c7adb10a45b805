#pragma once
// Six-component vectors, always ordered (x, y, z, o, a, t) for poses and
// (dx, dy, dz, δx, δy, δz) for corrections. Units: mm and degrees.

#include <array>
#include <string_view>

#include <Eigen/Core>

namespace slp {

using Vector6 = Eigen::Matrix<double, 6, 1>;

inline constexpr std::array<std::string_view, 6> component_names = {"x", "y", "z", "o", "a", "t"};

// The index of component `name` (`x y z o a t`, lower case), or -1.
int component_index(std::string_view name);

}  // namespace slp
