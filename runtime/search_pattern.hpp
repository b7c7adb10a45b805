#pragma once
// The points of a search for a lost part (language.md, *SEARCH*): offsets in the plane of the
// search, from the state searched around, in the order the actuator visits them. Both patterns
// visit the same points, a square grid of pitch `step` filling the square of half-width `radius`
// (n = floor(radius / step) points on either side of the centre, (2n + 1)² points in all); they
// differ in the order, and successive points are always one step apart.
//
// - spiral: from the centre outwards, ring by ring (the square spiral: right 1, up 1, left 2,
//   down 2, right 3, ...), so the points near the state come first.
// - raster: row by row from the corner (−n, −n), each row the other way from the one before
//   (boustrophedon), so the whole square is swept with no long move.

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace slp {

enum class SearchPattern { spiral, raster };

// The most points a search may visit: (2 · 49 + 1)² = 9801 of them fit, 10201 do not.
inline constexpr std::size_t max_search_points = 10000;

// How many points a search within `radius` in steps of `step` visits, (2n + 1)², with n =
// floor(radius / step) taken with a tolerance of 1e-9 (so 3 / 0.1 is 30); as a double, so that
// an absurd ratio does not overflow. Both positive.
double search_point_count(double radius, double step);

// What is wrong with a search's bounds, in words (`the step of a search must be positive, not
// 0`), or none: radius and step positive and finite, the step at most the radius, at most
// max_search_points points.
std::optional<std::string> search_bounds_problem(double radius, double step);

// The points, offsets (x, y) in mm in the plane of the search, in visiting order; the spiral's
// first is (0, 0). Throws std::invalid_argument when search_bounds_problem has something to say.
std::vector<Eigen::Vector2d> search_points(SearchPattern pattern, double radius, double step);

// docs/model.md, "The search that remembers": how much a past find counts against the one after it
// (exponential forgetting: a find ten searches old counts a third), and how many are kept.
inline constexpr double search_memory_forgetting = 0.9;
inline constexpr std::size_t search_memory_finds = 256;

// `points` (a pattern's, offsets from `centre`, in its visiting order) in the order of the search
// that remembers: by the density of the past finds (`finds`, absolute x y in mm, oldest first) at
// each point, a Gaussian kernel of width `step` weighted by search_memory_forgetting^age, highest
// first; points where the density is below 1e-3 of a fresh find's peak keep the pattern's order,
// after them. The pattern's first point stays first (it is read on arrival). Without finds the
// pattern's order.
std::vector<Eigen::Vector2d> remembered_order(std::vector<Eigen::Vector2d> points,
                                              const Eigen::Vector2d& centre,
                                              std::span<const Eigen::Vector2d> finds, double step);

// `spiral`, `raster`, for messages.
const char* search_pattern_name(SearchPattern pattern);

}  // namespace slp
