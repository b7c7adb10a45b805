// The servo loop (model.md §5), several conditions (§6), the noise split (§9.5) with its alarms
// (§11), and long-term feedback (§10) after a servo at a state; feed-forward (§7) is feed_forward.cpp.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include <fmt/format.h>

#include "runtime/conditions.hpp"
#include "runtime/confidence.hpp"
#include "runtime/noise.hpp"
#include "runtime/servo.hpp"
#include "runtime/speed.hpp"
#include "runtime/world_correction.hpp"

namespace slp {
namespace {

std::string describe(const ServoCondition& condition) {
  return fmt::format("{:g} IN {} OF {}", condition.set_point,
                     condition.sensor->attribute(condition.attribute).name, condition.sensor->name());
}

std::string describe_all(std::span<const ServoCondition> conditions) {
  std::string text;
  for (std::size_t n = 0; n < conditions.size(); ++n) {
    if (n > 0) text += " AND ";
    text += describe(conditions[n]);
  }
  return text;
}

std::string pair_name(const State* state, const Actuator& actuator) {
  return state ? fmt::format("state `{}`", state->name()) : fmt::format("actuator `{}`", actuator.name());
}

std::string format_vector(const Vector6& v) {
  return fmt::format("({:.4g}, {:.4g}, {:.4g}, {:.4g}, {:.4g}, {:.4g})", v[0], v[1], v[2], v[3], v[4], v[5]);
}

bool all_below(const Vector6& move, const Vector6& limit, const Vector6& measured) {
  for (int i = 0; i < 6; ++i) {
    if (measured[i] != 0.0 && !(std::abs(move[i]) < limit[i])) return false;
  }
  return true;
}

// Rescales the components of `values` that `weights` selects so that weights · values = target
// (evenly when they are all zero): a channel's variance put back into a six-vector of variances.
void rescale_along(Vector6& values, const Vector6& weights, double target) {
  const double now = weights.dot(values);
  const double total = weights.sum();
  if (!(total > 0.0)) return;
  for (int i = 0; i < 6; ++i) {
    if (weights[i] == 0.0) continue;
    values[i] = now > 0.0 ? values[i] * target / now : target / total;
  }
}

}  // namespace

const double prior_gate = 1.0;

// c of model.md §2 for the current reading. A translating attribute (q = 0) moves by
// R_world_sensor · (m p) wherever the point is; the general case goes through the change of frame.
Vector6 servo_world_correction(const Attribute& attribute, bool translating, double size,
                               const Eigen::Isometry3d& X_world_sensor,
                               const Eigen::Vector3d& p_world_point) {
  Vector6 c;
  if (translating) {
    c.head<3>() = X_world_sensor.linear() * (size * attribute.correction.p);
    c.tail<3>().setZero();
    return c;
  }
  const Correction w = world_correction(attribute.correction, size, X_world_sensor, p_world_point);
  c << w.translation, w.rotation;
  return c;
}

Correction Engine::Impl::Servo::run(ActuatorSlot& actuator, StateSlot* state,
                                    std::span<const ServoCondition> conditions, double speed_in, Span span,
                                    const MotionGuard* watch) {
  engine_.ensure_pose(actuator);
  set_up(actuator, state, conditions, span);
  const double started_s = engine_.now_s();
  // The state filter stops by confidence, and its last reading is at the stopped pose; the
  // published weightings stop as §5 says.
  const int moves = engine_.uses_state_filter() ? iterate_confident(actuator, state, conditions, watch)
                                                : iterate(actuator, state, conditions, watch);
  return finish(actuator, state, moves, engine_.now_s() - started_s, speed_in, span);
}

double Engine::Impl::Servo::asked_confidence(std::span<const ServoCondition> conditions) const {
  std::optional<double> asked;
  for (const ServoCondition& c : conditions) {
    if (c.confidence) asked = std::max(asked.value_or(0.0), *c.confidence);
  }
  return asked.value_or(engine_.options.confidence);
}

void Engine::Impl::Servo::set_up(ActuatorSlot& actuator, StateSlot* state,
                                 std::span<const ServoCondition> conditions, Span span) {
  // The conditions, their sensors and the sensors' pairs; then the start of each pair's cycle.
  conditions_.clear();
  sensors_in_use_.clear();
  asked_ = asked_confidence(conditions);
  for (const ServoCondition& condition : conditions) {
    if (!condition.sensor) {
      throw ServoError(ServoError::Kind::invalid_request, "a servo condition names no sensor");
    }
    SensorSlot& sensor = engine_.sensor_slot(*condition.sensor);
    if (condition.attribute >= condition.sensor->attributes().size()) {
      throw ServoError(ServoError::Kind::invalid_request,
                       fmt::format("sensor `{}` has no attribute number {}", condition.sensor->name(),
                                   condition.attribute + 1));
    }
    if (!sensor.relates(actuator)) {
      throw ServoError(
          ServoError::Kind::not_applicable,
          fmt::format("sensor `{}` cannot servo actuator `{}`: the installed task relates them by no "
                      "block (condition {})",
                      condition.sensor->name(), actuator.identity.name, describe(condition)));
    }
    std::optional<std::size_t> in_use;
    for (std::size_t n = 0; n < sensors_in_use_.size(); ++n) {
      if (sensors_in_use_[n].sensor_slot == &sensor) in_use = n;
    }
    if (!in_use) {
      SensorInUse reading;
      reading.sensor_slot = &sensor;
      reading.X_actuator_sensor = sensor.is_static ? nullptr : &*sensor.X_actuator_sensor[actuator.index];
      reading.X_world_sensor = engine_.X_world_sensor(sensor, actuator);
      reading.pair = &engine_.make_pair(state, actuator, sensor, reading.X_world_sensor);
      in_use = sensors_in_use_.size();
      sensors_in_use_.push_back(reading);
    }
    Condition c;
    c.condition = &condition;
    c.sensor_slot = &sensor;
    c.in_use = *in_use;
    c.attribute = &condition.sensor->attribute(condition.attribute);
    c.translating = c.attribute->correction.q.isZero(0.0);
    c.unit = servo_world_correction(*c.attribute, c.translating, 1.0, sensors_in_use_[*in_use].X_world_sensor,
                                    actuator.X_world_actuator.translation());
    c.touched = touched_components(c.unit);
    conditions_.push_back(c);
    engine_.tell(SimulationCall::set_point(condition.sensor->name(), c.attribute->name, condition.set_point));
  }

  const State* state_definition = state ? state->state : nullptr;
  measured_.setZero();
  end_ = ServoEnd{};
  for (SensorInUse& in_use : sensors_in_use_) {
    PairSlot& pair = *in_use.pair;
    pair.actuator = actuator.definition;
    const SensorSlot& sensor = *in_use.sensor_slot;
    // H: every attribute this servo uses of the sensor (model.md §2).
    for (const Condition& c : conditions_) {
      if (c.in_use == index_of(in_use)) in_use.H = in_use.H.cwiseMax(c.touched);
    }
    if (engine_.uses_state_filter()) {
      begin_filter_cycle(in_use, actuator, state_definition, span.begins);
    } else {
      in_use.gain =
          engine_.begin_pair_cycle(pair, state_definition, sensor, actuator, in_use.X_world_sensor, in_use.H);
    }
    pair.moves.clear();
    pair.readings.clear();
    in_use.moved.setZero();
    measured_ = measured_.cwiseMax(in_use.H);
  }

  orthogonal_ = true;
  if (conditions_.size() > 1) {
    scratch_unit_.clear();
    for (const Condition& c : conditions_) scratch_unit_.push_back(c.unit);
    orthogonal_ = pairwise_orthogonal(scratch_unit_);
  }
}

int Engine::Impl::Servo::iterate(ActuatorSlot& actuator, StateSlot* state,
                                 std::span<const ServoCondition> conditions, const MotionGuard* watch) {
  // The loop of model.md §5: read, correct, weight, move; returns the number of moves.
  const Vector6 tolerance = state ? state->state->tolerance() : Vector6::Zero();
  const Vector6& resolution = actuator.resolution;
  const State* state_definition = state ? state->state : nullptr;
  int moves = 0;
  readings_ = 0;
  for (;;) {
    engine_.check_stop();  // every iteration (its readings and its move check again)
    read_sensors(actuator);
    ++readings_;
    end_.readings = readings_;
    bool all_met = true;
    for (Condition& c : conditions_) {
      const SensorInUse& in_use = sensors_in_use_[c.in_use];
      const SensorSlot& sensor = *c.sensor_slot;
      const double reading = condition_reading(c);
      const double error = c.condition->set_point - reading;  // §2.1
      c.met = std::abs(error) <= c.attribute->met_band;       // §5: the met-band (0: exactly)
      all_met = all_met && c.met;
      const double size = sensor.definition->size(c.condition->attribute, error);  // §2.2
      c.correction = servo_world_correction(*c.attribute, c.translating, size, in_use.X_world_sensor,
                                            actuator.X_world_actuator.translation());
      if (PairSlot& w = *in_use.pair; w.channels) {
        // The state filter: this reading is news; one gain for the whole correction (rigid).
        c.gain = w.channels->read(c.channel(), size, c.moved_along);
        c.move = c.gain * c.correction;
      } else {
        c.move = in_use.gain.cwiseProduct(c.correction);  // D = K ⊙ c
      }
    }
    if (!engine_.uses_state_filter()) record_readings();
    if (all_met) break;  // condition achieved

    Vector6 D = Vector6::Zero();
    if (orthogonal_) {
      // §6, independent conditions: one motion by the sum of the weighted corrections of those not
      // yet met, within tolerance or below resolution (for one condition this is §5 exactly).
      bool all_done = true;
      for (const Condition& c : conditions_) {
        if (c.met || all_below(c.move, tolerance, c.touched) || all_below(c.move, resolution, c.touched))
          continue;
        all_done = false;
        D += c.move;
      }
      if (all_done) break;
    } else {
      // §6, dependent conditions: to the centre of the intersection of their tolerance boxes.
      D = intersection_centre(actuator, state_definition, tolerance);
      if (all_below(D, tolerance, measured_) || all_below(D, resolution, measured_)) break;
    }

    if (++moves > engine_.options.iteration_limit) {
      std::string outside;
      for (int i = 0; i < 6; ++i) {
        if (measured_[i] != 0.0 && !(std::abs(D[i]) < tolerance[i])) {
          outside +=
              fmt::format("{}{}", outside.empty() ? "" : ", ", component_names[static_cast<std::size_t>(i)]);
        }
      }
      throw ServoError(
          ServoError::Kind::not_converged,
          fmt::format("servo did not converge: `{}` at {} on {} still needed a move of {} (outside "
                      "tolerance in {}) after {} iterations (the iteration limit)",
                      actuator.identity.name, pair_name(state_definition, *actuator.definition),
                      describe_all(conditions), format_vector(D), outside, engine_.options.iteration_limit));
    }
    correct_by(actuator, D);
    if (watch) watch->stop();  // the safety levels, after every correction move (language.md *SAFETY*)
  }
  return moves;
}

Vector6 Engine::Impl::Servo::landing_noise(const ActuatorSlot& actuator, const State* state) const {
  if (engine_.options.weighting == Weighting::oracle && state && !conditions_.empty()) {
    const SensorSlot& sensor = *conditions_.front().sensor_slot;
    if (const auto t = engine_.true_noise(state, *sensor.definition, actuator)) return t->actuator;
  }
  return actuator.noise;
}

void Engine::Impl::Servo::read_sensors(const ActuatorSlot& actuator) {
  for (SensorInUse& in_use : sensors_in_use_) {
    engine_.read_checked(*in_use.sensor_slot, in_use.reply);
    if (in_use.X_actuator_sensor)
      in_use.X_world_sensor = actuator.X_world_actuator * *in_use.X_actuator_sensor;
  }
}

void Engine::Impl::Servo::correct_by(ActuatorSlot& actuator, const Vector6& D) {
  engine_.command(actuator, ActuatorRequest::move_by(actuator.identity.address, Correction(D)));
  actuator.X_world_actuator =
      motion_at(Correction(D), actuator.X_world_actuator.translation()) * actuator.X_world_actuator;
  for (SensorInUse& in_use : sensors_in_use_) {
    const Vector6 move = in_use.H.cwiseProduct(D);
    in_use.pair->moves.push_back(move);  // record D_j
    in_use.moved += move;
  }
  for (Condition& c : conditions_) {
    const double unit_squared = c.unit.squaredNorm();
    if (unit_squared > 0.0) c.moved_along += c.unit.dot(D) / unit_squared;
  }
}

Vector6 Engine::Impl::Servo::intersection_centre(const ActuatorSlot& actuator, const State* state,
                                                 const Vector6& tolerance) {
  scratch_moves_.clear();
  scratch_touched_.clear();
  for (const Condition& c : conditions_) {
    scratch_moves_.push_back(c.move);
    scratch_touched_.push_back(c.touched);
  }
  const BoxIntersection box = intersect_tolerance_boxes(scratch_moves_, scratch_touched_, tolerance);
  if (!box.meets) {
    const int i = box.component;
    throw ServoError(
        ServoError::Kind::conflicting_conditions,
        fmt::format("the conditions {} and {} cannot be met together within tolerance at {}: in {} they "
                    "ask for places {:.4g} apart, more than twice the tolerance {:g}",
                    describe(*conditions_[box.lowest].condition),
                    describe(*conditions_[box.highest].condition), pair_name(state, *actuator.definition),
                    component_names[static_cast<std::size_t>(i)], box.spread, tolerance[i]));
  }
  return box.centre;
}

double Engine::Impl::Servo::landing_variance(const Condition& c, const ActuatorSlot& actuator,
                                             const State* state) const {
  const Vector6 actuator_noise = landing_noise(actuator, state);
  const Vector6 h = channel_direction(c.unit, c.translating);
  const Vector6 h_squared = h.cwiseProduct(h);
  return h_squared.dot(actuator_noise);
}

double Engine::Impl::Servo::readings_to_confidence(const Condition& c) const {
  // More readings in place shrink the spread as v / n (a flat prior: what the readings alone say);
  // the mean stays. To be within the band with confidence C the spread must fall to
  // (A − |m|) / z, z the one-sided quantile of C.
  const double margin = c.tolerance_along - std::abs(c.remaining);
  if (!(margin > 0.0)) return std::numeric_limits<double>::infinity();
  const SensorInUse& in_use = sensors_in_use_[c.in_use];
  const StateFilter& channels = *in_use.pair->channels;
  const double v = channels.state(c.channel()).noise.reading;
  const double variance = c.sd * c.sd;
  if (!(variance > 0.0) || !(v > 0.0)) return 0.0;
  const double z = one_sided_z_;
  const double needed = v * z * z / (margin * margin);
  const double taken = v / variance;  // the readings' worth of what is known now
  return std::max(needed - taken, 0.0);
}

void Engine::Impl::Servo::assess() {
  for (Condition& c : conditions_) {
    const SensorInUse& in_use = sensors_in_use_[c.in_use];
    const StateFilter& channels = *in_use.pair->channels;
    const int channel = c.channel();
    const StateFilter::Remaining r = channels.remaining(channel, c.moved_along, prior_gate);
    c.remaining = r.mean;
    c.sd = r.sd;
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
  const Vector6& resolution = actuator.resolution;
  const Vector6 half_resolution = 0.5 * resolution;
  const State* state_definition = state ? state->state : nullptr;
  const double asked = asked_;
  if (asked != quantile_of_) {  // the quantile once per confidence, not per reading
    quantile_of_ = asked;
    one_sided_z_ = two_sided_quantile(2.0 * asked - 1.0);
  }
  for (Condition& c : conditions_) {
    c.landing_variance = landing_variance(c, actuator, state_definition);
    c.tolerance_along = channel_tolerance(c.unit, c.touched, tolerance);  // once a servo
  }
  int moves = 0;
  readings_ = 0;
  for (int iteration = 0;; ++iteration) {
    engine_.check_stop();
    read_sensors(actuator);
    ++readings_;
    for (Condition& c : conditions_) {
      const SensorInUse& in_use = sensors_in_use_[c.in_use];
      const SensorSlot& sensor = *c.sensor_slot;
      const double error = c.condition->set_point - condition_reading(c);  // §2.1
      c.met = std::abs(error) <= c.attribute->met_band;
      const double size = sensor.definition->size(c.condition->attribute, error);  // §2.2
      c.correction = servo_world_correction(*c.attribute, c.translating, size, in_use.X_world_sensor,
                                            actuator.X_world_actuator.translation());
      PairSlot& w = *in_use.pair;
      c.gain = w.channels->read(c.channel(), size, c.moved_along);
    }
    assess();
    bool all_done = true;
    for (Condition& c : conditions_) {
      const SensorInUse& in_use = sensors_in_use_[c.in_use];
      const StateFilter& channels = *in_use.pair->channels;
      c.move = c.remaining * c.unit;  // to the posterior mean
      if (c.tolerance_along > 0.0) {
        c.done = channels.cycle_readings(c.channel()) >= 2 && c.confidence >= asked;
      } else {
        c.done = c.met || all_below(c.move, resolution, c.touched);
      }
      all_done = all_done && c.done;
    }
    if (all_done) break;

    Vector6 D = Vector6::Zero();
    if (orthogonal_) {
      for (const Condition& c : conditions_) {
        if (c.done || all_below(c.move, half_resolution, c.touched)) continue;
        if (c.tolerance_along > 0.0) {
          // Inside the inner half of the band, not yet known to lie outside it (the mean within one
          // standard deviation of the stopped pose), or where a landing would leave it less sure
          // than it is: better read again where it stands.
          if (std::abs(c.remaining) <= std::max(0.5 * c.tolerance_along, c.sd)) continue;
          const double landed =
              within_probability(0.0, std::sqrt(c.sd * c.sd + c.landing_variance), c.tolerance_along);
          if (!(landed > c.confidence)) continue;
        }
        D += c.move;
      }
    } else {
      // §6, dependent conditions: to the centre of the intersection of their tolerance boxes.
      const Vector6 centre = intersection_centre(actuator, state_definition, tolerance);
      if (!all_below(centre, half_resolution, measured_)) D = centre;
    }

    // Reading on in place cannot reach the confidence within the iterations left (the mean is too
    // near the band's edge, or outside it where no move helps): stop now, as at the limit.
    bool futile = false;
    if (D.isZero(0.0)) {
      const int left = engine_.options.iteration_limit - iteration;
      for (const Condition& c : conditions_) {
        // Only once the mean is known to within half the band: before that more readings move it.
        if (c.done || !(c.tolerance_along > 0.0) || c.sd > 0.5 * c.tolerance_along) continue;
        if (readings_to_confidence(c) > left) futile = true;
      }
    }
    if (futile || iteration >= engine_.options.iteration_limit) {
      // Out of iterations. A condition without a tolerance that is not met is §5's fault; one short
      // of its confidence stops here and says so by the confidence alarm (servo_end), with the
      // confidence it reached: a noise the iteration limit cannot average away is a property of the
      // cell that `slp check` tells before the run, not a one-off fault (docs/model.md).
      for (const Condition& c : conditions_) {
        if (c.done || c.tolerance_along > 0.0) continue;
        std::string outside;
        for (int i = 0; i < 6; ++i) {
          if (c.touched[i] != 0.0 && !(std::abs(c.move[i]) < tolerance[i])) {
            outside += fmt::format("{}{}", outside.empty() ? "" : ", ",
                                   component_names[static_cast<std::size_t>(i)]);
          }
        }
        throw ServoError(
            ServoError::Kind::not_converged,
            fmt::format("servo did not converge: `{}` at {} on {} still needed a move of {} (outside "
                        "tolerance in {}) after {} iterations ({})",
                        actuator.identity.name, pair_name(state_definition, *actuator.definition),
                        describe_all(conditions), format_vector(c.move), outside, iteration,
                        futile ? "no move the actuator can make brings it nearer, and reading on cannot "
                                 "change that"
                               : "the iteration limit"));
      }
      end_ = servo_end(state_definition, actuator, true, unseen_landing(actuator, state_definition));
      return moves;
    }
    if (D.isZero(0.0)) continue;  // read again in place
    ++moves;
    correct_by(actuator, D);
    for (const Condition& c : conditions_) {
      // Where the arm landed is known only to its repeatability and resolution.
      const SensorInUse& in_use = sensors_in_use_[c.in_use];
      in_use.pair->channels->widen(c.channel(), c.landing_variance);
    }
    if (watch) watch->stop();  // the safety levels, after every correction move (language.md *SAFETY*)
  }
  end_ = servo_end(state_definition, actuator, false, unseen_landing(actuator, state_definition));
  return moves;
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
                                        const Vector6& unseen) {
  ServoEnd end;
  end.readings = readings_;
  Vector6 sd = Vector6::Constant(std::numeric_limits<double>::quiet_NaN());
  const Condition* worst = nullptr;
  for (const Condition& c : conditions_) {
    for (int i = 0; i < 6; ++i) {
      if (c.touched[i] == 0.0) continue;
      const double along = std::hypot(c.sd * c.unit[i], std::sqrt(unseen[i]));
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

Correction Engine::Impl::Servo::finish(ActuatorSlot& actuator, StateSlot* state, int moves,
                                       double servo_time_s, double speed_in, Span span) {
  // The end of the cycle: the filter's level, drift and noises, or as published §8 P⁺, §9 the
  // noises, §9.5 the split, §11 the alarms; then the records.
  Vector6 found = Vector6::Zero();
  if (engine_.uses_state_filter()) {
    // The estimate's move is the filter's (its level and drift), and the noises are its own; the
    // published split of §9.5 does not apply.
    for (const SensorInUse& in_use : sensors_in_use_) {
      if (span.ends) {
        found += end_filter_cycle(in_use);
      } else {
        keep_filter_cycle(in_use);  // a line's node: the cycle goes on at the next
      }
      if (state) state->last_pair = in_use.pair;
      engine_.record_cycle(*in_use.pair, actuator, moves, servo_time_s, speed_in, end_);
    }
    return Correction(found);
  }
  // What the servo found, for the long-term feedback: in each component a sensor measured, the mean
  // of the readings referred to the start (x̂), not the moves: with K < 1 the moves are a fraction of
  // the error, and none at all once K ⊙ c falls within tolerance. The servo moves in no other
  // component (K is 0 there), so nothing was found there.
  Vector6 covered = Vector6::Zero();
  for (const SensorInUse& in_use : sensors_in_use_) {
    PairSlot& w = *in_use.pair;
    Vector6 start_error = Vector6::Zero();
    for (const Vector6& y : w.readings) start_error += y;
    if (!w.readings.empty()) start_error /= static_cast<double>(w.readings.size());
    for (int i = 0; i < 6; ++i) {
      if (in_use.H[i] != 0.0 && covered[i] == 0.0 && !w.readings.empty()) {
        found[i] = start_error[i];
        covered[i] = 1.0;
      }
    }
    const CycleEstimate estimate = in_use.pair->filter.end_cycle(w.moves);
    engine_.split_noise(*in_use.pair, estimate, in_use.X_world_sensor);
    if (state) state->last_pair = in_use.pair;
    engine_.record_cycle(*in_use.pair, actuator, moves, servo_time_s, speed_in, end_);
  }
  return Correction(found);
}

Vector6 Engine::Impl::Servo::mean_system_error(const State& state) const {
  Vector6 r_hat = Vector6::Zero();
  Vector6 covered = Vector6::Zero();
  for (const SensorInUse& in_use : sensors_in_use_) {
    const ServoPair& pair = *in_use.pair;
    if (pair.state != &state) continue;
    for (int i = 0; i < 6; ++i) {
      if (in_use.H[i] != 0.0 && covered[i] == 0.0) {
        r_hat[i] = pair.filter.mean_system_error()[i];
        covered[i] = 1.0;
      }
    }
  }
  return r_hat;
}

void Engine::Impl::Servo::record_readings() {
  // y = the correction each pair's conditions ask for now (their mean where several constrain a
  // component) plus the moves made so far: an estimate of the error at the start of the cycle.
  for (SensorInUse& in_use : sensors_in_use_) {
    Vector6 sum = Vector6::Zero();
    Vector6 count = Vector6::Zero();
    for (const Condition& c : conditions_) {
      if (c.in_use != index_of(in_use)) continue;
      sum += c.touched.cwiseProduct(c.correction);
      count += c.touched;
    }
    const Vector6 y =
        in_use.H.cwiseProduct(sum.cwiseQuotient(count.cwiseMax(Vector6::Ones())) + in_use.moved);
    in_use.pair->readings.push_back(y);
  }
}

ChannelNoise Engine::Impl::Servo::channel_noise(const Condition& c, const ActuatorSlot& actuator,
                                                const State* state, bool truth) {
  // What the channel measures of a world correction: the turn about the attribute's axis (a
  // turning attribute) or the translation along its direction (a translating one), so that
  // h · unit = 1 (docs/model.md, "The state filter").
  const Vector6 h = channel_direction(c.unit, c.translating);
  const SensorSlot& sensor = *c.sensor_slot;
  Vector6 part = state ? engine_.state_slot(*state).noise : actuator.noise;
  Vector6 sensor_noise = sensor.noise;
  Vector6 actuator_noise = actuator.noise;
  if (const auto t = truth ? engine_.true_noise(state, *sensor.definition, actuator) : std::nullopt) {
    part = state ? t->system_variance : t->actuator;
    sensor_noise = t->measurement;
    actuator_noise = t->actuator;
  }
  // The sensor's noise along the attribute, in its own frame (as the simulator adds it), the
  // actuator's along h for a dynamic sensor (§8), and the rounding of a ranged reading to whole
  // units (a uniform error of one unit's move).
  const Eigen::Vector3d axis = c.translating ? c.attribute->correction.p : c.attribute->correction.q;
  const Eigen::Vector3d sensor_half = c.translating ? sensor_noise.head<3>() : sensor_noise.tail<3>();
  double reading = axis.cwiseProduct(axis).dot(sensor_half);
  if (!sensor.is_static) reading += h.cwiseProduct(h).dot(actuator_noise);
  if (c.attribute->range) {
    const double unit_move = sensor.definition->size(c.condition->attribute, 1.0) -
                             sensor.definition->size(c.condition->attribute, 0.0);
    reading += unit_move * unit_move / 12.0;
  }
  return ChannelNoise{h.cwiseProduct(h).dot(part), reading};
}

void Engine::Impl::Servo::begin_filter_cycle(const SensorInUse& in_use, const ActuatorSlot& actuator,
                                             const State* state, bool begins) {
  PairSlot& w = *in_use.pair;
  const SensorSlot& sensor = *in_use.sensor_slot;
  if (!w.channels) {
    w.channels.emplace(static_cast<int>(sensor.definition->attributes().size()),
                       engine_.filter_settings(state != nullptr));
    w.moved_along.assign(sensor.definition->attributes().size(), 0.0);
  }
  if (!begins) {
    // A line's later node: the cycle the first node began goes on, with the moves made so far.
    for (Condition& c : conditions_) {
      if (c.in_use != index_of(in_use)) continue;
      const int channel = c.channel();
      if (!w.channels->started(channel)) {
        throw ServoError(ServoError::Kind::invalid_request,
                         "a straight line's node servos on an attribute its first node did not");
      }
      c.moved_along = w.moved_along[static_cast<std::size_t>(channel)];
      // The step to this node moved the arm with its repeatability (the oracle: the true one).
      Vector6 actuator_noise = actuator.noise;
      if (engine_.options.weighting == Weighting::oracle && state) {
        if (const auto t = engine_.true_noise(state, *sensor.definition, actuator))
          actuator_noise = t->actuator;
      }
      const Vector6 h = channel_direction(c.unit, c.translating);
      const Vector6 h_squared = h.cwiseProduct(h);
      w.channels->widen(channel, h_squared.dot(actuator_noise));
      c.gain = w.channels->next_gain(channel);
    }
    return;
  }
  const bool oracle = engine_.options.weighting == Weighting::oracle;
  const bool learn_level = engine_.options.feedback == FeedbackMode::default_mode && state != nullptr;
  for (Condition& c : conditions_) {
    if (c.in_use != index_of(in_use)) continue;
    const int channel = c.channel();
    if (!w.channels->started(channel)) {
      // The level's prior about the taught value: estimated from the cycles (0, the taught value,
      // until an offset is significant). Without long-term feedback the taught value is all there
      // is. Before any state (an actuator's pair) the arm's pose is as uncertain as its own noise,
      // once more (as §5's pair starts with P⁺ = u): the first gain is 2u / (2u + v).
      const ChannelNoise prior = channel_noise(c, actuator, state, oracle);
      std::optional<double> level_variance;
      if (!learn_level) level_variance = state ? 0.0 : prior.part_scatter;
      // The oracle knows the part's true offset and drift (a mistaught location, a mistaught
      // pallet pitch): their squares along the channel are the level's and the drift's prior
      // variances (0 when there is none); the others estimate them.
      std::optional<double> drift_variance;
      const auto known =
          oracle && state ? engine_.true_noise(state, *sensor.definition, actuator) : std::nullopt;
      if (known) {
        const TrueNoise& t = *known;
        const Vector6 along = channel_direction(c.unit, c.translating);
        const double drift = along.dot(t.system_mean);
        drift_variance = drift * drift;
        if (learn_level) {
          const double offset = along.dot(t.offset);
          level_variance = offset * offset;
        }
      }
      w.channels->start_channel(channel, prior, level_variance, drift_variance);
      if (known) w.told = known;
    } else if (oracle && state && learn_level && w.told) {
      // The oracle is told of every change the program made to the truth since (SIMULATE OFFSET,
      // a drift): its levels start again with the truth's remaining offset.
      const auto known = engine_.true_noise(state, *sensor.definition, actuator);
      if (known && (known->offset != w.told->offset || known->system_mean != w.told->system_mean)) {
        engine_.restart_levels(*w.state_slot, actuator, std::nullopt);
      }
    }
    ChannelNoise truth;
    if (oracle) truth = channel_noise(c, actuator, state, true);
    c.gain = w.channels->begin_cycle(channel, oracle ? &truth : nullptr);
    c.moved_along = 0.0;
  }
}

double Engine::Impl::Servo::condition_reading(const Condition& c) const {
  const SensorInUse& in_use = sensors_in_use_[c.in_use];
  const double reading = in_use.reply.values[c.condition->attribute];
  // §11, range: a reading at the edge of the field of view must not be chased.
  if (c.attribute->range) {
    const SensorSlot& sensor = *c.sensor_slot;
    check_reading_range(sensor.identity, c.attribute->name, reading, c.attribute->range->low,
                        c.attribute->range->high);
  }
  return reading;
}

void Engine::Impl::Servo::keep_filter_cycle(const SensorInUse& in_use) {
  PairSlot& w = *in_use.pair;
  for (const Condition& c : conditions_) {
    if (c.in_use != index_of(in_use)) continue;
    w.moved_along[c.condition->attribute] = c.moved_along;
  }
}

void Engine::Impl::Servo::keep_channel_noise(const Condition& c, const ChannelNoise& estimate) {
  // The channel's v less what the actuator and the rounding add is the sensor's noise along the
  // attribute (in the sensor's frame); its U is the state's along the correction (world frame).
  // Kept in the sensor's and the state's estimates, the alarms of §11 watch them, the learned
  // model keeps them, and a new pair of the sensor or the state starts from them.
  const SensorInUse& in_use = sensors_in_use_[c.in_use];
  const PairSlot& w = *in_use.pair;
  SensorSlot& sensor = *c.sensor_slot;
  const ActuatorSlot& actuator = engine_.actuator_slot(*w.actuator);
  StateSlot* state = w.state_slot;
  const ChannelNoise now = channel_noise(c, actuator, state ? state->state : nullptr, false);
  const Eigen::Vector3d& axis = c.translating ? c.attribute->correction.p : c.attribute->correction.q;
  Vector6 axis_squared = Vector6::Zero();
  if (c.translating) {
    axis_squared.head<3>() = axis.cwiseProduct(axis);
  } else {
    axis_squared.tail<3>() = axis.cwiseProduct(axis);
  }
  const double others = now.reading - axis_squared.dot(sensor.noise);
  rescale_along(sensor.noise, axis_squared, std::max(estimate.reading - others, 0.0));
  const double factor = engine_.options.alarm_factor;
  sensor.watch.check(sensor.noise, factor, [&](int i) {
    engine_.raise_alarm(Alarm::Kind::sensor, sensor.definition->name(), i, sensor.noise[i],
                        sensor.watch.initial()[i]);
  });
  if (!state) return;
  const Vector6 h = channel_direction(c.unit, c.translating);
  const Vector6 h_squared = h.cwiseProduct(h);
  rescale_along(state->noise, h_squared, estimate.part_scatter);
  state->watch.check(state->noise, factor, [&](int i) {
    engine_.raise_alarm(Alarm::Kind::state, state->state->name(), i, state->noise[i],
                        state->watch.initial()[i]);
  });
}

Vector6 Engine::Impl::Servo::end_filter_cycle(const SensorInUse& in_use) {
  // Each channel's move of the estimate along its unit correction.
  PairSlot& w = *in_use.pair;
  Vector6 moved = Vector6::Zero();
  for (const Condition& c : conditions_) {
    if (c.in_use != index_of(in_use)) continue;
    const int channel = c.channel();
    moved += w.channels->end_cycle(channel) * c.unit;
    if (engine_.options.weighting != Weighting::oracle)
      keep_channel_noise(c, w.channels->state(channel).noise);
  }
  show_filter_cycle(in_use);
  return moved;
}

void Engine::Impl::Servo::show_filter_cycle(const SensorInUse& in_use) {
  // The world view of the channels for the records: K and the noises where the correction moves,
  // P (the level's variance) there too; nothing is claimed in the components no channel moves
  // (confidence 1). The speed uses P_m; the records show the variance the cycles leave on the level
  // (StateFilter::reported_level_variance).
  const PairSlot& w = *in_use.pair;
  Vector6 H = Vector6::Zero(), K = Vector6::Zero(), P = Vector6::Zero(), u = Vector6::Zero(),
          v = Vector6::Zero(), reported_P = Vector6::Zero();
  for (const Condition& c : conditions_) {
    if (c.in_use != index_of(in_use)) continue;
    const int channel = c.channel();
    const ChannelState& channel_state = w.channels->state(channel);
    const Vector6 unit_squared = c.unit.cwiseProduct(c.unit);
    for (int i = 0; i < 6; ++i) {
      if (c.touched[i] == 0.0) continue;
      H[i] = 1.0;
      K[i] = w.channels->first_gain(channel);
      P[i] = unit_squared[i] * channel_state.covariance(0, 0);
      reported_P[i] = unit_squared[i] * w.channels->reported_level_variance(channel);
      u[i] = unit_squared[i] * channel_state.noise.part_scatter;
      v[i] = unit_squared[i] * channel_state.noise.reading;
    }
  }
  in_use.pair->filter.show(H, K, P, u, v, reported_P);
}

}  // namespace slp
