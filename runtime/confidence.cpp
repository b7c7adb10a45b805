#include "runtime/confidence.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace slp {
namespace {

// Φ(x) − Φ(y) for x ≥ y, in the tail that keeps its digits.
double normal_between(double x, double y) {
  const double root_half = std::sqrt(0.5);
  if (y >= 0.0) return 0.5 * (std::erfc(y * root_half) - std::erfc(x * root_half));
  if (x <= 0.0) return 0.5 * (std::erfc(-x * root_half) - std::erfc(-y * root_half));
  return 1.0 - 0.5 * (std::erfc(x * root_half) + std::erfc(-y * root_half));
}

}  // namespace

double within_probability(double mean, double sd, double tolerance) {
  if (!(tolerance >= 0.0)) return 0.0;
  if (!(sd > 0.0)) return std::abs(mean) <= tolerance ? 1.0 : 0.0;
  return normal_between((tolerance - mean) / sd, (-tolerance - mean) / sd);
}

double two_sided_quantile(double confidence) {
  // Bisection on the monotone P(|z| ≤ x): 200 halvings of [0, 40] reach the double's resolution.
  double low = 0.0, high = 40.0;
  for (int i = 0; i < 200 && high - low > 1e-15; ++i) {
    const double middle = 0.5 * (low + high);
    (within_probability(0.0, 1.0, middle) < confidence ? low : high) = middle;
  }
  return 0.5 * (low + high);
}

double channel_tolerance(const Vector6& unit, const Vector6& touched, const Vector6& tolerance) {
  double along = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 6; ++i) {
    if (touched[i] == 0.0 || unit[i] == 0.0) continue;
    along = std::min(along, tolerance[i] / std::abs(unit[i]));
  }
  return along;
}

double fixed_sample_readings(double reading_variance, double tolerance, double confidence) {
  if (!(reading_variance > 0.0)) return 0.0;
  if (!(tolerance > 0.0)) return std::numeric_limits<double>::infinity();
  const double z = two_sided_quantile(confidence);
  return z * z * reading_variance / (tolerance * tolerance);
}

}  // namespace slp
