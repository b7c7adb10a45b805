#include "runtime/kalman_pair.hpp"

#include <stdexcept>

namespace slp {
namespace {

// model.md §8: K = P⁻H / (HP⁻H + v), per component.
double component_gain(double prior_covariance, double measurement_noise, double H) {
  if (H == 0.0) return 0.0;
  const double denominator = H * prior_covariance * H + measurement_noise;
  if (denominator <= 0.0) return 0.0;  // P⁻ = v = 0
  return prior_covariance * H / denominator;
}

}  // namespace

std::string_view to_string(Weighting weighting) {
  switch (weighting) {
    case Weighting::adaptive:
      return "adaptive";
    case Weighting::thesis:
      return "thesis";
    case Weighting::unity:
      return "unity";
    case Weighting::oracle:
      return "oracle";
  }
  return "adaptive";
}

std::optional<Weighting> parse_weighting(std::string_view text) {
  for (const Weighting w : {Weighting::adaptive, Weighting::thesis, Weighting::unity, Weighting::oracle}) {
    if (to_string(w) == text) return w;
  }
  return std::nullopt;
}

std::string_view to_string(Estimator estimator) {
  switch (estimator) {
    case Estimator::published:
      return "published";
    case Estimator::filter:
      return "filter";
  }
  return "published";
}

std::optional<Estimator> parse_estimator(std::string_view text) {
  for (const Estimator e : {Estimator::published, Estimator::filter}) {
    if (to_string(e) == text) return e;
  }
  return std::nullopt;
}

KalmanPair::KalmanPair(const Vector6& system_noise, const Vector6& measurement_noise, Weighting weighting,
                       Estimator estimator)
    : state_{system_noise, system_noise, measurement_noise, Vector6::Zero(), 1.0, 1.0},
      weighting_(weighting),
      estimator_(estimator),
      prior_covariance_(system_noise) {}

KalmanPair::KalmanPair(const KalmanPairState& learned, Weighting weighting, Estimator estimator)
    : state_(learned), weighting_(weighting), estimator_(estimator), prior_covariance_(learned.covariance) {}

void KalmanPair::compute_gain(const Vector6& H) {
  H_ = H;
  prior_covariance_ = state_.covariance + state_.system_noise;  // P⁻ = P⁺ + u
  for (int i = 0; i < 6; ++i) {
    gain_[i] = weighting_ == Weighting::unity
                   ? 1.0
                   : component_gain(prior_covariance_[i], state_.measurement_noise[i], H[i]);
  }
  in_cycle_ = true;
}

const Vector6& KalmanPair::begin_cycle(const Vector6& H) {
  if (weighting_ == Weighting::oracle) {
    throw std::logic_error("KalmanPair::begin_cycle: oracle weighting needs the true noises");
  }
  compute_gain(H);
  return gain_;
}

const Vector6& KalmanPair::begin_cycle(const Vector6& H, const Vector6& true_system_noise,
                                       const Vector6& true_measurement_noise) {
  if (weighting_ == Weighting::oracle) {
    state_.system_noise = true_system_noise;
    state_.measurement_noise = true_measurement_noise;
  }
  compute_gain(H);
  return gain_;
}

CycleEstimate KalmanPair::end_cycle(std::span<const Vector6> moves, bool estimate_noise) {
  if (!in_cycle_) throw std::logic_error("KalmanPair::end_cycle without begin_cycle");
  in_cycle_ = false;
  // §8: P⁺ = (1 − KH) P⁻.
  state_.covariance = (Vector6::Ones() - gain_.cwiseProduct(H_)).cwiseProduct(prior_covariance_);

  CycleEstimate estimate;
  estimate.moves = static_cast<int>(moves.size());
  estimate.system_error.setZero();
  estimate.measurement_noise_sample.setZero();
  estimate.estimated.setZero();
  if (estimate_noise) estimate_published(moves, estimate);
  return estimate;
}

void KalmanPair::estimate_published(std::span<const Vector6> moves, CycleEstimate& estimate) {
  const Vector6& K = gain_;
  const bool estimate_noise = weighting_ == Weighting::adaptive || weighting_ == Weighting::thesis;
  const double lambda = forgetting_factor;

  if (moves.empty()) {
    // §9, no moves: the usual update is suspended; v falls faster than u, so K tends to 1.
    if (estimate_noise) {
      for (int i = 0; i < 6; ++i) {
        if (H_[i] == 0.0) continue;  // nothing was measured there
        state_.system_noise[i] *= 0.95;
        state_.measurement_noise[i] *= 0.9;
      }
    }
    return;
  }

  const double W = static_cast<double>(moves.size());
  const Vector6& M = moves[0];  // §9.1: M̂ = D₁
  estimate.system_error = M;

  // §9.2–9.3: D'ⱼ = Dⱼ − K (1 − K)^(j−1) M̂;  v_s = (1/W) Σ D'ⱼ² / (K² + K⁴) where K > 0.
  Vector6 sum_squares = Vector6::Zero();
  Vector6 decay = Vector6::Ones();  // (1 − K)^(j−1)
  for (const Vector6& D : moves) {
    const Vector6 residual = D - K.cwiseProduct(decay).cwiseProduct(M);
    sum_squares += residual.cwiseProduct(residual);
    decay = decay.cwiseProduct(Vector6::Ones() - K);
  }
  Vector6& v = state_.measurement_noise;
  Vector6& u = state_.system_noise;
  Vector6& r = state_.mean_system_error;

  // §9.4: weighted running averages; the prior counts as one sample.
  const double Y_prev = state_.sample_weight;
  const double Yp_prev = state_.mean_weight;
  const double Y = lambda * Y_prev + W;
  const double Yp = lambda * Yp_prev + 1.0;
  for (int i = 0; i < 6; ++i) {
    if (H_[i] == 0.0) continue;  // components the sensor does not measure learn nothing
    r[i] = (lambda * Yp_prev * r[i] + M[i]) / Yp;
    if (!estimate_noise) continue;
    const double deviation = M[i] - r[i];
    u[i] = (lambda * Yp_prev * u[i] + deviation * deviation) / Yp;
    if (K[i] > 0.0) {
      const double K2 = K[i] * K[i];
      const double sample = sum_squares[i] / W / (K2 + K2 * K2);
      estimate.measurement_noise_sample[i] = sample;
      v[i] = (lambda * Y_prev * v[i] + W * sample) / Y;
      estimate.estimated[i] = 1.0;
    }
  }
  state_.mean_weight = Yp;
  if (estimate_noise) state_.sample_weight = Y;
}

Vector6 initial_gain(const Vector6& system_noise, const Vector6& measurement_noise, const Vector6& H) {
  Vector6 K;
  for (int i = 0; i < 6; ++i) K[i] = component_gain(2.0 * system_noise[i], measurement_noise[i], H[i]);
  return K;
}

std::vector<int> ignored_components(const Vector6& system_noise, const Vector6& measurement_noise,
                                    const Vector6& H, double threshold) {
  const Vector6 K = initial_gain(system_noise, measurement_noise, H);
  std::vector<int> ignored;
  for (int i = 0; i < 6; ++i) {
    if (H[i] != 0.0 && K[i] < threshold) ignored.push_back(i);
  }
  return ignored;
}

}  // namespace slp
