#pragma once
// The stop rule of the default weighting (docs/model.md, "Stopping by confidence"): a condition is
// met in a component when the filter's posterior of the remaining error there, normal with mean m
// and standard deviation s, puts it within the state's tolerance A with probability at least C:
//   P(|e| ≤ A) = Φ((A − m)/s) − Φ((−A − m)/s) ≥ C.
// Pure functions of numbers; the servo (servo.cpp) and the check's lints use them.

#include <cstddef>
#include <span>

#include <Eigen/Geometry>

#include "runtime/vector6.hpp"

namespace slp {

inline constexpr double default_confidence = 0.95;
// A confidence in percent that a servo can be asked (`--confidence`, `WITH c % CONFIDENCE`): more
// than 0 and less than 100, since no servo can be certain; NaN is not one.
constexpr bool askable_confidence_percent(double percent) { return percent > 0.0 && percent < 100.0; }

// P(|e| ≤ tolerance) for e ~ N(mean, sd²); for sd = 0 whether |mean| ≤ tolerance (1 or 0).
double within_probability(double mean, double sd, double tolerance);

// z with P(|N(0, 1)| ≤ z) = confidence (1.959964 for 0.95), for 0 < confidence < 1.
double two_sided_quantile(double confidence);

// The tolerance along a channel whose unit world correction is `unit`: the largest |e| for which
// e · unit stays within `tolerance` in every component `touched` selects (min A_i / |unit_i|);
// 0 when a touched component has no tolerance, infinite when nothing is touched.
double channel_tolerance(const Vector6& unit, const Vector6& touched, const Vector6& tolerance);

// The yardstick of a sequential rule: the readings a fixed sample needs so that its mean is within
// `tolerance` with probability `confidence`, n = (z σ / A)², σ² = `reading_variance` (0 when no
// reading is noisy; infinite when the tolerance is 0 and the readings are noisy).
double fixed_sample_readings(double reading_variance, double tolerance, double confidence);

class Actuator;
class Sensor;

// What the stop by confidence asks of one condition before any cycle, from the definitions (slp
// check's lint): along the channel of `attribute` of `sensor` used with `actuator` at a state of
// tolerance `state_tolerance` (the frames taken at the state's pose: X_world_sensor, and the point
// p_world a turning correction's swing is measured from), its tolerance, the variance of one
// reading (the sensor's noise along the attribute, the actuator's for a sensor it carries, the
// rounding of a ranged reading to whole units) and the variance a landing of the actuator adds.
struct ConditionPromise {
  double tolerance = 0.0;         // channel_tolerance
  double reading_variance = 0.0;  // v (move units squared)
  double landing_variance = 0.0;  // the actuator's repeatability and resolution along the channel
  // For fusion (fusion.hpp): the channel's unit world correction, whether it translates, and the
  // share of reading_variance that is the carrying actuator's jitter (0: a static sensor).
  Vector6 unit = Vector6::Zero();
  bool translating = true;
  double jitter = 0.0;
};

// The reading variance one iteration of the conditions `promises` fused along the channel of
// `self` has (FusedEstimate::combined_variance), counting those parallel to it; `sources` names
// each one's sensor (one sensor's attributes: covariance intersection). Its own reading_variance
// when no other is parallel.
double fused_reading_variance(std::span<const ConditionPromise> promises, std::span<const int> sources,
                              std::size_t self);
ConditionPromise condition_promise(const Sensor& sensor, std::size_t attribute, const Actuator& actuator,
                                   const Eigen::Isometry3d& X_world_sensor, const Eigen::Vector3d& p_world,
                                   const Vector6& state_tolerance);

}  // namespace slp
