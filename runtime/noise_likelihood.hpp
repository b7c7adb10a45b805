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
};

class NoiseLikelihood {
 public:
  // The estimates before any cycle, which count as `prior_cycles` cycles of evidence until ten
  // cycles are held.
  explicit NoiseLikelihood(const ChannelNoise& prior, int window = 1024, double prior_cycles = 1.0);

  // Adds a cycle (the oldest is dropped once `window` cycles are held). Allocation-free.
  void add(const CycleSummary& cycle);
  // Runs `iterations` EM steps from the current estimates and returns them.
  const ChannelNoise& update(int iterations = 30);

  const ChannelNoise& estimate() const { return estimate_; }
  int cycles() const { return held_; }
  double level() const { return level_; }  // m of the fitted line, at the window's mean cycle
  double drift() const { return drift_; }  // b, per cycle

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
};

}  // namespace slp
