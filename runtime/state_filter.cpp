#include "runtime/state_filter.hpp"

#include <algorithm>

namespace slp {
namespace {

// K = S / (S + v); 1 for a noise-free reading of an uncertain start, 0 when nothing is uncertain.
double scalar_gain(double S, double v) {
  const double total = S + v;
  return total > 0.0 ? S / total : 0.0;
}

}  // namespace

StateFilter::StateFilter(int channels, StateFilterSettings settings)
    : settings_(settings), channels_(static_cast<std::size_t>(std::max(channels, 0))) {}

void StateFilter::start_channel(int channel, const ChannelNoise& prior, double initial_level_variance,
                                double drift_variance) {
  Channel& c = channels_[index(channel)];
  c.state = ChannelState{};
  c.state.started = true;
  c.state.noise = prior;
  const double drift = drift_variance >= 0.0 ? drift_variance : settings_.drift_prior * prior.part_scatter;
  c.state.covariance << initial_level_variance, 0.0, 0.0, drift;
  c.likelihood = NoiseLikelihood(prior);
}

double StateFilter::start_variance(int channel) const {
  const Channel& c = channels_[index(channel)];
  return c.state.covariance(0, 0) + c.state.noise.part_scatter;
}

double StateFilter::begin_cycle(int channel, const ChannelNoise* truth) {
  Channel& c = channels_[index(channel)];
  if (truth) c.state.noise = *truth;
  c.readings = 0;
  c.posterior_mean = 0.0;
  c.posterior_variance = start_variance(channel);  // P_m + U
  c.mean = c.squares = 0.0;
  c.first_gain = scalar_gain(c.posterior_variance, c.state.noise.reading);
  return c.first_gain;
}

double StateFilter::next_gain(int channel) const {
  const Channel& c = channels_[index(channel)];
  return scalar_gain(c.posterior_variance, c.state.noise.reading);
}

double StateFilter::read(int channel, double correction, double moved) {
  Channel& c = channels_[index(channel)];
  const double y = correction + moved;  // the start error this reading saw
  const double K = scalar_gain(c.posterior_variance, c.state.noise.reading);
  c.posterior_mean += K * (y - c.posterior_mean);
  c.posterior_variance *= 1.0 - K;
  c.readings += 1;
  const double delta = y - c.mean;
  c.mean += delta / c.readings;
  c.squares += delta * (y - c.mean);
  return K;
}

double StateFilter::end_cycle(int channel) {
  Channel& c = channels_[index(channel)];
  if (c.readings == 0) return 0.0;  // nothing was read: nothing changes, P stays bounded
  ChannelState& s = c.state;
  const double U = s.noise.part_scatter;
  const double v = s.noise.reading;
  s.cycles += 1;
  // The cycle for the noise estimates, in the fixed coordinates of the channel.
  c.likelihood.add({c.readings, s.origin + c.mean, c.squares, static_cast<double>(s.cycles)});

  double moved = 0.0;
  if (settings_.learn_level) {
    // The level and drift from the cycle's mean reading: innovation ȳ (the estimate is the
    // prediction), innovation variance P_m + U + v/N.
    const double innovation_variance = s.covariance(0, 0) + U + v / c.readings;
    if (innovation_variance > 0.0) {
      const Eigen::Vector2d gain = s.covariance.col(0) / innovation_variance;
      const Eigen::Vector2d step = gain * c.mean;
      s.covariance -= gain * s.covariance.row(0);
      s.drift += step[1];
      moved = step[0] + s.drift;  // to the next cycle's prediction m⁺ + b⁺
    }
    // Predict: the level moves by the drift.
    Eigen::Matrix2d F;
    F << 1.0, 1.0, 0.0, 1.0;
    s.covariance = F * s.covariance * F.transpose();
  }
  s.origin += moved;
  if (settings_.estimate_noise) s.noise = c.likelihood.update();
  return moved;
}

}  // namespace slp
