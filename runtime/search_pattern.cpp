#include "runtime/search_pattern.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace slp {
namespace {

// n: the points on either side of the centre along each axis.
int half_count(double radius, double step) { return static_cast<int>(std::floor(radius / step + 1e-9)); }

}  // namespace

double search_point_count(double radius, double step) {
  const double n = std::floor(radius / step + 1e-9);
  return (2.0 * n + 1.0) * (2.0 * n + 1.0);
}

std::optional<std::string> search_bounds_problem(double radius, double step) {
  if (!(radius > 0.0) || !std::isfinite(radius)) {
    return fmt::format("the bound of a search (WITHIN) must be a positive number of mm, not {}", radius);
  }
  if (!(step > 0.0) || !std::isfinite(step)) {
    return fmt::format("the step of a search must be a positive number of mm, not {}", step);
  }
  if (step > radius) {
    return fmt::format(
        "the step of a search ({} mm) must be at most its bound ({} mm): it would visit "
        "the state alone",
        step, radius);
  }
  const double count = search_point_count(radius, step);
  if (count > double(max_search_points)) {
    return fmt::format(
        "a search visits at most {} points; this one would visit {} (within {} mm in "
        "steps of {} mm)",
        max_search_points, count, radius, step);
  }
  return std::nullopt;
}

std::vector<Eigen::Vector2d> search_points(SearchPattern pattern, double radius, double step) {
  if (const auto problem = search_bounds_problem(radius, step)) throw std::invalid_argument(*problem);
  const int n = half_count(radius, step);
  const auto side = static_cast<std::size_t>(2 * n + 1);
  std::vector<Eigen::Vector2d> points;
  points.reserve(side * side);
  if (pattern == SearchPattern::raster) {
    for (int row = -n; row <= n; ++row) {
      const bool forward = (row + n) % 2 == 0;
      for (int k = -n; k <= n; ++k) points.emplace_back(step * (forward ? k : -k), step * row);
    }
    return points;
  }
  // The square spiral: legs right, up, left, down of lengths 1, 1, 2, 2, 3, 3, ..., 2n, 2n, and a
  // last leg right of 2n that closes the square of half-width n: (2n + 1)² - 1 steps in all.
  static constexpr int dx[] = {1, 0, -1, 0};
  static constexpr int dy[] = {0, 1, 0, -1};
  int x = 0, y = 0;
  points.emplace_back(0.0, 0.0);
  const int legs = 4 * n + 1;
  for (int leg = 0; leg < legs; ++leg) {
    const int length = leg == 4 * n ? 2 * n : leg / 2 + 1;
    for (int i = 0; i < length; ++i) {
      x += dx[leg % 4];
      y += dy[leg % 4];
      points.emplace_back(step * x, step * y);
    }
  }
  return points;
}

std::vector<Eigen::Vector2d> remembered_order(std::vector<Eigen::Vector2d> points,
                                              const Eigen::Vector2d& centre,
                                              std::span<const Eigen::Vector2d> finds, double step) {
  if (finds.empty() || points.size() < 2) return points;
  // Stone (1975), optimal search: with one look per point and a sensor that sees the part where it
  // is, the fewest looks on average come from looking in the order of the part's probability; the
  // past finds estimate it (a kernel density), the pattern's order ranks the points they say
  // nothing of.
  std::vector<double> density(points.size(), 0.0);
  const double two_h2 = 2.0 * step * step;
  for (std::size_t i = 1; i < points.size(); ++i) {
    double weight = 1.0;
    for (std::size_t k = finds.size(); k-- > 0; weight *= search_memory_forgetting) {
      density[i] += weight * std::exp(-(centre + points[i] - finds[k]).squaredNorm() / two_h2);
    }
    if (density[i] < 1e-3) density[i] = 0.0;
  }
  std::vector<std::size_t> order(points.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin() + 1, order.end(),
                   [&](std::size_t a, std::size_t b) { return density[a] > density[b]; });
  std::vector<Eigen::Vector2d> sorted;
  sorted.reserve(points.size());
  for (const std::size_t i : order) sorted.push_back(points[i]);
  return sorted;
}

const char* search_pattern_name(SearchPattern pattern) {
  return pattern == SearchPattern::spiral ? "spiral" : "raster";
}

}  // namespace slp
