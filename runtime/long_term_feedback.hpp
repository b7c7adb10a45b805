#pragma once
// Long-term feedback: what the servo found at a state, fed back into the state's estimate between
// cycles (model.md §10). The `default` mode's design and its reasoning: docs/model.md.

#include <optional>
#include <string_view>

#include "runtime/correction.hpp"
#include "runtime/pose.hpp"
#include "runtime/vector6.hpp"

namespace slp {

enum class FeedbackMode {
  default_mode,  // "default": level and trend, per component (docs/model.md)
  thesis,        // X(next) = X(start of this cycle) + r̂, as published: it rings
  off,           // the estimate is left alone
};

std::string_view to_string(FeedbackMode mode);  // "default", "thesis", "off"
std::optional<FeedbackMode> parse_feedback_mode(std::string_view text);

// The default mode's half-life: the level and trend forget a found location in 20 cycles.
inline constexpr double feedback_half_life_cycles = 20.0;

// The gains the default mode applies to the error the servo found in its n-th cycle (n >= 1).
struct FeedbackGains {
  double level = 0.0;  // share of the found error moved into the estimate
  double trend = 0.0;  // share of it added to the per-cycle drift
};
FeedbackGains default_feedback_gains(int cycle);

// What a state's feedback has learned (model.md §13: persists with the learned model).
struct LongTermFeedbackState {
  int cycles = 0;                   // servo cycles fed back so far
  Vector6 trend = Vector6::Zero();  // estimated drift per cycle (mm, degrees), world frame
};

// One per state (the working copy of an indexed state shares its state's). Allocation-free.
class LongTermFeedback {
 public:
  explicit LongTermFeedback(FeedbackMode mode = FeedbackMode::default_mode) : mode_(mode) {}
  LongTermFeedback(FeedbackMode mode, const LongTermFeedbackState& learned)
      : mode_(mode), learned_(learned) {}

  // After a servo cycle at the state: X_start is the state's estimate at the start of the cycle,
  // X_found where the servo found it (X_start plus the moves of the feedback phase), r_hat the
  // pair's r̂ after KalmanPair::end_cycle (used by `thesis` only). Returns the estimate for the
  // next cycle.
  Pose next_estimate(const Pose& X_start, const Pose& X_found, const Vector6& r_hat);

  FeedbackMode mode() const { return mode_; }
  const LongTermFeedbackState& learned() const { return learned_; }

 private:
  FeedbackMode mode_;
  LongTermFeedbackState learned_;
};

}  // namespace slp
