#include "runtime/kalman_pair.hpp"

#include <algorithm>
#include <array>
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
    case Estimator::history:
      return "history";
    case Estimator::published:
      return "published";
    case Estimator::filter:
      return "filter";
  }
  return "published";
}

std::optional<Estimator> parse_estimator(std::string_view text) {
  for (const Estimator e : {Estimator::history, Estimator::published, Estimator::filter}) {
    if (to_string(e) == text) return e;
  }
  return std::nullopt;
}

KalmanPair::KalmanPair(const Vector6& system_noise, const Vector6& measurement_noise, Weighting weighting,
                       Estimator estimator)
    : state_{system_noise,
             system_noise,
             measurement_noise,
             Vector6::Zero(),
             1.0,
             1.0,
             HistoryStatistics::prior(system_noise, measurement_noise)},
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

CycleEstimate KalmanPair::end_cycle(std::span<const Vector6> moves, std::span<const Vector6> readings) {
  if (!in_cycle_) throw std::logic_error("KalmanPair::end_cycle without begin_cycle");
  in_cycle_ = false;
  // §8: P⁺ = (1 − KH) P⁻.
  state_.covariance = (Vector6::Ones() - gain_.cwiseProduct(H_)).cwiseProduct(prior_covariance_);

  CycleEstimate estimate;
  estimate.moves = static_cast<int>(moves.size());
  estimate.system_error.setZero();
  estimate.measurement_noise_sample.setZero();
  estimate.estimated.setZero();
  if (estimator_ == Estimator::history) {
    estimate_history(moves, readings, estimate);
  } else {
    estimate_published(moves, estimate);
  }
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

HistoryStatistics HistoryStatistics::prior(const Vector6& system_noise, const Vector6& measurement_noise) {
  HistoryStatistics h;
  h.cycles[0].setOnes();
  h.squares[0] = 2.0 * system_noise + measurement_noise;  // one reading: variance X + v
  h.within = measurement_noise;                           // one degree of freedom of variance v
  h.readings = 2.0 * Vector6::Ones();
  h.start_variance = 2.0 * system_noise;
  return h;
}

namespace {

// EM for the one-way random-effects model of the readings (docs/model.md, "The history
// estimator"): a cycle's N readings are x + noise, x of variance X about r̂, the noise of variance v.
// `X` and `v` come in as the starting point and go out as the new estimates of one component.
void history_em(const HistoryStatistics& h, int i, double& X, double& v) {
  const double total_readings = h.readings[i];
  double cycles = 0.0;
  for (int g = 0; g < history_groups; ++g) cycles += h.cycles[g][i];
  if (cycles <= 0.0 || total_readings <= 0.0) return;
  constexpr double floor = 1e-12;  // keeps a noise-free component's variances positive
  X = std::max(X, floor);
  v = std::max(v, floor);
  for (int iteration = 0; iteration < 20; ++iteration) {
    double X_sum = 0.0;
    double v_sum = h.within[i];
    for (int g = 0; g < history_groups; ++g) {
      const double c = h.cycles[g][i];
      if (c <= 0.0) continue;
      // The group's 1/N: exact, or the weighted mean over the last group's cycles.
      const double inverse_n = g + 1 < history_groups ? 1.0 / (g + 1) : h.inverse_readings[i] / c;
      const double noise_of_mean = v * inverse_n;  // v / N
      const double total = X + noise_of_mean;
      const double shrink = X / total;                     // E[x | ȳ] = shrink (ȳ − r̂)
      const double posterior = X * noise_of_mean / total;  // Var[x | ȳ]
      X_sum += shrink * shrink * h.squares[g][i] + c * posterior;
      // E[Σⱼ (yⱼ − x)²] = within + N ((ȳ − E[x])² + Var[x]), with N = 1/inverse_n.
      const double rest = noise_of_mean / total;
      v_sum += (rest * rest * h.squares[g][i] + c * posterior) / inverse_n;
    }
    const double X_next = std::max(X_sum / cycles, floor);
    const double v_next = std::max(v_sum / total_readings, floor);
    const bool settled = std::abs(X_next - X) <= 1e-9 * X && std::abs(v_next - v) <= 1e-9 * v;
    X = X_next;
    v = v_next;
    if (settled) break;
  }
}

}  // namespace

void KalmanPair::estimate_history(std::span<const Vector6> moves, std::span<const Vector6> readings,
                                  CycleEstimate& estimate) {
  const Vector6& K = gain_;
  const bool estimate_noise = weighting_ == Weighting::adaptive || weighting_ == Weighting::thesis;
  const double lambda = forgetting_factor;

  // The readings, each an estimate of the error at the start of the cycle: yⱼ = cⱼ + D₁ + … + Dⱼ₋₁.
  // Without them (a caller that only has the moves), cⱼ = Dⱼ / K for the readings that moved.
  std::array<double, 6> mean{}, sum_squares{};
  int N = static_cast<int>(readings.size());
  if (N == 0) N = static_cast<int>(moves.size());
  if (N == 0) return;  // nothing was read: nothing to learn
  for (int i = 0; i < 6; ++i) {
    if (H_[i] == 0.0) continue;
    auto y = [&](int j) {
      if (!readings.empty()) return readings[static_cast<std::size_t>(j)][i];
      double before = 0.0;
      for (int m = 0; m < j; ++m) before += moves[static_cast<std::size_t>(m)][i];
      return (K[i] != 0.0 ? moves[static_cast<std::size_t>(j)][i] / K[i] : 0.0) + before;
    };
    // Welford's running mean and sum of squared deviations.
    for (int j = 0; j < N; ++j) {
      const double value = y(j);
      const double delta = value - mean[static_cast<std::size_t>(i)];
      mean[static_cast<std::size_t>(i)] += delta / (j + 1);
      sum_squares[static_cast<std::size_t>(i)] += delta * (value - mean[static_cast<std::size_t>(i)]);
    }
  }

  Vector6& v = state_.measurement_noise;
  Vector6& u = state_.system_noise;
  Vector6& r = state_.mean_system_error;
  HistoryStatistics& h = state_.history;
  const int group = std::min(N, history_groups) - 1;
  const double Yp_prev = state_.mean_weight;
  const double Yp = lambda * Yp_prev + 1.0;
  for (int i = 0; i < 6; ++i) {
    if (H_[i] == 0.0) continue;  // components the sensor does not measure learn nothing
    const double y_mean = mean[static_cast<std::size_t>(i)];
    estimate.system_error[i] = y_mean;
    const double innovation = y_mean - r[i];  // against the mean known before this cycle
    r[i] = (lambda * Yp_prev * r[i] + y_mean) / Yp;
    if (!estimate_noise) continue;
    for (int g = 0; g < history_groups; ++g) h.cycles[g][i] *= lambda, h.squares[g][i] *= lambda;
    h.inverse_readings[i] *= lambda;
    h.within[i] *= lambda;
    h.readings[i] *= lambda;
    h.cycles[group][i] += 1.0;
    h.squares[group][i] += innovation * innovation;
    if (group + 1 == history_groups) h.inverse_readings[i] += 1.0 / N;
    h.within[i] += sum_squares[static_cast<std::size_t>(i)];
    h.readings[i] += N;
    if (N > 1) estimate.measurement_noise_sample[i] = sum_squares[static_cast<std::size_t>(i)] / (N - 1);

    double X = h.start_variance[i];
    history_em(h, i, X, v[i]);
    h.start_variance[i] = X;
    // §8's model: the location varies from cycle to cycle by u, which is what X measures (the scatter
    // of the start errors about r̂); P⁻ = P⁺ + u adds the filter's own uncertainty.
    u[i] = X;
    estimate.estimated[i] = 1.0;
  }
  state_.mean_weight = Yp;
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
