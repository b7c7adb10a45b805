#include "runtime/conditions.hpp"

#include <cmath>
#include <limits>

namespace slp {
namespace {

constexpr double orthogonality_tolerance = 1e-9;
constexpr double touched_threshold = 1e-9;  // as world_correction.cpp's measured_threshold

}  // namespace

bool pairwise_orthogonal(std::span<const Vector6> unit_corrections) {
  for (std::size_t m = 0; m < unit_corrections.size(); ++m) {
    for (std::size_t n = m + 1; n < unit_corrections.size(); ++n) {
      const double scale = unit_corrections[m].norm() * unit_corrections[n].norm();
      if (std::abs(unit_corrections[m].dot(unit_corrections[n])) > orthogonality_tolerance * scale)
        return false;
    }
  }
  return true;
}

Vector6 touched_components(const Vector6& unit_correction) {
  Vector6 touched;
  for (int i = 0; i < 6; ++i) touched[i] = std::abs(unit_correction[i]) > touched_threshold ? 1.0 : 0.0;
  return touched;
}

BoxIntersection intersect_tolerance_boxes(std::span<const Vector6> moves, std::span<const Vector6> touched,
                                          const Vector6& tolerance) {
  BoxIntersection result;
  for (int i = 0; i < 6; ++i) {
    double low = std::numeric_limits<double>::infinity();
    double high = -std::numeric_limits<double>::infinity();
    std::size_t lowest = 0, highest = 0;
    bool any = false;
    for (std::size_t n = 0; n < moves.size(); ++n) {
      if (touched[n][i] == 0.0) continue;
      any = true;
      if (moves[n][i] < low) low = moves[n][i], lowest = n;
      if (moves[n][i] > high) high = moves[n][i], highest = n;
    }
    if (!any) continue;
    // model.md §6: the boxes [Xₙ − A, Xₙ + A] have a common point iff max − min < 2 A (boxes of
    // zero width meet where they coincide).
    if (!(high - low < 2.0 * tolerance[i]) && high != low) {
      if (result.meets) {
        result.meets = false;
        result.component = i;
        result.lowest = lowest;
        result.highest = highest;
        result.spread = high - low;
      }
      continue;
    }
    result.centre[i] = 0.5 * (high + low);
  }
  if (!result.meets) result.centre.setZero();
  return result;
}

}  // namespace slp
