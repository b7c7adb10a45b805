#include "runtime/simulated_reading.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace slp {
namespace {

// The probe points of the linearity test: several decades, both signs, nothing symmetric only.
constexpr std::array<double, 12> probe_points = {1e-3, -1e-3, 0.37,  -0.5,   1.0, -1.0,
                                                 7.25, -9.5,  100.0, -250.0, 1e4, -1e4};
constexpr double linear_tolerance = 1e-12;
// Doublings of the bracket search: from the first guess up to 2^200 times it.
constexpr int bracket_doublings = 200;
constexpr int solve_iterations = 200;

}  // namespace

SizeInverse::SizeInverse(SizeFunction size) {
  if (!size) return;
  const double slope = size(1.0);
  bool linear = std::isfinite(slope) && slope != 0.0 && size(0.0) == 0.0;
  for (const double x : probe_points) {
    if (!linear) break;
    const double expected = slope * x;
    linear = std::abs(size(x) - expected) <= linear_tolerance * std::abs(expected);
  }
  if (linear) {
    units_per_move_ = 1.0 / slope;
    return;
  }
  // A first guess of the scale for the bracket search: the secant slope through ±1.
  const double secant = (size(1.0) - size(-1.0)) / 2.0;
  guess_units_per_move_ = std::isfinite(secant) && secant != 0.0 ? 1.0 / std::abs(secant) : 1.0;
  size_ = std::move(size);
}

double SizeInverse::solve(double move) const {
  const auto f = [&](double e) { return size_(e) - move; };
  double a = 0.0;
  double fa = f(a);
  if (fa == 0.0) return a;
  // Find b with f(b) of the other sign, trying both directions: a monotonic function crosses
  // `move` on one side of 0 only.
  double step = std::abs(move) * guess_units_per_move_;
  if (!(step > 0.0) || !std::isfinite(step)) step = 1.0;
  double b = 0.0, fb = fa;
  bool bracketed = false;
  for (int k = 0; k < bracket_doublings && !bracketed; ++k, step *= 2.0) {
    for (const double candidate : {step, -step}) {
      const double fc = f(candidate);
      if (std::isfinite(fc) && (fc == 0.0 || std::signbit(fc) != std::signbit(fa))) {
        b = candidate;
        fb = fc;
        bracketed = true;
        break;
      }
    }
  }
  if (!bracketed) {
    // Unreachable: the widest step in the direction the function was heading.
    return std::copysign(step, move * guess_units_per_move_);
  }
  if (fb == 0.0) return b;
  // Illinois false position: secant steps that keep the root bracketed in [a, b]; when the same
  // end is kept twice in a row, its value is halved so that it does not stick. Exact in one step
  // for a linear function.
  int kept = 0;  // +1: a was kept last time, -1: b was
  double best = std::abs(fa) < std::abs(fb) ? a : b;
  double best_residual = std::min(std::abs(fa), std::abs(fb));
  for (int i = 0; i < solve_iterations; ++i) {
    const double c = (fa * b - fb * a) / (fa - fb);
    if (!(c > std::min(a, b) && c < std::max(a, b))) break;  // no representable point left between
    const double fc = f(c);
    if (fc == 0.0) return c;
    if (std::abs(fc) < best_residual) {
      best = c;
      best_residual = std::abs(fc);
    }
    if (std::signbit(fc) == std::signbit(fb)) {
      b = c;
      fb = fc;
      if (kept == 1) fa /= 2.0;
      kept = 1;
    } else {
      a = c;
      fa = fc;
      if (kept == -1) fb /= 2.0;
      kept = -1;
    }
    if (std::abs(b - a) <=
        4.0 * std::numeric_limits<double>::epsilon() * std::max(std::abs(a), std::abs(b))) {
      break;
    }
  }
  return best;
}

SimulatedAttribute::SimulatedAttribute(const Attribute& attribute, const SizeFunction& size)
    : inverse_(size), range_(attribute.range), free_(attribute.free_reading) {
  const AttributeCorrection& c = attribute.correction;
  turns_ = c.q != Eigen::Vector3d::Zero();
  const Eigen::Vector3d& direction = turns_ ? c.q : c.p;
  // The definitions give unit vectors to 3 decimals; normalise so that a projection is a length.
  if (direction != Eigen::Vector3d::Zero()) axis_ = direction.normalized();
}

double SimulatedAttribute::free_space_reading(double move) const {
  double z = free_.value_or(0.0) - inverse_(move);
  if (range_) z = std::clamp(std::round(z), range_->low, range_->high);
  return z;
}

double SimulatedAttribute::reading(double move, double set_point) const {
  // model.md §2 run backwards: the servo computes m = size(w − z) and moves by m, so the true
  // move size m reads z = w − size⁻¹(m).
  double z = set_point - inverse_(move);
  if (range_) {
    z = std::round(z);
    if (!(z >= range_->low && z <= range_->high)) z = range_->low - 1.0;
  }
  return z;
}

}  // namespace slp
