#include "runtime/noise_likelihood.hpp"

#include <algorithm>
#include <cmath>

namespace slp {
namespace {

constexpr double variance_floor = 1e-12;  // keeps a noise-free channel's variances positive
constexpr int prior_held_cycles = 10;     // the prior counts until this many cycles are held

}  // namespace

NoiseLikelihood::NoiseLikelihood(const ChannelNoise& prior, int window, double prior_cycles)
    : prior_(prior),
      estimate_(prior),
      prior_cycles_(prior_cycles),
      ring_(static_cast<std::size_t>(std::max(window, 1))) {}

void NoiseLikelihood::add(const CycleSummary& cycle) {
  ring_[static_cast<std::size_t>(next_)] = cycle;
  next_ = (next_ + 1) % static_cast<int>(ring_.size());
  held_ = std::min(held_ + 1, static_cast<int>(ring_.size()));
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
  // The cycle numbers centred, so that the line's two parameters are nearly uncorrelated.
  double t_mean = 0.0;
  for (int i = 0; i < held_; ++i) t_mean += held(i).cycle;
  t_mean /= held_;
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
      const double w_mean = U * N * r / (v + N * U);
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
    for (int i = 0; i < held_; ++i) {
      const CycleSummary& c = held(i);
      const double N = c.readings;
      const double r = c.location - level_ - drift_ * (c.cycle - t_mean);
      const double w_variance = U * v / (v + N * U);
      const double w_mean = U * N * r / (v + N * U);
      U_sum += w_mean * w_mean + w_variance;
      const double rest = r - w_mean;
      v_sum += c.within + N * (rest * rest + w_variance);
      readings += N;
    }
    const double U_next = std::max(U_sum / (held_ + prior), variance_floor);
    const double v_next = std::max(v_sum / readings, variance_floor);
    const bool settled = std::abs(U_next - U) <= 1e-10 * U && std::abs(v_next - v) <= 1e-10 * v;
    U = U_next;
    v = v_next;
    if (settled) break;
  }
  estimate_ = {U, v};
  return estimate_;
}

}  // namespace slp
