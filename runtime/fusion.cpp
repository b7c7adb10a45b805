#include "runtime/fusion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace slp {

bool parallel_corrections(const Vector6& a, const Vector6& b) {
  const double dot = a.dot(b);
  const double norms = a.squaredNorm() * b.squaredNorm();
  return norms > 0.0 && dot * dot >= (1.0 - 1e-9) * norms;
}

double FusedEstimate::combined_variance(std::span<const Reading> readings) {
  double carried = 0.0, common = 0.0, independent = 0.0;
  bool any_carried = false, exact = false;
  for (const Reading& r : readings) {
    // One source's attributes: the more precise (covariance intersection).
    bool better_kept = false;
    for (const Reading& o : readings) {
      if (&o != &r && o.source == r.source &&
          (o.variance < r.variance || (o.variance == r.variance && &o < &r)))
        better_kept = true;
    }
    if (better_kept) continue;
    if (r.common > 0.0) {
      any_carried = true;
      common = std::max(common, r.common);
      const double own = r.variance - r.common;
      if (own > 0.0) {
        carried += 1.0 / own;
      } else {
        exact = true;
      }
    } else if (r.variance > 0.0) {
      independent += 1.0 / r.variance;
    } else {
      return 0.0;
    }
  }
  double information = independent;
  if (any_carried) {
    const double variance = (exact ? 0.0 : 1.0 / carried) + common;
    if (!(variance > 0.0)) return 0.0;
    information += 1.0 / variance;
  }
  return information > 0.0 ? 1.0 / information : std::numeric_limits<double>::infinity();
}

void FusedEstimate::begin(double prior_mean, double prior_variance, int sources) {
  sources_.assign(static_cast<std::size_t>(std::max(sources, 0)), Source{});
  prior_mean_ = mean_ = prior_mean;
  prior_variance_ = variance_ = std::max(prior_variance, 0.0);
  information_ = weighted_ = 0.0;
  information_at_widen_ = weighted_at_widen_ = last_widen_ = 0.0;
}

void FusedEstimate::update(double y, double variance) {
  const double total = variance_ + variance;
  const double K = total > 0.0 ? variance_ / total : 0.0;
  mean_ += K * (y - mean_);
  variance_ *= 1.0 - K;
  if (variance > 0.0) {
    information_ += 1.0 / variance;
    weighted_ += y / variance;
  }
}

bool FusedEstimate::others_mean(int source, double& mean, double& variance) const {
  double information = 0.0, weighted = 0.0;
  for (std::size_t s = 0; s < sources_.size(); ++s) {
    if (static_cast<int>(s) == source) continue;
    information += sources_[s].information;
    weighted += sources_[s].weighted;
  }
  if (!(information > 0.0)) return false;
  mean = weighted / information;
  variance = 1.0 / information;
  return true;
}

int FusedEstimate::read(std::span<const Reading> readings) {
  // One source's attributes read at once: covariance intersection keeps the more precise.
  scratch_.clear();
  for (const Reading& r : readings) {
    auto same = std::find_if(scratch_.begin(), scratch_.end(),
                             [&](const Reading& kept) { return kept.source == r.source; });
    if (same == scratch_.end()) {
      scratch_.push_back(r);
    } else if (r.variance < same->variance) {
      *same = r;
    }
  }
  // The gates, against what the other sources have read this cycle.
  int rejected = 0;
  for (std::size_t n = 0; n < scratch_.size();) {
    const Reading& r = scratch_[n];
    double mean = 0.0, variance = 0.0;
    if (r.gate > 0.0 && others_mean(r.source, mean, variance)) {
      const double d = r.y - mean;
      if (d * d > r.gate * (variance + r.variance)) {
        sources_[static_cast<std::size_t>(r.source)].rejected += 1;
        ++rejected;
        scratch_[n] = scratch_.back();
        scratch_.pop_back();
        continue;
      }
    }
    ++n;
  }
  for (const Reading& r : scratch_) {
    Source& s = sources_[static_cast<std::size_t>(r.source)];
    s.readings += 1;
    if (r.variance > 0.0) {
      s.information += 1.0 / r.variance;
      s.weighted += r.y / r.variance;
    }
  }
  // The sensors the actuator carries: one jitter of the arm, their own noises independent.
  double carried_information = 0.0, carried_weighted = 0.0, common = 0.0;
  const Reading* exact = nullptr;
  for (const Reading& r : scratch_) {
    if (!(r.common > 0.0)) continue;
    common = std::max(common, r.common);
    const double own = r.variance - r.common;
    if (!(own > 0.0)) {
      exact = &r;  // no noise of its own: it alone says where the arm saw the part
      continue;
    }
    carried_information += 1.0 / own;
    carried_weighted += r.y / own;
  }
  if (exact || carried_information > 0.0) {
    const double y = exact ? exact->y : carried_weighted / carried_information;
    const double variance = (exact ? 0.0 : 1.0 / carried_information) + common;
    update(y, variance);
    const double information = variance > 0.0 ? 1.0 / variance : 1.0;
    for (const Reading& r : scratch_) {
      if (!(r.common > 0.0)) continue;
      const double own = r.variance - r.common;
      const double part =
          exact ? (&r == exact ? 1.0 : 0.0) : (own > 0.0 ? (1.0 / own) / carried_information : 0.0);
      sources_[static_cast<std::size_t>(r.source)].share += part * information;
    }
  }
  // The static sensors: independent of the arm and of each other.
  for (const Reading& r : scratch_) {
    if (r.common > 0.0) continue;
    update(r.y, r.variance);
    sources_[static_cast<std::size_t>(r.source)].share += r.variance > 0.0 ? 1.0 / r.variance : 1.0;
  }
  return rejected;
}

void FusedEstimate::widen(double variance) {
  const double added = std::max(variance, 0.0);
  variance_ += added;
  last_widen_ = added;
  information_at_widen_ = information_;
  weighted_at_widen_ = weighted_;
}

FusedEstimate::Remaining FusedEstimate::remaining(double moved, double gate) const {
  Remaining r{mean_ - moved, std::sqrt(std::max(variance_, 0.0)), false};
  if (!(information_ > 0.0)) return r;
  const double flat = weighted_ / information_;
  const double spread = prior_variance_ + 1.0 / information_;
  const double d = flat - prior_mean_;
  const double z_squared = spread > 0.0 ? d * d / spread : 0.0;
  if (!(z_squared > gate)) return r;
  // The readings alone: those since the latest motion, and those before it with its landing added.
  const double before = information_at_widen_;
  const double here = information_ - before;
  if (!(before > 0.0)) return {flat - moved, std::sqrt(1.0 / information_), true};
  const double mean_before = weighted_at_widen_ / before;
  const double weight_before = 1.0 / (1.0 / before + last_widen_);
  const double weight_here = here > 0.0 ? here : 0.0;
  const double mean_here = here > 0.0 ? (weighted_ - weighted_at_widen_) / here : 0.0;
  const double total = weight_before + weight_here;
  const double mean = (weight_before * mean_before + weight_here * mean_here) / total;
  return {mean - moved, std::sqrt(1.0 / total), true};
}

int FusedEstimate::total_readings() const {
  int total = 0;
  for (const Source& s : sources_) total += s.readings;
  return total;
}

double FusedEstimate::share(int source) const {
  double total = 0.0;
  for (const Source& s : sources_) total += s.share;
  return total > 0.0 ? sources_[static_cast<std::size_t>(source)].share / total : 0.0;
}

}  // namespace slp
