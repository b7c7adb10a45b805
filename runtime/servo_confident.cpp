// The stop by confidence (docs/model.md, "Stopping by confidence"): the state filter's servo loop,
// which reads, moves to the posterior mean where that raises the confidence and reads again in
// place where it does not, until every condition is within its tolerance with the confidence asked;
// and the servo's end as the records and the confidence alarm see it (also a feed-forward's).

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "runtime/confidence.hpp"
#include "runtime/servo.hpp"
#include "runtime/world_correction.hpp"

namespace slp {

const double prior_gate = 1.0;

Vector6 Engine::Impl::Servo::landing_noise(const ActuatorSlot& actuator, const State* state) const {
  if (engine_.options.weighting == Weighting::oracle && state && !conditions_.empty()) {
    const SensorSlot& sensor = *conditions_.front().sensor_slot;
    if (const auto t = engine_.true_noise(state, *sensor.definition, actuator)) {
      return true_landing(*t, actuator);
    }
  }
  return actuator.noise;
}

Vector6 Engine::Impl::Servo::true_landing(const TrueNoise& truth, const ActuatorSlot& actuator) {
  return truth.actuator + actuator.resolution.cwiseProduct(actuator.resolution) / 12.0;
}

double Engine::Impl::Servo::gate() const {
  // The oracle is told every change to the truth: its prior is never wrong, so it is always used.
  return engine_.options.weighting == Weighting::oracle ? std::numeric_limits<double>::infinity()
                                                        : prior_gate;
}

double Engine::Impl::Servo::landing_variance(const Condition& c, const ActuatorSlot& actuator,
                                             const State* state) const {
  const Vector6 actuator_noise = landing_noise(actuator, state);
  const Vector6 h = c.along;
  const Vector6 h_squared = h.cwiseProduct(h);
  return h_squared.dot(actuator_noise);
}

double Engine::Impl::Servo::readings_to_confidence(const Condition& c) {
  // More readings in place shrink the spread as v / n (a flat prior: what the readings alone say);
  // the mean stays. To be within the band with confidence C the spread must fall to
  // (A − |m|) / z, z the one-sided quantile of C.
  const double margin = c.tolerance_along - std::abs(c.remaining);
  if (!(margin > 0.0)) return std::numeric_limits<double>::infinity();
  const double v = iteration_variance(c);
  const double variance = c.sd * c.sd;
  if (!(variance > 0.0) || !(v > 0.0)) return 0.0;
  const double z = one_sided_z_;
  const double needed = v * z * z / (margin * margin);
  const double taken = v / variance;  // the readings' worth of what is known now
  return std::max(needed - taken, 0.0);
}

double Engine::Impl::Servo::iteration_variance(const Condition& c) {
  const auto reading_variance = [&](const Condition& o) {
    return sensors_in_use_[o.in_use].pair->channels->state(o.channel()).noise.reading;
  };
  if (!c.fused()) return reading_variance(c);
  // One iteration of the group, in this channel's units.
  fused_readings_.clear();
  for (const Condition& o : conditions_) {
    if (o.group != c.group || o.dropped) continue;
    const double a = o.scale / c.scale;  // o's units into c's
    fused_readings_.push_back(
        {static_cast<int>(o.in_use), 0.0, a * a * reading_variance(o), a * a * o.jitter, 0.0});
  }
  return FusedEstimate::combined_variance(fused_readings_);
}

void Engine::Impl::Servo::assess() {
  for (Condition& c : conditions_) {
    if (c.fused()) {
      // The group's estimate along the lead's channel, in this channel's units.
      const Condition& lead = conditions_[c.lead];
      const FusedEstimate::Remaining r =
          fused_[static_cast<std::size_t>(c.group)].remaining(lead.moved_along, gate());
      c.remaining = r.mean / c.scale;
      c.sd = r.sd / std::abs(c.scale);
    } else {
      const SensorInUse& in_use = sensors_in_use_[c.in_use];
      const StateFilter& channels = *in_use.pair->channels;
      const StateFilter::Remaining r = channels.remaining(c.channel(), c.moved_along, gate());
      c.remaining = r.mean;
      c.sd = r.sd;
    }
    c.confidence = within_probability(c.remaining, c.sd, c.tolerance_along);
  }
}

int Engine::Impl::Servo::iterate_confident(ActuatorSlot& actuator, StateSlot* state,
                                           std::span<const ServoCondition> conditions,
                                           const MotionGuard* watch) {
  // docs/model.md, "Stopping by confidence". Each reading updates each channel's posterior of the
  // remaining error. A condition with a tolerance is done when it is within it with the confidence
  // asked (after at least two readings in the filter's cycle: they tell the part's scatter from the
  // reading noise); one without (a zero tolerance) when it is met or its move is below resolution,
  // as §5. A condition not done moves to its posterior mean when that raises its confidence (the
  // landing adds the actuator's noise) and the move is not below half the resolution (it would round
  // to nothing); otherwise the servo reads again in place. Returns the number of moves.
  const Vector6 tolerance = state ? state->state->tolerance() : Vector6::Zero();
  const State* state_definition = state ? state->state : nullptr;
  prepare_confident(actuator, state_definition, tolerance);
  int moves = 0;
  readings_ = 0;
  for (int iteration = 0;; ++iteration) {
    engine_.check_stop();
    read_sensors(actuator);
    ++readings_;
    read_conditions(actuator);
    if (groups_ > 0) read_fused();
    assess();
    if (decide_done(actuator.resolution)) break;
    const Vector6 D = confident_move(actuator, state_definition, tolerance);
    // Reading on in place cannot reach the confidence within the iterations left (the mean is too
    // near the band's edge, or outside it where no move helps): stop now, as at the limit.
    const bool futile = D.isZero(0.0) && futile_to_read_on(iteration);
    if (futile || iteration >= engine_.options.iteration_limit) {
      stop_short(actuator, state_definition, conditions, tolerance, iteration, futile);
      return moves;
    }
    if (D.isZero(0.0)) continue;  // read again in place
    ++moves;
    correct_by(actuator, D);
    for (std::size_t n = 0; n < conditions_.size(); ++n) {
      // Where the arm landed is known only to its repeatability and resolution.
      const Condition& c = conditions_[n];
      const SensorInUse& in_use = sensors_in_use_[c.in_use];
      in_use.pair->channels->widen(c.channel(), c.landing_variance);
      if (c.fused() && c.leads(n)) fused_[static_cast<std::size_t>(c.group)].widen(c.landing_variance);
    }
    if (watch) watch->stop();  // the safety levels, after every correction move (language.md *SAFETY*)
  }
  end_ = servo_end(state_definition, actuator, false, unseen_landing(actuator, state_definition), true);
  return moves;
}

void Engine::Impl::Servo::prepare_confident(const ActuatorSlot& actuator, const State* state,
                                            const Vector6& tolerance) {
  if (asked_ != quantile_of_) {  // the quantile once per confidence, not per reading
    quantile_of_ = asked_;
    one_sided_z_ = two_sided_quantile(2.0 * asked_ - 1.0);
  }
  for (Condition& c : conditions_) {
    c.landing_variance = landing_variance(c, actuator, state);
    c.tolerance_along = channel_tolerance(c.unit, c.touched, tolerance);  // once a servo
  }
}

void Engine::Impl::Servo::read_conditions(const ActuatorSlot& actuator) {
  for (Condition& c : conditions_) {
    if (c.dropped) continue;
    const SensorInUse& in_use = sensors_in_use_[c.in_use];
    const SensorSlot& sensor = *c.sensor_slot;
    double reading = 0.0;
    if (c.fused()) {
      try {
        reading = condition_reading(c);
      } catch (const DeviceError& e) {  // out of range: the others go on, if there are others
        if (!drop_out(c.in_use, e)) throw;
        continue;
      }
    } else {
      reading = condition_reading(c);
    }
    const double error = c.condition->set_point - reading;  // §2.1
    c.met = std::abs(error) <= c.attribute->met_band;
    const double size = sensor.definition->size(c.condition->attribute, error);  // §2.2
    c.correction = servo_world_correction(*c.attribute, c.translating, size, in_use.X_world_sensor,
                                          actuator.X_world_actuator.translation());
    c.seen = size + c.moved_along;
    PairSlot& w = *in_use.pair;
    c.gain = w.channels->read(c.channel(), size, c.moved_along);
  }
}

bool Engine::Impl::Servo::decide_done(const Vector6& resolution) {
  bool all_done = true;
  for (std::size_t n = 0; n < conditions_.size(); ++n) {
    Condition& c = conditions_[n];
    if (!c.leads(n)) {  // a fused group moves and stops by its lead
      c.move.setZero();
      c.done = conditions_[c.lead].done;
      continue;
    }
    const SensorInUse& in_use = sensors_in_use_[c.in_use];
    const StateFilter& channels = *in_use.pair->channels;
    c.move = c.remaining * c.unit;  // to the posterior mean
    const int read = c.fused() ? fused_[static_cast<std::size_t>(c.group)].total_readings()
                               : channels.cycle_readings(c.channel());
    if (c.tolerance_along > 0.0) {
      c.done = read >= 2 && c.confidence >= asked_;
    } else {
      c.done = c.met || all_below(c.move, resolution, c.touched);
    }
    all_done = all_done && c.done;
  }
  return all_done;
}

Vector6 Engine::Impl::Servo::confident_move(const ActuatorSlot& actuator, const State* state,
                                            const Vector6& tolerance) {
  const Vector6 half_resolution = 0.5 * actuator.resolution;
  if (!orthogonal_) {
    // §6, dependent conditions: to the centre of the intersection of their tolerance boxes.
    const Vector6 centre = intersection_centre(actuator, state, tolerance);
    return all_below(centre, half_resolution, measured_) ? Vector6::Zero() : centre;
  }
  Vector6 D = Vector6::Zero();
  for (const Condition& c : conditions_) {
    if (c.done || all_below(c.move, half_resolution, c.touched)) continue;
    if (c.tolerance_along > 0.0) {
      // Inside the inner half of the band, not yet known to lie outside it (the mean within one
      // standard deviation of the stopped pose), or where a landing would leave it less sure than
      // it is: better read again where it stands.
      if (std::abs(c.remaining) <= std::max(0.5 * c.tolerance_along, c.sd)) continue;
      const double landed =
          within_probability(0.0, std::sqrt(c.sd * c.sd + c.landing_variance), c.tolerance_along);
      if (!(landed > c.confidence)) continue;
    }
    D += c.move;
  }
  return D;
}

bool Engine::Impl::Servo::futile_to_read_on(int iteration) {
  const int left = engine_.options.iteration_limit - iteration;
  for (const Condition& c : conditions_) {
    // Only once the mean is known to within half the band: before that more readings move it.
    if (c.done || !(c.tolerance_along > 0.0) || c.sd > 0.5 * c.tolerance_along) continue;
    if (readings_to_confidence(c) > left) return true;
  }
  return false;
}

void Engine::Impl::Servo::stop_short(const ActuatorSlot& actuator, const State* state,
                                     std::span<const ServoCondition> conditions, const Vector6& tolerance,
                                     int iteration, bool futile) {
  // Out of iterations. A condition without a tolerance that is not met is §5's fault; one short of
  // its confidence stops here and says so by the confidence alarm (servo_end), with the confidence
  // it reached: a noise the iteration limit cannot average away is a property of the cell that
  // `slp check` tells before the run, not a one-off fault (docs/model.md).
  for (const Condition& c : conditions_) {
    if (c.done || c.tolerance_along > 0.0) continue;
    not_converged(actuator, state, conditions, c.move, c.touched, tolerance, iteration,
                  futile ? "no move the actuator can make brings it nearer, and reading on cannot "
                           "change that"
                         : "the iteration limit");
  }
  end_ = servo_end(state, actuator, true, unseen_landing(actuator, state), true);
}

Vector6 Engine::Impl::Servo::unseen_landing(const ActuatorSlot& actuator, const State* state) const {
  // The share of the landing's noise in each component that the channels do not measure: a
  // channel measures the direction of its unit correction within the half (translation or turn) it
  // reads; the other half of a touched component, and what lies across that direction, no reading
  // sees.
  const Vector6 noise = landing_noise(actuator, state);
  Vector6 seen = Vector6::Zero();
  for (const Condition& c : conditions_) {
    const Eigen::Vector3d h = c.translating ? c.unit.head<3>() : c.unit.tail<3>();
    const double length_squared = h.squaredNorm();
    if (!(length_squared > 0.0)) continue;
    const int first = c.translating ? 0 : 3;
    for (int i = 0; i < 3; ++i) seen[first + i] = std::max(seen[first + i], h[i] * h[i] / length_squared);
  }
  Vector6 unseen = Vector6::Zero();
  for (int i = 0; i < 6; ++i) unseen[i] = noise[i] * (1.0 - std::min(seen[i], 1.0));
  return unseen;
}

ServoEnd Engine::Impl::Servo::servo_end(const State* state, const ActuatorSlot& actuator, bool at_limit,
                                        const Vector6& unseen, bool about_pose) {
  ServoEnd end;
  end.readings = readings_;
  Vector6 sd = Vector6::Constant(std::numeric_limits<double>::quiet_NaN());
  const Condition* worst = nullptr;
  for (const Condition& c : conditions_) {
    for (int i = 0; i < 6; ++i) {
      if (c.touched[i] == 0.0) continue;
      const double spread = about_pose ? std::hypot(c.remaining, c.sd) : c.sd;
      const double along = std::hypot(spread * c.unit[i], std::sqrt(unseen[i]));
      sd[i] = std::isnan(sd[i]) ? along : std::max(sd[i], along);
    }
    if (!(c.tolerance_along > 0.0)) continue;
    if (!worst || c.confidence < worst->confidence) worst = &c;
  }
  end.sd = sd;
  if (worst) end.confidence = worst->confidence;
  end.asked = asked_;
  if (at_limit && worst && worst->confidence < asked_) {
    int component = 0;
    for (int i = 0; i < 6; ++i) {
      if (worst->touched[i] != 0.0) {
        component = i;
        break;
      }
    }
    const std::string name = fmt::format("{} with {}", state ? state->name() : actuator.identity.name,
                                         worst->condition->sensor->name());
    engine_.raise_alarm(Alarm::Kind::confidence, name, component, worst->confidence, asked_,
                        engine_.options.iteration_limit);
  }
  return end;
}

}  // namespace slp
