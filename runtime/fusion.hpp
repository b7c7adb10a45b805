#pragma once
// Several sensors on one state (docs/model.md, "Several sensors on one state"; the thesis §8.3.1):
// the conditions of one servo whose sensors measure the same direction of the state (their unit
// world corrections parallel) update ONE estimate of the remaining error along it, each reading
// weighted by its precision, instead of each sensor's channel moving the arm on its own.
//
// The estimate is a scalar along the group's lead channel (the first condition's): a member's
// reading y of variance v along its own channel is α y of variance α² v along the lead's, α its
// unit correction over the lead's. One iteration's readings update it together:
//  - two attributes of one sensor read at once come from one image or one contact, with a
//    correlation nobody knows: covariance intersection, which for two scalar estimates keeps the
//    more precise one (the minimum of ω ↦ (ω/P + (1 − ω)/R)⁻¹ lies at ω = 0 or 1), so that the
//    shared error is never counted twice;
//  - sensors the servo's actuator carries all see the arm's jitter at that instant: its variance
//    `common` (the actuator's share of §9.5, the same for each) is one error, not one per sensor.
//    Their sensor-only parts (v − common) are independent: the generalised least-squares mean of
//    those readings has variance 1 / Σ (v − common)⁻¹, plus `common` once;
//  - readings of sensors the actuator does not carry (static ones) are independent of everything.
// Each combined reading is then a scalar Kalman update (information form: independent noises add
// their information). A gate (a probability p) rejects a source's reading that lies further than
// the χ²₁(p) quantile from what the other sources have read in this cycle (the precision-weighted
// mean of their readings alone, without the prior, so that every sensor agreeing against a wrong
// prior is the wrong-prior rule's case, not a gate's); with no other source read yet, no gate.
// Allocation-free after construction (the sources are few and sized once).

#include <span>
#include <vector>

#include "runtime/vector6.hpp"

namespace slp {

// Whether two unit world corrections measure one direction of the state (parallel within
// rounding: |a · b| ≥ (1 − 10⁻⁹) |a| |b|), the test that puts two conditions in one group.
bool parallel_corrections(const Vector6& a, const Vector6& b);

class FusedEstimate {
 public:
  // One reading of one source (a condition of the group), already in the lead's units.
  struct Reading {
    int source = 0;         // which sensor (readings of one source in one iteration: intersection)
    double y = 0.0;         // the start error it saw, α (correction + moved along its channel)
    double variance = 0.0;  // α² v, its whole reading variance
    double common = 0.0;    // α² × the carrying actuator's jitter along the channel; 0: static sensor
    double gate = 0.0;      // its gate's χ² quantile; 0: none
  };
  struct Remaining {
    double mean = 0.0;
    double sd = 0.0;
    bool prior_contradicted = false;
  };

  // The variance of one iteration's readings combined as read() combines them (no gate): what one
  // more iteration is worth to a group (the servo's estimate of the readings it needs, slp check's
  // lint). 0 when one of them is exact; infinite when there are none.
  static double combined_variance(std::span<const Reading> readings);

  // The start of a cycle with `sources` sources: the prior of the start error.
  void begin(double prior_mean, double prior_variance, int sources);
  // One iteration's readings (each source at most once after intersection is applied inside).
  // Returns how many were rejected by their gate.
  int read(std::span<const Reading> readings);
  // A motion added `variance` (the actuator's landing) to the estimate.
  void widen(double variance);
  // The remaining error after the moves `moved` (lead units): the posterior unless the cycle's
  // readings contradict the prior (z² > `gate`), then the readings alone, as
  // StateFilter::remaining does for one channel.
  Remaining remaining(double moved, double gate) const;

  double mean() const { return mean_; }
  double variance() const { return variance_; }
  // The share of the cycle's reading information that came from `source` (0 to 1; 0 when nothing
  // was read): its weight in the posterior mean beside the other sources.
  double share(int source) const;
  int readings(int source) const { return sources_[static_cast<std::size_t>(source)].readings; }
  int total_readings() const;  // the sources' readings used this cycle
  int rejected(int source) const { return sources_[static_cast<std::size_t>(source)].rejected; }
  double information() const { return information_; }

 private:
  struct Source {
    double share = 0.0;        // the information it brought to the estimate this cycle
    double information = 0.0;  // Σ of its own readings' precisions this cycle (for the gate)
    double weighted = 0.0;     // Σ precision × y
    int readings = 0;
    int rejected = 0;
  };
  // One combined measurement: a scalar Kalman update, and the readings-alone sums.
  void update(double y, double variance);
  // The precision-weighted mean of every source's readings but `source`'s, if any were read.
  bool others_mean(int source, double& mean, double& variance) const;

  std::vector<Source> sources_;
  std::vector<Reading> scratch_;
  double prior_mean_ = 0.0, prior_variance_ = 0.0;
  double mean_ = 0.0, variance_ = 0.0;
  // The readings alone (a flat prior), for the wrong-prior rule: since the cycle began, and at the
  // latest motion.
  double information_ = 0.0, weighted_ = 0.0;
  double information_at_widen_ = 0.0, weighted_at_widen_ = 0.0, last_widen_ = 0.0;
};

}  // namespace slp
