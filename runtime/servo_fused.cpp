// Several sensors on one state (fusion.hpp; docs/model.md, "Several sensors on one state"): the
// servo's side of it. The conditions whose channels are parallel form a group; each iteration's
// readings of the group update one estimate along the lead's channel; only the lead moves the arm;
// at the cycle's end the channels' own levels, each learned from its own readings, are combined by
// their precisions into one move of the state's estimate, and each channel follows it.

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "runtime/confidence.hpp"
#include "runtime/servo.hpp"
#include "runtime/world_correction.hpp"

namespace slp {
namespace {

// Estimates of one level combined: weights 1 / w (w the variance that says how far each is to be
// trusted; those of w ≤ 0 outweigh every other, equally), and the variance of the weighted mean
// of independent estimates of variances P: Σ wᵢ² Pᵢ / (Σ wᵢ)².
class Weighted {
 public:
  void add(double value, double weight_variance, double variance) {
    if (weight_variance > 0.0) {
      const double w = 1.0 / weight_variance;
      sum_ += w;
      weighted_ += w * value;
      squares_ += w * w * std::max(variance, 0.0);
    } else {
      ++pins_;
      pinned_ += value;
      pinned_squares_ += std::max(variance, 0.0);
    }
  }
  double mean() const {
    if (pins_ > 0) return pinned_ / pins_;
    return sum_ > 0.0 ? weighted_ / sum_ : 0.0;
  }
  double variance() const {
    if (pins_ > 0) return pinned_squares_ / (double(pins_) * pins_);
    return sum_ > 0.0 ? squares_ / (sum_ * sum_) : 0.0;
  }

 private:
  double sum_ = 0.0, weighted_ = 0.0, squares_ = 0.0;
  int pins_ = 0;
  double pinned_ = 0.0, pinned_squares_ = 0.0;
};

}  // namespace

void Engine::Impl::Servo::group_fused(const ActuatorSlot& actuator, const State* state) {
  groups_ = 0;
  for (Condition& c : conditions_) {
    c.group = -1;
    c.dropped = false;
  }
  if (!engine_.uses_state_filter() || conditions_.size() < 2) return;
  const Vector6 actuator_noise = landing_noise(actuator, state);
  for (std::size_t i = 0; i < conditions_.size(); ++i) {
    Condition& c = conditions_[i];
    for (std::size_t j = 0; j < i; ++j) {
      Condition& lead = conditions_[j];
      if (!lead.leads(j) || lead.translating != c.translating) continue;
      // The same attribute of the same sensor twice is one condition said twice, as before.
      if (lead.sensor_slot == c.sensor_slot && lead.condition->attribute == c.condition->attribute) continue;
      if (!parallel_corrections(lead.unit, c.unit)) continue;
      if (lead.group < 0) {
        lead.group = groups_++;
        lead.lead = j;
        lead.scale = 1.0;
      }
      c.group = lead.group;
      c.lead = j;
      c.scale = c.unit.dot(lead.unit) / lead.unit.squaredNorm();
      break;
    }
  }
  if (groups_ == 0) return;
  if (fused_.size() < static_cast<std::size_t>(groups_)) fused_.resize(static_cast<std::size_t>(groups_));
  for (Condition& c : conditions_) {
    if (!c.fused()) continue;
    const Vector6 h = c.along;
    c.jitter = c.sensor_slot->is_static ? 0.0 : h.cwiseProduct(h).dot(actuator_noise);
    if (const auto p = c.attribute->gate) {  // χ²₁(p) = z², z the two-sided normal quantile of p
      const double z = two_sided_quantile(*p);
      c.gate = z * z;
    } else {
      c.gate = 0.0;
    }
  }
}

void Engine::Impl::Servo::begin_fused(bool begins, const ActuatorSlot& actuator, const State* state) {
  if (!begins) {
    // A line's later node: the step to it moved the arm with its repeatability along the lead.
    const Vector6 actuator_noise = landing_noise(actuator, state);
    for (std::size_t n = 0; n < conditions_.size(); ++n) {
      const Condition& c = conditions_[n];
      if (!c.fused() || !c.leads(n)) continue;
      const Vector6 h = c.along;
      fused_[static_cast<std::size_t>(c.group)].widen(h.cwiseProduct(h).dot(actuator_noise));
    }
    return;
  }
  for (int g = 0; g < groups_; ++g) {
    // The level: the channels' beliefs, weighted by the variance the held cycles leave on each
    // (StateFilter::reported_level_variance; one the cycles pin exactly, 0, outweighs the rest),
    // its variance that of the weighted mean of the channels' P_m; a channel that has ended no
    // cycle yet has no say while another has. The part's scatter, which every channel estimates
    // of the same part, once: their mean.
    bool any_cycles = false;
    for (const Condition& c : conditions_) {
      if (c.group == g && sensors_in_use_[c.in_use].pair->channels->state(c.channel()).cycles > 0)
        any_cycles = true;
    }
    Weighted level;
    double scatter = 0.0;
    int members = 0;
    for (const Condition& c : conditions_) {
      if (c.group != g) continue;
      const StateFilter& channels = *sensors_in_use_[c.in_use].pair->channels;
      const ChannelState& s = channels.state(c.channel());
      const double a = c.scale;
      scatter += a * a * s.noise.part_scatter;
      ++members;
      if (any_cycles && s.cycles == 0) continue;
      level.add(a * s.belief, a * a * channels.reported_level_variance(c.channel()),
                a * a * s.covariance(0, 0));
    }
    fused_[static_cast<std::size_t>(g)].begin(level.mean(), level.variance() + scatter / members,
                                              static_cast<int>(sensors_in_use_.size()));
  }
}

void Engine::Impl::Servo::read_fused() {
  for (int g = 0; g < groups_; ++g) {
    fused_readings_.clear();
    for (const Condition& c : conditions_) {
      if (c.group != g || c.dropped) continue;
      const ChannelState& s = sensors_in_use_[c.in_use].pair->channels->state(c.channel());
      const double a = c.scale;
      fused_readings_.push_back(
          {static_cast<int>(c.in_use), a * c.seen, a * a * s.noise.reading, a * a * c.jitter, c.gate});
    }
    fused_[static_cast<std::size_t>(g)].read(fused_readings_);
  }
}

bool Engine::Impl::Servo::drop_out(std::size_t in_use, const std::exception& why) {
  // Every condition of the sensor must be fused with a sensor still in use.
  const Condition* other = nullptr;
  const Condition* first = nullptr;
  for (const Condition& c : conditions_) {
    if (c.in_use != in_use) continue;
    if (!c.fused()) return false;
    const Condition* here = nullptr;
    for (const Condition& o : conditions_) {
      if (o.group == c.group && !o.dropped && o.in_use != in_use) here = &o;
    }
    if (!here) return false;  // the last sensor of the group: the fault it is
    other = here;
    if (!first) first = &c;
  }
  if (!first) return false;
  for (Condition& c : conditions_) {
    if (c.in_use == in_use) c.dropped = true;
  }
  const Condition& c = *first;
  const PairSlot& pair = *sensors_in_use_[in_use].pair;
  const std::string where = pair.state ? std::string(pair.state->name()) : std::string(pair.actuator->name());
  int component = 0;
  for (int i = 0; i < 6; ++i) {
    if (c.touched[i] != 0.0) {
      component = i;
      break;
    }
  }
  engine_.raise_alarm(Alarm::Kind::dropped, c.sensor_slot->definition->name(), component, 0.0, 0.0, 0,
                      fmt::format("{}: {}; the servo went on with `{}`", where, why.what(),
                                  other->sensor_slot->definition->name()));
  return true;
}

Vector6 Engine::Impl::Servo::end_fused() {
  Vector6 moved = Vector6::Zero();
  for (int g = 0; g < groups_; ++g) {
    // Each channel's own move of the level, weighted as begin_fused weights their beliefs; a
    // channel that read nothing this cycle has no say.
    Weighted level;
    const Condition* lead = nullptr;
    for (const Condition& c : conditions_) {
      if (c.group != g) continue;
      if (c.lead == static_cast<std::size_t>(&c - conditions_.data())) lead = &c;
      const StateFilter& channels = *sensors_in_use_[c.in_use].pair->channels;
      if (channels.cycle_readings(c.channel()) == 0) continue;
      const double a = c.scale;
      level.add(a * c.level_move, a * a * channels.reported_level_variance(c.channel()),
                a * a * channels.state(c.channel()).covariance(0, 0));
    }
    const double f = level.mean();
    for (const Condition& c : conditions_) {
      if (c.group != g) continue;
      sensors_in_use_[c.in_use].pair->channels->follow(c.channel(), c.level_move, f / c.scale);
    }
    if (lead) moved += f * lead->unit;
  }
  return moved;
}

int Engine::Impl::Servo::fused_gated(const SensorInUse& in_use) const {
  int gated = 0;
  for (int g = 0; g < groups_; ++g)
    gated += fused_[static_cast<std::size_t>(g)].rejected(static_cast<int>(index_of(in_use)));
  return gated;
}

Vector6 Engine::Impl::Servo::fused_share(const SensorInUse& in_use) const {
  Vector6 share = Vector6::Constant(std::numeric_limits<double>::quiet_NaN());
  for (const Condition& c : conditions_) {
    if (!c.fused() || c.in_use != index_of(in_use)) continue;
    const double s = fused_[static_cast<std::size_t>(c.group)].share(static_cast<int>(c.in_use));
    for (int i = 0; i < 6; ++i) {
      if (c.touched[i] != 0.0) share[i] = s;
    }
  }
  return share;
}

}  // namespace slp
