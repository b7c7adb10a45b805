#include "runtime/confidence.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <vector>

#include "runtime/actuator.hpp"
#include "runtime/conditions.hpp"
#include "runtime/fusion.hpp"
#include "runtime/sensor.hpp"
#include "runtime/world_correction.hpp"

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
  if (!(tolerance > 0.0)) return tolerance == 0.0 && sd == 0.0 && mean == 0.0 ? 1.0 : 0.0;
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

ConditionPromise condition_promise(const Sensor& sensor, std::size_t attribute, const Actuator& actuator,
                                   const Eigen::Isometry3d& X_world_sensor, const Eigen::Vector3d& p_world,
                                   const Vector6& state_tolerance) {
  const Attribute& a = sensor.attribute(attribute);
  const bool translating = a.correction.q.isZero(0.0);
  const Vector6 whole = world_correction(a.correction, 1.0, X_world_sensor, p_world).vector();
  const Vector6 unit = masked(a, whole);
  const Vector6 h = channel_direction(whole, translating);  // the reading sees every component
  const Vector6 actuator_noise = actuator.initial_noise();
  const Eigen::Vector3d axis = translating ? a.correction.p : a.correction.q;
  const Eigen::Vector3d sensor_half = translating ? sensor.noise().head<3>() : sensor.noise().tail<3>();
  ConditionPromise promise;
  promise.tolerance = channel_tolerance(unit, touched_components(unit), state_tolerance);
  promise.reading_variance = axis.cwiseProduct(axis).dot(sensor_half);
  if (!sensor.is_static()) promise.reading_variance += h.cwiseProduct(h).dot(actuator_noise);
  if (a.range) {
    // A size function may fail where the servo will never ask it (`10 / error` at 0): the lint then
    // goes without the rounding; the run reports such a failure where it happens.
    try {
      const double unit_move = sensor.size(attribute, 1.0) - sensor.size(attribute, 0.0);
      if (std::isfinite(unit_move)) promise.reading_variance += unit_move * unit_move / 12.0;
    } catch (const std::exception&) {
    }
  }
  promise.landing_variance = h.cwiseProduct(h).dot(actuator_noise);
  promise.unit = unit;
  promise.translating = translating;
  promise.jitter = sensor.is_static() ? 0.0 : h.cwiseProduct(h).dot(actuator_noise);
  return promise;
}

double fused_reading_variance(std::span<const ConditionPromise> promises, std::span<const int> sources,
                              std::size_t self) {
  const ConditionPromise& me = promises[self];
  std::vector<FusedEstimate::Reading> readings;
  for (std::size_t n = 0; n < promises.size(); ++n) {
    const ConditionPromise& o = promises[n];
    if (n != self && !(o.translating == me.translating && parallel_corrections(o.unit, me.unit))) continue;
    const double a = o.unit.dot(me.unit) / me.unit.squaredNorm();  // o's units into me's
    readings.push_back({sources[n], 0.0, a * a * o.reading_variance, a * a * o.jitter, 0.0});
  }
  return FusedEstimate::combined_variance(readings);
}

}  // namespace slp
