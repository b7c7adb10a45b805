#pragma once
// The Kalman weighting of one (state, sensor) pair (model.md §8) and the estimation of its noises
// after each cycle (model.md §9.1–9.4). Per component, six-vectors, allocation-free.

#include <numbers>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "runtime/vector6.hpp"

namespace slp {

// model.md intro: B = ln 2 / 10 and λ = e^-B, so a sample ten cycles old weighs half the newest.
inline constexpr double forgetting_rate = std::numbers::ln2 / 10.0;  // B
inline constexpr double forgetting_factor = 0.93303299153680741;     // λ = e^-B = 2^-0.1

// simulation.md, "Modes of weighting".
enum class Weighting {
  adaptive,  // the full model (§8, §9)
  thesis,    // the published equations taken literally: the same filter as adaptive here
  unity,     // K = 1 always; u and v are not estimated
  oracle,    // u and v are the true variances, given at each begin_cycle; not estimated
};

std::string_view to_string(Weighting weighting);
std::optional<Weighting> parse_weighting(std::string_view text);  // "adaptive", "thesis", ...

// How u and v are re-estimated after a cycle (adaptive and thesis weighting; docs/model.md).
enum class Estimator {
  published,  // model.md §9 as published: M̂ = D₁, residuals of the moves
  filter,     // the state filter (state_filter.hpp): not this pair's; adaptive and oracle only
};

std::string_view to_string(Estimator estimator);
std::optional<Estimator> parse_estimator(std::string_view text);  // "published", "filter"

// Everything a pair has learned (model.md §13: what persists).
struct KalmanPairState {
  Vector6 covariance;         // P⁺ (mm², deg²)
  Vector6 system_noise;       // u (mm², deg²)
  Vector6 measurement_noise;  // v (mm², deg²)
  Vector6 mean_system_error;  // r̂ (mm, degrees)
  double sample_weight = 1;   // Y: the prior counts as one sample
  double mean_weight = 1;     // Y'
};

// What the estimation of one cycle found (model.md §9).
struct CycleEstimate {
  int moves = 0;                     // W
  Vector6 system_error;              // M̂: D₁ (zero when W = 0)
  Vector6 measurement_noise_sample;  // v_s, where computed (else zero)
  Vector6 estimated;                 // 1 where v and u were re-estimated from the moves, else 0
};

class KalmanPair {
 public:
  // model.md §8, a new pair: P⁺ = u. `measurement_noise` is v: the sensor noise in the world frame
  // plus, for a dynamic sensor, the actuator noise (noise.hpp, initial_measurement_noise).
  KalmanPair(const Vector6& system_noise, const Vector6& measurement_noise,
             Weighting weighting = Weighting::adaptive, Estimator estimator = Estimator::published);
  // A pair resumed from a learned model.
  KalmanPair(const KalmanPairState& learned, Weighting weighting, Estimator estimator = Estimator::published);

  // model.md §8 at the start of a cycle: P⁻ = P⁺ + u; K = P⁻H / (HP⁻H + v), 0 where H = 0, 1 where
  // P⁻ > 0 and v = 0 (and 0 where P⁻ = v = 0: nothing is uncertain). `H` is the measurement
  // matrix (world_correction.hpp). Returns K, for every iteration of the cycle. Oracle mode needs
  // the other overload (std::logic_error otherwise).
  const Vector6& begin_cycle(const Vector6& H);
  // The same, with the true u and v known to the simulator: used in oracle mode (where they
  // replace the pair's u and v before the gain is computed), ignored in the other modes.
  const Vector6& begin_cycle(const Vector6& H, const Vector6& true_system_noise,
                             const Vector6& true_measurement_noise);

  // The end of the cycle: §8 P⁺ = (1 − KH) P⁻, then the noises from the moves D₁ … D_W of the
  // feedback phase (empty: no moves), as model.md §9 publishes them: M̂ = D₁, v from the residuals
  // of the moves. Re-estimates u and v in adaptive and thesis modes; r̂ and Y' are kept in every
  // mode (long-term feedback uses r̂).
  // `estimate_noise` false: §8's P⁺ alone, the noises and r̂ kept (a feed-forward's one reading and
  // one move are no evidence of the noises: the published experiment keeps them, §7.5).
  CycleEstimate end_cycle(std::span<const Vector6> moves, bool estimate_noise = true);

  // A pair whose servo is weighted by the state filter (state_filter.hpp) holds the world view of
  // its channels here instead, for the records, the summary, the speed of §3 and the learned model.
  // `P` is what the speed and the learned model use, `reported_P` what the records and the report
  // show (StateFilter::reported_level_variance).
  void show(const Vector6& H, const Vector6& K, const Vector6& P, const Vector6& u, const Vector6& v,
            const Vector6& reported_P) {
    H_ = H, gain_ = K, state_.covariance = P, prior_covariance_ = P;
    state_.system_noise = u, state_.measurement_noise = v;
    reported_covariance_ = reported_P, shown_ = true;
  }

  // Between the two calls, K and H of the cycle; after end_cycle, those of the last cycle.
  const Vector6& gain() const { return gain_; }
  const Vector6& measurement_matrix() const { return H_; }
  const Vector6& covariance() const { return state_.covariance; }        // P⁺
  const Vector6& prior_covariance() const { return prior_covariance_; }  // P⁻ of the cycle
  // The P of the records, the report and the summary: P⁺, or the state filter's shown one.
  const Vector6& reported_covariance() const { return shown_ ? reported_covariance_ : state_.covariance; }
  const Vector6& system_noise() const { return state_.system_noise; }            // u
  const Vector6& measurement_noise() const { return state_.measurement_noise; }  // v
  const Vector6& mean_system_error() const { return state_.mean_system_error; }  // r̂
  double sample_weight() const { return state_.sample_weight; }                  // Y
  double mean_weight() const { return state_.mean_weight; }                      // Y'
  const KalmanPairState& learned() const { return state_; }
  Weighting weighting() const { return weighting_; }
  Estimator estimator() const { return estimator_; }
  bool in_cycle() const { return in_cycle_; }

 private:
  void compute_gain(const Vector6& H);
  void estimate_published(std::span<const Vector6> moves, CycleEstimate& estimate);

  KalmanPairState state_;
  Weighting weighting_;
  Estimator estimator_;
  Vector6 prior_covariance_;
  Vector6 gain_ = Vector6::Ones();  // a state reached without sensing keeps K = 1
  Vector6 H_ = Vector6::Zero();
  bool in_cycle_ = false;
  Vector6 reported_covariance_ = Vector6::Zero();
  bool shown_ = false;  // by the state filter (show)
};

// The gain of the first cycle of a new pair (P⁻ = 2u) in every measured component.
Vector6 initial_gain(const Vector6& system_noise, const Vector6& measurement_noise, const Vector6& H);

// model.md §8, the check: the components measured by H (as indices 0..5, x y z o a t) in which a
// new pair's first gain is below `threshold` (0.01): the pair would ignore the sensor there.
std::vector<int> ignored_components(const Vector6& system_noise, const Vector6& measurement_noise,
                                    const Vector6& H, double threshold = 0.01);

}  // namespace slp
