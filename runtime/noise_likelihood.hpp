#pragma once
// The noises of one sensing channel (one attribute of one sensor at one state), estimated by
// maximum likelihood from the readings of past cycles (docs/model.md, "Estimating the noises").
//
// The model (the one the simulator implements, estimation.md): in cycle k the part lies at
// m + b·k + w_k along the channel, w_k of variance U (the part's own scatter), and each of the
// cycle's N_k readings, referred to the cycle's start and then to a fixed origin, is that location
// plus independent noise of variance v. This is a one-way random-effects model with a straight
// line as its fixed effect. Its likelihood is maximised by EM (Dempster, Laird and Rubin 1977;
// for these variance components, the EM of Shumway and Stoffer 1982 reduced to one state). The
// servo's decision to stop depends only on what was read, so the likelihood is the same whether
// or not the servo stopped early: a stop does not bias the estimates, where moment estimates from
// the moves (model.md §9) are biased by it. Two readings a cycle separate U from v; the servo
// takes a confirming reading at the stopped pose for that (state_filter.hpp).

#include <optional>
#include <vector>

namespace slp {

// The variances the filter needs (the attribute's move units squared: mm², deg²).
struct ChannelNoise {
  double part_scatter = 0.0;  // U: the part's deviation from cycle to cycle
  double reading = 0.0;       // v: one reading's noise (sensor, actuator, rounding together)
};

// What a cycle's readings say, as sufficient statistics.
struct CycleSummary {
  int readings = 0;       // N_k ≥ 1
  double location = 0.0;  // the mean reading referred to the fixed origin (mm, deg)
  double within = 0.0;    // Σⱼ (yⱼ − ȳ)², the squares about the cycle's mean
  double cycle = 0.0;     // k, the cycle's number (for the drift)
  std::optional<double> reading_noise =
      std::nullopt;  // v in force in this cycle when it is known (the oracle's)
};

// A level's variance that says nothing is known of where the part is beyond the taught value: the
// first cycle's finding is taken whole, and the level is then the mean of the findings.
inline constexpr double diffuse_level_variance = 1e6;

class NoiseLikelihood {
 public:
  // The estimates before any cycle, which count as `prior_cycles` cycles of evidence until ten
  // cycles are held.
  explicit NoiseLikelihood(const ChannelNoise& prior, int window = 1024, double prior_cycles = 1.0);

  // Adds a cycle (the oldest is dropped once `window` cycles are held). Allocation-free. Unless
  // `detect` is false, then tests whether the reading noise has risen (a sensor turned noisy): when
  // the squares within the last 1 to 8 cycles are too large for the current v (a likelihood-ratio
  // statistic d·(r − 1 − ln r) above 25, d their degrees of freedom, r their variance over v), v is
  // estimated from then on from those cycles only (the earlier ones keep their own v), so that the
  // gain falls within a cycle or two instead of as the window's mean catches up.
  void add(const CycleSummary& cycle, bool detect = true);
  // Runs `iterations` accelerated EM iterations (SQUAREM, three EM steps each) from the current
  // estimates and returns them (warm-started each cycle, two are enough: docs/model.md), and as
  // many again from the method of moments' estimates where EM's U is below a tenth of theirs (EM
  // cannot leave U = 0), keeping the point of the higher likelihood.
  const ChannelNoise& update(int iterations = 2);

  // The level of the next cycle from the held cycles, by generalised least squares on the line
  // m + b·k with each cycle's mean weighted by 1 / (U + v/N) (the noises given), and the priors: the
  // level N(0, level_prior) (diffuse: 1e6), the drift N(0, drift_prior)
  // (0: no drift). With q = 0 this is the Kalman filter's posterior of (level, drift), computed in
  // one pass so that a new estimate of U and v re-weights every cycle consistently. The level prior
  // is on the level at cycle 1 (the channel's first), about 0 (where the taught value puts it).
  struct Prediction {
    double level = 0.0;     // at cycle `next`
    double variance = 0.0;  // of that level (P_m)
    double drift = 0.0;     // b̂
    double drift_variance = 0.0;
    double covariance = 0.0;  // of the level and the drift
    // log p(readings | the priors) up to a constant that is the same for every prior on the same
    // cycles and noises: what the drift's model average weights the priors by.
    double log_evidence = 0.0;
  };
  Prediction predict(double next, const ChannelNoise& noise, double level_prior, double drift_prior) const;
  // The next cycle's level when the drift's prior variance is not given (adaptive): the average of
  // the predictions under a grid of it, no drift and σ_b² = (U + v) · 10^−8, 10^−7.5 … 10^−1, each
  // weighted by its prior (no drift 1 − drift_model_weight, the rest sharing drift_model_weight)
  // times its evidence (Prediction::log_evidence): Bayesian model averaging (docs/model.md, "The
  // state filter"). In each model the level's prior is `level_prior` when given, else
  // level_prior_variance under that drift prior. The variance is the mixture's (the models' spread
  // included). Allocation-free.
  struct Averaged {
    Prediction prediction;
    // For the records: the same average with a diffuse level in every model whose test kept the
    // taught value (StateFilter::reported_level_variance).
    double reported_variance = 0.0;
    double no_drift_weight = 1.0;  // the no-drift model's posterior weight
  };
  // A given `drift_prior` (the oracle's truth) is that model alone, the same fit and records.
  Averaged predict_over_drifts(double next, const ChannelNoise& noise, std::optional<double> level_prior,
                               std::optional<double> drift_prior = std::nullopt) const;
  static constexpr double drift_model_weight = 0.01;
  static constexpr int drift_models = 15;  // the drifting ones

  // The level's prior variance about the taught value (its offset's scale) the same way, from the
  // fit with a diffuse level and the given drift prior: (m̂₁² − Var m̂₁) when m̂₁, the level at
  // cycle 1, is far enough from 0 (its t², turned into the z² of the same tail probability, above
  // the time-uniform boundary 9 + ln n: noise_likelihood.cpp), else 0 (the taught value holds).
  double level_prior_variance(const ChannelNoise& noise, double drift_prior) const;

  // The degrees of freedom of the noises' estimate of a cycle mean's variance U + v/N, with
  // `fitted` parameters of the line (1: a level, 2: a level and a drift): for the test of
  // level_prior_variance, whose statistic is Student's t² with them.
  double noise_freedom(const ChannelNoise& noise, int fitted) const;

  // The EM and the fit run on the held cycles' moments grouped by their number of readings (and
  // side of the change), so that their cost does not grow with the window; `false` runs them on
  // the cycles one by one instead (the same numbers, to rounding: for the tests).
  void use_moments(bool on) { use_moments_ = on, gathered_ = false; }

  // The sums of a group of held cycles (times and locations from the origin of the moments).
  struct Moments {
    double n = 0.0, t = 0.0, tt = 0.0, y = 0.0, ty = 0.0, yy = 0.0, within = 0.0;
  };
  // Everything the estimates depend on, for the learned model: restore(snapshot()) goes on
  // exactly, bit for bit, as the original would (the groups' moments are kept as summed, not
  // summed again, since a sum in another order rounds differently).
  struct Snapshot {
    ChannelNoise prior;
    ChannelNoise estimate;
    double prior_cycles = 1.0;
    int window = 1024;
    std::vector<CycleSummary> cycles;  // the held cycles, oldest first
    double level = 0.0, drift = 0.0, change = 0.0, earlier = 0.0;
    double t_origin = 0.0, y_origin = 0.0;
    int ungrouped = 0, since_rebuild = 0;
    struct GroupMoments {
      int slot = 0, side = 0, readings = 0;
      Moments m;
    };
    std::vector<GroupMoments> groups;  // the groups in use, by slot
  };
  Snapshot snapshot() const;
  // Throws std::invalid_argument, saying what, when the snapshot cannot be a channel's (more cycles
  // than the window, a slot out of range, a group twice ...); the numbers are the reader's to check.
  static NoiseLikelihood restore(const Snapshot& snapshot);
  static constexpr int max_window = 1 << 16;
  static constexpr int group_slots = 128;

  // U's uncertainty at the last update: its sampling variance Var Û (the inverse of the cycles'
  // Fisher information of U and v, the line's parameters discounted), and the posterior mean of U
  // under a flat prior on U ≥ 0, which the state filter uses in the cycle's prior: where the
  // cycles cannot yet tell U from 0 (few cycles, v/N large against U) the maximum-likelihood Û is
  // often exactly 0 and the prior of the next start error would claim a certainty the cycles do
  // not hold.
  double scatter_variance() const { return scatter_variance_; }
  double scatter_posterior_mean() const;

  const ChannelNoise& estimate() const { return estimate_; }
  int cycles() const { return held_; }
  double level() const { return level_; }              // m of the fitted line, at the window's mean cycle
  double drift() const { return drift_; }              // b, per cycle
  double change_cycle() const { return change_; }      // the cycle the current v holds from (0: all)
  double earlier_reading() const { return earlier_; }  // v before that cycle

 private:
  const CycleSummary& held(int i) const;  // 0 = the oldest held

  ChannelNoise prior_;
  ChannelNoise estimate_;
  double prior_cycles_;
  std::vector<CycleSummary> ring_;  // allocated once
  int next_ = 0;
  int held_ = 0;
  double level_ = 0.0;
  double drift_ = 0.0;
  double change_ = 0.0;  // cycles before this one have the reading noise earlier_
  double earlier_ = 0.0;
  double scatter_variance_ = 0.0;  // Var Û at the last update (0 before any)
  // The held cycles' moments by (side of the change, N ≤ grouped_readings), in times and
  // locations from an origin (the oldest held cycle when they were last rebuilt). Rebuilt from the
  // ring when a change of v moves the sides, and each time the ring turns over (so that adding and
  // taking away does not accumulate rounding); not used while a held cycle has more readings or a
  // known v (ungrouped_ > 0): the loops over the ring serve then.
  // A group: one side of the change and one number of readings. At most group_slots distinct ones
  // are held as moments (open addressing on (side, N)); more, and the cycles are summed one by one.
  struct Group {
    int side = -1;  // -1: a free slot
    int readings = 0;
    Moments m;
  };
  Group* group_of(int side, int readings);
  // Adds (sign 1) or takes away (−1) a cycle's moments; false when it fits a group but no slot is
  // left for one (the cycle is then counted ungrouped).
  bool account(const CycleSummary& c, double sign);
  void rebuild_moments();
  bool grouped() const { return use_moments_ && ungrouped_ == 0 && held_ > 0; }
  // What update and predict sum over: the groups, or every held cycle as a group of one.
  struct Unit {
    int side = 1;  // 0: before the change of v
    int readings = 1;
    bool known = false;          // its cycle's v is known (the oracle's): a cycle on its own
    double known_reading = 0.0;  // that v, where known
    Moments m;
  };
  // The reading noise of a unit, the named choice: its own when known, else that of its side of the
  // change of v (`v` after, `v_earlier` before).
  static double reading_variance(const Unit& u, double v, double v_earlier) {
    return u.known ? u.known_reading : u.side == 0 ? v_earlier : v;
  }
  class Em;  // update's EM, its steps named (noise_likelihood.cpp)
  // The EM's terms of a unit: those fixed for an update (N and the sums in times centred on the
  // held cycles' mean), and the E-step's factors at the point of the current step.
  struct Term {
    double N = 0.0, tau = 0.0, tau_tau = 0.0, tau_y = 0.0;
    double c = 0.0, w_variance = 0.0;
  };
  mutable std::vector<Term> em_terms_;  // as many as units_ can hold, sized once: the EM allocates nothing
  void gather() const;
  // The weighted sums of the line's fit for a prediction of cycle `next` under the noises (the same
  // for every prior), and the fit under the priors from them.
  struct FitSums {
    double S0 = 0.0, S1 = 0.0, S2 = 0.0, Y0 = 0.0, Y1 = 0.0;
  };
  FitSums fit_sums(double next, const ChannelNoise& noise) const;
  // Without `evidence` the prediction's log_evidence is left 0 (its logarithms are not computed).
  Prediction solve(const FitSums& sums, double next, double level_prior, double drift_prior,
                   bool evidence = true) const;
  // level_prior_variance from the sums and the noises' degrees of freedom.
  double level_test(const FitSums& sums, double next, double freedom, double drift_prior) const;
  double scatter_sampling_variance(int fitted) const;
  mutable std::vector<Unit> units_;  // reserved once: gather() allocates nothing
  std::vector<Group> groups_;        // group_slots, allocated once
  mutable bool gathered_ = false;    // units_ holds the current cycles
  double t_origin_ = 0.0, y_origin_ = 0.0;
  int ungrouped_ = 0;
  int since_rebuild_ = 0;
  bool use_moments_ = true;
};

}  // namespace slp
