#include "runtime/state_filter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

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

void StateFilter::start_channel(int channel, const ChannelNoise& prior,
                                std::optional<double> initial_level_variance,
                                std::optional<double> drift_variance) {
  Channel& c = channels_[index(channel)];
  c.state = ChannelState{};
  c.state.started = true;
  c.state.noise = prior;
  c.state.level_prior = initial_level_variance;
  c.state.drift_prior = drift_variance;
  c.state.covariance << initial_level_variance.value_or(0.0), 0.0, 0.0, drift_variance.value_or(0.0);
  c.likelihood = NoiseLikelihood(prior);
  c.reported_variance = c.state.covariance(0, 0);
}

void StateFilter::restart_level(int channel, double level_variance, std::optional<double> drift_variance,
                                double noise_cycles) {
  Channel& c = channels_[index(channel)];
  if (!c.state.started) return;
  const ChannelNoise noise = c.state.noise;
  c.state.level_prior = std::max(level_variance, 0.0);
  c.state.drift_prior = drift_variance;
  c.state.covariance << *c.state.level_prior, 0.0, 0.0, drift_variance.value_or(0.0);
  c.state.drift = 0.0;
  c.state.origin = 0.0;
  c.state.belief = 0.0;
  c.state.cycles = 0;
  c.likelihood = NoiseLikelihood(noise, 1024, noise_cycles);
  c.reported_variance = c.state.covariance(0, 0);
}

std::vector<ChannelSnapshot> StateFilter::snapshot() const {
  std::vector<ChannelSnapshot> snapshots;
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const Channel& c = channels_[i];
    if (c.state.started) snapshots.push_back({static_cast<int>(i), c.state, c.likelihood.snapshot()});
  }
  return snapshots;
}

void StateFilter::restore(const ChannelSnapshot& snapshot) {
  if (snapshot.channel < 0 || snapshot.channel >= channels()) {
    throw std::invalid_argument("a channel " + std::to_string(snapshot.channel) + " of a sensor with " +
                                std::to_string(channels()) + " attributes");
  }
  Channel& c = channels_[index(snapshot.channel)];
  c.likelihood = NoiseLikelihood::restore(snapshot.likelihood);
  c.state = snapshot.state;
  c.state.started = true;
  c.reported_variance = c.state.covariance(0, 0);
}

double StateFilter::start_variance(int channel) const {
  const Channel& c = channels_[index(channel)];
  return c.state.covariance(0, 0) + c.state.noise.part_scatter;
}

double StateFilter::begin_cycle(int channel, const ChannelNoise* truth) {
  Channel& c = channels_[index(channel)];
  if (truth) c.state.noise = *truth;
  c.readings = 0;
  c.posterior_mean = c.state.belief;
  c.posterior_variance = start_variance(channel);  // P_m + U
  c.prior_variance = c.posterior_variance;
  c.mean = c.squares = 0.0;
  c.last_widen = 0.0;
  c.readings_at_widen = 0;
  c.mean_at_widen = 0.0;
  c.first_gain = scalar_gain(c.posterior_variance, c.state.noise.reading);
  return c.first_gain;
}

void StateFilter::widen(int channel, double variance) {
  Channel& c = channels_[index(channel)];
  c.posterior_variance += std::max(variance, 0.0);
  c.last_widen = std::max(variance, 0.0);
  c.readings_at_widen = c.readings;
  c.mean_at_widen = c.mean;
}

StateFilter::Remaining StateFilter::remaining(int channel, double moved, double gate) const {
  const Channel& c = channels_[index(channel)];
  Remaining r{c.posterior_mean - moved, std::sqrt(std::max(c.posterior_variance, 0.0)), false};
  if (c.readings == 0) return r;
  const double v = c.state.noise.reading;
  const double spread = c.prior_variance + v / c.readings;
  const double off = c.mean - c.state.belief;
  const double z_squared = spread > 0.0 ? off * off / spread : 0.0;
  if (!(z_squared > gate)) return r;
  // The readings since the latest motion see where the arm landed; those before it did not see its
  // landing, so they count with its variance added: two precision-weighted means.
  const double reading = std::max(v, 0.0);
  const int before = c.readings_at_widen;
  const int here = c.readings - before;
  if (before == 0) return {c.mean - moved, std::sqrt(reading / c.readings), true};
  const double mean_here = here > 0 ? (c.readings * c.mean - before * c.mean_at_widen) / here : 0.0;
  const double weight_before = 1.0 / (reading / before + c.last_widen);
  const double weight_here = here > 0 && reading > 0.0 ? here / reading : 0.0;
  if (!(weight_before + weight_here > 0.0) || !std::isfinite(weight_before + weight_here)) {
    return {(here > 0 ? mean_here : c.mean_at_widen) - moved, 0.0, true};
  }
  const double mean =
      (weight_before * c.mean_at_widen + weight_here * mean_here) / (weight_before + weight_here);
  return {mean - moved, std::sqrt(1.0 / (weight_before + weight_here)), true};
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
  s.cycles += 1;
  // The cycle, in the fixed coordinates of the channel, for the noises and the level.
  // The oracle's v is the truth of this cycle; the estimates look for a rise of v instead.
  const std::optional<double> known =
      settings_.estimate_noise ? std::nullopt : std::optional<double>(s.noise.reading);
  c.likelihood.add({c.readings, s.origin + c.mean, c.squares, static_cast<double>(s.cycles), known},
                   settings_.estimate_noise);
  if (settings_.estimate_noise) {
    s.noise = c.likelihood.update();
    s.noise.part_scatter = c.likelihood.scatter_posterior_mean();  // U's uncertainty in the prior
  }
  if (!settings_.learn_level) return 0.0;  // the estimate stays (the taught value)

  const double next_cycle = static_cast<double>(s.cycles + 1);
  // The drift's prior given (the oracle's truth): that model; else the average over drift models.
  const NoiseLikelihood::Averaged averaged =
      c.likelihood.predict_over_drifts(next_cycle, s.noise, s.level_prior, s.drift_prior);
  const NoiseLikelihood::Prediction& next = averaged.prediction;
  c.reported_variance = averaged.reported_variance;
  s.covariance << next.variance, next.covariance, next.covariance, next.drift_variance;
  s.drift = next.drift;
  const double moved = next.level - s.origin;  // to the next cycle's prediction m⁺ + b⁺
  s.origin = next.level;
  s.belief = 0.0;
  return moved;
}

void StateFilter::follow(int channel, double own, double estimate_moved) {
  ChannelState& s = channels_[index(channel)].state;
  s.origin += estimate_moved - own;
  s.belief = own - estimate_moved;
}

}  // namespace slp
