#include "runtime/noise_likelihood.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace slp {
namespace {

constexpr double variance_floor = 1e-12;  // keeps a noise-free channel's variances positive
constexpr int prior_held_cycles =
    3;  // the prior counts until this many cycles are held (10: +17 % start-up variance in study 1)

// A drift is taken up only when the fitted one is more than three of its standard deviations from
// 0 (b̂² / Var b̂ > 9: the likelihood-ratio test of "no drift" at the 0.3 % level). Without the
// test the one-sample estimate max(b̂² − Var b̂, 0) is positive a third of the time under no drift,
// and the extrapolated line then costs the constant-noise study 70 % more final-error variance
// than the oracle after cycle 10 (docs/model.md, "The state filter").
constexpr double drift_test = 9.0;
// The same test for the level's offset from the taught value: without it a level learned from pure
// noise is worse than keeping the taught value (`--feedback off`) in every cycle.
constexpr double offset_test = 9.0;
// A rise of the reading noise (add): the likelihood-ratio statistic's threshold (χ²₁ above 25 has
// probability 6e-7; eight windows a cycle, one false change in about 200,000 cycles) and how many
// of the latest cycles are tested.
constexpr double change_threshold = 25.0;
constexpr int change_window = 8;

}  // namespace

NoiseLikelihood::NoiseLikelihood(const ChannelNoise& prior, int window, double prior_cycles)
    : prior_(prior),
      estimate_(prior),
      prior_cycles_(prior_cycles),
      ring_(static_cast<std::size_t>(std::max(window, 1))) {}

void NoiseLikelihood::add(const CycleSummary& cycle, bool detect) {
  ring_[static_cast<std::size_t>(next_)] = cycle;
  next_ = (next_ + 1) % static_cast<int>(ring_.size());
  held_ = std::min(held_ + 1, static_cast<int>(ring_.size()));
  if (!detect || held_ <= prior_held_cycles) return;  // while the prior counts, v is not yet the data's
  // The reading noise below which a rise does not matter to the gain: a thousandth of U.
  const double current = std::max({estimate_.reading, 1e-3 * estimate_.part_scatter, 1e-9});
  double squares = 0.0, freedom = 0.0, best = change_threshold, from = 0.0, found = 0.0;
  for (int back = 1; back <= std::min(change_window, held_ - 1); ++back) {
    const CycleSummary& c = held(held_ - back);
    if (c.cycle < change_) break;  // not before the last change
    squares += c.within;
    freedom += c.readings - 1;
    if (freedom < 1.0) continue;
    const double r = squares / freedom / current;
    if (r <= 1.0) continue;  // only a rise
    const double statistic = freedom * (r - 1.0 - std::log(r));
    if (statistic > best) best = statistic, from = c.cycle, found = squares / freedom;
  }
  if (found > 0.0) {
    earlier_ = estimate_.reading;
    change_ = from;
    estimate_.reading = found;
  }
}

const CycleSummary& NoiseLikelihood::held(int i) const {
  const int size = static_cast<int>(ring_.size());
  const int oldest = held_ < size ? 0 : next_;
  return ring_[static_cast<std::size_t>((oldest + i) % size)];
}

const ChannelNoise& NoiseLikelihood::update(int iterations) {
  if (held_ == 0) return estimate_;
  double U = std::max(estimate_.part_scatter, variance_floor);
  double v = std::max(estimate_.reading, variance_floor);
  double v_earlier = std::max(earlier_, variance_floor);
  // The cycle numbers centred, so that the line's two parameters are nearly uncorrelated.
  double t_mean = 0.0;
  for (int i = 0; i < held_; ++i) t_mean += held(i).cycle;
  t_mean /= held_;
  // Start from the line the cycles give (weighted least squares, the drift diffuse from three
  // cycles): along the ridge where the level and the cycles' deviations trade off the likelihood
  // is flat, and EM started from a level far from the data (the taught value, before a constant
  // offset is found) stays there, taking the offset for part scatter.
  {
    const Prediction line = predict(t_mean, {U, v}, 1.0 / variance_floor,
                                    held_ >= 3 ? std::numeric_limits<double>::infinity() : 0.0);
    level_ = line.level;
    drift_ = line.drift;
  }
  for (int iteration = 0; iteration < iterations; ++iteration) {
    // E-step: the posterior of each cycle's deviation w_k given its mean reading, then the line
    // (m, b) by least squares on the readings less that deviation, weighted by N_k (the M-step for
    // the fixed effect); then U and v from the expected complete-data squares.
    double Sw = 0.0, St = 0.0, Sz = 0.0, Stt = 0.0, Stz = 0.0;
    for (int i = 0; i < held_; ++i) {
      const CycleSummary& c = held(i);
      const double N = c.readings;
      const double t = c.cycle - t_mean;
      const double r = c.location - level_ - drift_ * (c.cycle - t_mean);
      const double vk = c.cycle < change_ ? v_earlier : v;
      const double w_mean = U * N * r / (vk + N * U);
      const double z = c.location - w_mean;
      Sw += N, St += N * t, Sz += N * z, Stt += N * t * t, Stz += N * t * z;
    }
    const double spread = Stt - St * St / Sw;
    if (held_ >= 3 && spread > 1e-9 * Sw) {
      drift_ = (Stz - St * Sz / Sw) / spread;
    } else {
      drift_ = 0.0;
    }
    level_ = (Sz - drift_ * St) / Sw;

    // The prior steadies the first cycles only: along the ridge U + v/N = const the likelihood is
    // flat where U is small, and a prior kept for ever would pull the estimates along it.
    const double prior = held_ < prior_held_cycles ? prior_cycles_ : 0.0;
    double U_sum = prior * prior_.part_scatter;
    double v_sum = prior * prior_.reading;
    double readings = prior;
    double v_earlier_sum = 0.0, earlier_readings = 0.0;
    for (int i = 0; i < held_; ++i) {
      const CycleSummary& c = held(i);
      const double N = c.readings;
      const double r = c.location - level_ - drift_ * (c.cycle - t_mean);
      const bool earlier = c.cycle < change_;
      const double vk = earlier ? v_earlier : v;
      const double w_variance = U * vk / (vk + N * U);
      const double w_mean = U * N * r / (vk + N * U);
      U_sum += w_mean * w_mean + w_variance;
      const double rest = r - w_mean;
      const double squares = c.within + N * (rest * rest + w_variance);
      if (earlier) {
        v_earlier_sum += squares, earlier_readings += N;
      } else {
        v_sum += squares, readings += N;
      }
    }
    const double U_next = std::max(U_sum / (held_ + prior), variance_floor);
    const double v_next = readings > 0.0 ? std::max(v_sum / readings, variance_floor) : v;
    const double v_earlier_next =
        earlier_readings > 0.0 ? std::max(v_earlier_sum / earlier_readings, variance_floor) : v_earlier;
    const bool settled = std::abs(U_next - U) <= 1e-10 * U && std::abs(v_next - v) <= 1e-10 * v &&
                         std::abs(v_earlier_next - v_earlier) <= 1e-10 * v_earlier;
    U = U_next;
    v = v_next;
    v_earlier = v_earlier_next;
    if (settled) break;
  }
  estimate_ = {U, v};
  earlier_ = v_earlier;
  return estimate_;
}

namespace {

struct Sums {
  double S0 = 0.0, S1 = 0.0, S2 = 0.0, Y0 = 0.0, Y1 = 0.0;
};

}  // namespace

NoiseLikelihood::Prediction NoiseLikelihood::predict(double next, const ChannelNoise& noise,
                                                     double level_prior, double drift_prior) const {
  // Times τ = k − next, so that the level at τ = 0 is the prediction.
  const double U = std::max(noise.part_scatter, 0.0);
  const double v = std::max(noise.reading, 0.0);
  Sums sums;
  for (int i = 0; i < held_; ++i) {
    const CycleSummary& c = held(i);
    const double w = 1.0 / std::max(U + reading_noise(c, v) / c.readings, variance_floor);
    const double tau = c.cycle - next;
    sums.S0 += w, sums.S1 += w * tau, sums.S2 += w * tau * tau;
    sums.Y0 += w * c.location, sums.Y1 += w * tau * c.location;
  }
  const double level_information = level_prior > 0.0 ? 1.0 / level_prior : 1.0 / variance_floor;
  const double tau_prior = 1.0 - next;  // the level prior is at cycle 1
  Prediction p;
  if (!(drift_prior > 0.0)) {
    // No drift: the level is a constant; its information is the prior's plus the cycles'.
    const double information = sums.S0 + level_information;
    p.level = sums.Y0 / information;
    p.variance = 1.0 / information;
    return p;
  }
  const double A00 = sums.S0 + level_information;
  const double A01 = sums.S1 + level_information * tau_prior;
  const double A11 = sums.S2 + level_information * tau_prior * tau_prior +
                     (std::isinf(drift_prior) ? 0.0 : 1.0 / drift_prior);
  const double det = A00 * A11 - A01 * A01;
  if (!(det > 0.0)) {
    // Too few cycles to tell a drift (diffuse drift, one cycle): the constant level.
    return predict(next, noise, level_prior, 0.0);
  }
  p.variance = A11 / det;
  p.drift_variance = A00 / det;
  p.covariance = -A01 / det;
  p.level = p.variance * sums.Y0 + p.covariance * sums.Y1;
  p.drift = p.covariance * sums.Y0 + p.drift_variance * sums.Y1;
  return p;
}

double NoiseLikelihood::drift_prior_variance(const ChannelNoise& noise, double level_prior) const {
  if (held_ < 3) return 0.0;
  const Prediction diffuse =
      predict(held(held_ - 1).cycle + 1.0, noise, level_prior, std::numeric_limits<double>::infinity());
  const double squared = diffuse.drift * diffuse.drift;
  if (squared <= drift_test * diffuse.drift_variance) return 0.0;
  return std::max(squared - diffuse.drift_variance, 0.0);
}

double NoiseLikelihood::level_prior_variance(const ChannelNoise& noise, double drift_prior) const {
  if (held_ < 1) return 0.0;
  const double next = held(held_ - 1).cycle + 1.0;
  const Prediction fit = predict(next, noise, 1.0 / variance_floor, drift_prior);
  // The level at cycle 1, where the taught value stands.
  const double tau = 1.0 - next;
  const double level = fit.level + fit.drift * tau;
  const double variance = fit.variance + 2.0 * tau * fit.covariance + tau * tau * fit.drift_variance;
  const double squared = level * level;
  if (squared <= offset_test * variance) return 0.0;
  return std::max(squared - variance, 0.0);
}

}  // namespace slp
