#include "runtime/long_term_feedback.hpp"

#include <algorithm>
#include <cmath>

namespace slp {
namespace {

// θ = 2^(-1/20): the fading-memory weight per cycle for a half-life of 20 cycles.
constexpr double theta = 0.9659363289248456;

}  // namespace

std::string_view to_string(FeedbackMode mode) {
  switch (mode) {
    case FeedbackMode::default_mode:
      return "default";
    case FeedbackMode::thesis:
      return "thesis";
    case FeedbackMode::off:
      return "off";
  }
  return "default";
}

std::optional<FeedbackMode> parse_feedback_mode(std::string_view text) {
  for (const FeedbackMode m : {FeedbackMode::default_mode, FeedbackMode::thesis, FeedbackMode::off}) {
    if (to_string(m) == text) return m;
  }
  return std::nullopt;
}

FeedbackGains default_feedback_gains(int cycle) {
  // An α-β (level and trend) filter on the found errors. It starts as the least-squares fit of a
  // straight line to all the locations found so far (expanding memory: gains 2(2n−1)/(n(n+1)) and
  // 6/(n(n+1))), so a constant offset is absorbed at once and a drift is learned from the first
  // few cycles, and settles on the critically damped fading-memory gains 1 − θ² and (1 − θ)², so
  // that noise is averaged over about 1/(1 − θ) cycles and old findings are forgotten.
  // The trend starts one cycle later than the level (a single difference of two found locations
  // is mostly noise). docs/model.md, "Long-term feedback".
  const double n = cycle;
  FeedbackGains gains;
  gains.level = cycle <= 2 ? 1.0 : std::max(2.0 * (2.0 * n - 1.0) / (n * (n + 1.0)), 1.0 - theta * theta);
  const double m = n - 1.0;
  gains.trend = m < 2.0 ? 0.0 : std::max(6.0 / (m * (m + 1.0)), (1.0 - theta) * (1.0 - theta));
  return gains;
}

Pose LongTermFeedback::next_estimate(const Pose& X_start, const Pose& X_found, const Vector6& r_hat) {
  switch (mode_) {
    case FeedbackMode::off:
      return X_start;
    case FeedbackMode::thesis:
      return X_start + Correction(r_hat);  // model.md §10, as published
    case FeedbackMode::default_mode:
      break;
  }
  learned_.cycles += 1;
  const FeedbackGains gains = default_feedback_gains(learned_.cycles);
  const Vector6 found_error = difference(X_found, X_start).vector();
  learned_.trend += gains.trend * found_error;
  return X_start + Correction(gains.level * found_error + learned_.trend);
}

}  // namespace slp
