#pragma once
// The default weighting (`adaptive`) and `oracle`: one Kalman filter per sensing channel — one
// attribute of one sensor at one state — that both weights the servo's moves and keeps the state's
// estimate between cycles (estimation.md; docs/model.md, "The state filter").
//
// A channel works on the scalar the sensor measures: the move size m of model.md §2.2 (mm or
// degrees along the attribute's unit world correction g). The servo moves by K·m·g, one gain for
// the whole six-vector, so a turn about a pivot off the arm's origin stays that turn.
//
// The model: in cycle k the part lies at m_k + w_k along the channel (w_k of variance U, fresh
// each cycle), the level drifts, m_{k+1} = m_k + b_k, and each reading adds noise of variance v.
//  - begin_cycle: the prior of this cycle's start error is 0 with variance P_m + U (the state's
//    estimate is the filter's prediction of the level);
//  - read: each reading, referred to the cycle's start, updates that estimate (a scalar Kalman
//    update), so the gain falls reading by reading; the move asked for is the gain times the
//    reading's correction, which takes the arm to the posterior mean;
//  - end_cycle: the noises U and v are re-estimated by maximum likelihood (noise_likelihood.hpp),
//    then the level and drift from every held cycle's mean reading, each weighted by
//    1 / (U + v/N) (the posterior of the two-state Kalman filter with q = 0, recomputed so that new
//    noise estimates re-weight the whole history), averaged over the drift's prior variance by
//    each one's evidence; the state's estimate moves to the next cycle's prediction.
// A channel a cycle does not read is left as it is: its uncertainty stays bounded.
// Allocation-free after construction.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "runtime/noise_likelihood.hpp"

namespace slp {

struct StateFilterSettings {
  bool learn_level = true;     // the default feedback; false: `--feedback off` (the estimate stays)
  bool estimate_noise = true;  // adaptive; false: oracle (the truth is given at each cycle)
};

// What one channel holds between cycles.
struct ChannelState {
  bool started = false;
  ChannelNoise noise;                                    // U and v in use
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  // of (level, drift), for the next cycle
  std::optional<double> level_prior;  // the level's variance about the taught value; none: estimated
  std::optional<double> drift_prior;  // the drift's prior variance; none: averaged over (adaptive)
  double drift = 0.0;                 // b̂ per cycle
  double origin = 0.0;                // how far the filter has moved the estimate along the channel in all
  // Where the channel's own prediction of the level lies from the state's estimate: 0, unless a
  // fused servo (fusion.hpp) moved the estimate to its sensors' combined level rather than this
  // channel's; the prior mean of the next cycle's start error.
  double belief = 0.0;
  int cycles = 0;  // cycles ended
};

// A started channel as the learned model keeps it: a resumed run goes on from it exactly as the
// run that wrote it would have.
struct ChannelSnapshot {
  int channel = 0;  // the sensor's attribute
  ChannelState state;
  NoiseLikelihood::Snapshot likelihood;
};

class StateFilter {
 public:
  StateFilter(int channels, StateFilterSettings settings);

  // The first use of a channel: its noises (the definitions' values, turned into the channel) and
  // the level's initial variance (P_m before any cycle).
  // `drift_variance`, the drift's prior variance: none, averaged over by its evidence from the
  // cycles (NoiseLikelihood::predict_over_drifts); the oracle passes the square of the
  // simulator's true drift along the channel; 0 is a level that does not drift.
  // `initial_level_variance`, the level's prior variance about the taught value: none, estimated
  // from the cycles by maximum likelihood (0, the taught value, until an offset is significant:
  // NoiseLikelihood::level_prior_variance); the oracle passes the square of the true offset.
  void start_channel(int channel, const ChannelNoise& prior, std::optional<double> initial_level_variance,
                     std::optional<double> drift_variance = std::nullopt);
  bool started(int channel) const { return channels_[index(channel)].state.started; }
  // The level is not where the cycles put it (a SEARCH found the part elsewhere and moved the
  // estimate there; the oracle told of a moved fixture): the level's history is dropped and the
  // level starts again at the estimate as it is now, with prior variance `level_variance` (given:
  // not tested against the taught value); the drift's prior becomes `drift_variance` (none:
  // averaged). The noises go on from their estimates, which count as `noise_cycles` cycles of
  // evidence until ten cycles are held again.
  void restart_level(int channel, double level_variance, std::optional<double> drift_variance,
                     double noise_cycles = 10.0);

  // The start of a cycle: the prior of the start error is 0 with variance P_m + U. `truth` replaces U and v
  // (oracle). Returns the gain the first reading will get.
  double begin_cycle(int channel, const ChannelNoise* truth = nullptr);
  // A reading asking for the move size `correction` after the cycle's moves so far along the
  // channel, `moved` (so y = correction + moved is the start error it saw). Returns the gain of
  // this reading: the move that takes the arm to the posterior mean is gain · correction.
  double read(int channel, double correction, double moved);
  // Within a cycle, a motion (the servo's move, or a straight line's step to its next node) adds the
  // actuator's noise along the channel: the estimate's variance grows by `variance`, and the
  // readings from here on see the arm's new pose.
  void widen(int channel, double variance);
  // The gain the next reading would get (after the readings so far).
  double next_gain(int channel) const;
  // The end of the cycle. Returns how far the state's estimate moves along the channel for the
  // next cycle (0 when the level is not learned or nothing was read).
  double end_cycle(int channel);
  // After end_cycle returned `own`, the state's estimate moved by `estimate_moved` instead (a fused
  // servo's combined level): the channel's origin follows the estimate and its belief keeps the
  // difference.
  void follow(int channel, double own, double estimate_moved);

  // The started channels, for the learned model, and back. restore throws std::invalid_argument
  // when the snapshot cannot be one of this filter's channels (NoiseLikelihood::restore).
  std::vector<ChannelSnapshot> snapshot() const;
  void restore(const ChannelSnapshot& snapshot);
  const StateFilterSettings& settings() const { return settings_; }

  const ChannelState& state(int channel) const { return channels_[index(channel)].state; }
  double first_gain(int channel) const { return channels_[index(channel)].first_gain; }
  double posterior_mean(int channel) const { return channels_[index(channel)].posterior_mean; }  // δ̂
  // Its variance after this cycle's readings so far (and the motions the servo did not know exactly).
  double posterior_variance(int channel) const { return channels_[index(channel)].posterior_variance; }
  int cycle_readings(int channel) const { return channels_[index(channel)].readings; }  // this cycle's

  // The remaining error for the stop rule (docs/model.md, "Stopping by confidence"), after the
  // moves `moved` along the channel: the posterior (mean − moved, its standard deviation) unless
  // the cycle's readings contradict the prior, their mean ȳ against it,
  // z² = ȳ² / (P_m + U + v/N) > `gate` (a wrong prior: after a search, a moved fixture, an estimate
  // of U that is too small); then the cycle's readings alone (a flat prior): those since the latest
  // motion (variance v / n) and those before it (v / n' plus the motion's landing) weighted by
  // their precisions, less `moved`.
  struct Remaining {
    double mean = 0.0;
    double sd = 0.0;
    bool prior_contradicted = false;
  };
  Remaining remaining(int channel, double moved, double gate) const;
  const NoiseLikelihood& likelihood(int channel) const { return channels_[index(channel)].likelihood; }
  double start_variance(int channel) const;  // P_m + U of the next cycle
  // The variance of the state's estimate along the channel as the held cycles determine it, for the
  // records (docs/model.md, "Bounded confidence"): P_m, except where the level's prior is estimated
  // and the test kept the taught value (σ_m² = 0, so P_m ≈ 0: the prior, not the cycles, pins the
  // level); there the variance of the level from the fit with a diffuse level, the offset from the
  // taught value the cycles cannot rule out; without learning (`--feedback off`) the initial P_m. It weights
  // nothing: the gains, the moves and the speed use P_m.
  double reported_level_variance(int channel) const { return channels_[index(channel)].reported_variance; }
  int channels() const { return static_cast<int>(channels_.size()); }

 private:
  struct Channel {
    ChannelState state;
    NoiseLikelihood likelihood{ChannelNoise{}};
    // The cycle being run.
    int readings = 0;
    double posterior_mean = 0.0;       // δ̂ of the start error
    double posterior_variance = 0.0;   // its variance
    double mean = 0.0, squares = 0.0;  // Welford's running mean and squares of the y
    double prior_variance = 0.0;       // P_m + U at the cycle's start
    double last_widen = 0.0;           // the variance the latest motion added
    int readings_at_widen = 0;         // the readings before it
    double mean_at_widen = 0.0;        // and their mean y
    double first_gain = 1.0;
    double reported_variance = 0.0;  // reported_level_variance, from the last end_cycle
  };
  std::size_t index(int channel) const { return static_cast<std::size_t>(channel); }

  StateFilterSettings settings_;
  std::vector<Channel> channels_;
};

}  // namespace slp
