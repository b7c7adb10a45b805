// The servo (model.md §5): its set-up, §5's loop with several conditions (§6), its end (the state
// filter's cycle, or §8–§9.5 with the alarms of §11) and the state filter's side of it. The stop by
// confidence is servo_confident.cpp, feed-forward (§7) feed_forward.cpp.

#include <algorithm>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "runtime/conditions.hpp"
#include "runtime/servo.hpp"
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

// `x y` for a mask (docs/definitions.md, `mask`).
std::string mask_components(const Vector6& mask) {
  std::string text;
  for (int i = 0; i < 6; ++i) {
    if (mask[i] == 0.0) continue;
    if (!text.empty()) text += ' ';
    text += component_names[static_cast<std::size_t>(i)];
  }
  return text;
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

// c of model.md §2 for the current reading. A translating attribute (q = 0) moves by
// R_world_sensor · (m p) wherever the point is; the general case goes through the change of frame.
Vector6 servo_world_correction(const Attribute& attribute, bool translating, double size,
                               const Eigen::Isometry3d& X_world_sensor,
                               const Eigen::Vector3d& p_world_point) {
  Vector6 c;
  if (translating) {
    c.head<3>() = X_world_sensor.linear() * (size * attribute.correction.p);
    c.tail<3>().setZero();
  } else {
    const Correction w = world_correction(attribute.correction, size, X_world_sensor, p_world_point);
    c << w.translation, w.rotation;
  }
  return attribute.mask ? masked(attribute, c) : c;
}

Vector6 servo_channel_direction(const Attribute& attribute, bool translating,
                                const Eigen::Isometry3d& X_world_sensor,
                                const Eigen::Vector3d& p_world_point) {
  if (!attribute.mask)
    return channel_direction(
        servo_world_correction(attribute, translating, 1.0, X_world_sensor, p_world_point), translating);
  Attribute whole = attribute;
  whole.mask.reset();
  return channel_direction(servo_world_correction(whole, translating, 1.0, X_world_sensor, p_world_point),
                           translating);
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

void Engine::Impl::Servo::aim(Condition& c, const Eigen::Isometry3d& X_world_sensor,
                              const Eigen::Vector3d& p_world_point) const {
  c.translating = c.attribute->correction.q.isZero(0.0);
  c.unit = servo_world_correction(*c.attribute, c.translating, 1.0, X_world_sensor, p_world_point);
  c.along = c.attribute->mask
                ? servo_channel_direction(*c.attribute, c.translating, X_world_sensor, p_world_point)
                : channel_direction(c.unit, c.translating);
  c.touched = touched_components(c.unit);
}

void Engine::Impl::Servo::refuse_masked_away(const ServoCondition& condition, const SensorSlot& sensor,
                                             const ActuatorSlot& actuator, const StateSlot* state) const {
  const Attribute& attribute = condition.sensor->attribute(condition.attribute);
  if (!attribute.mask) return;
  // docs/definitions.md, `mask`: a mask that keeps nothing of what the attribute measures here
  // leaves the servo nothing to do; refused before any pair is begun.
  const bool translating = attribute.correction.q.isZero(0.0);
  const Eigen::Isometry3d X = engine_.X_world_sensor(sensor, actuator);
  if (!servo_world_correction(attribute, translating, 1.0, X, actuator.X_world_actuator.translation())
           .isZero(0.0))
    return;
  Attribute whole = attribute;
  whole.mask.reset();
  const Vector6 along =
      servo_world_correction(whole, translating, 1.0, X, actuator.X_world_actuator.translation());
  throw ServoError(ServoError::Kind::invalid_request,
                   fmt::format("the mask of `{} OF {}` leaves it nothing to correct at {}: there it "
                               "corrects along {}, and its mask keeps only {}",
                               attribute.name, condition.sensor->name(),
                               pair_name(state ? state->state : nullptr, *actuator.definition),
                               format_vector(along), mask_components(*attribute.mask)));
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
    refuse_masked_away(condition, sensor, actuator, state);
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
    aim(c, sensors_in_use_[*in_use].X_world_sensor, actuator.X_world_actuator.translation());
    conditions_.push_back(c);
    engine_.tell(SimulationCall::set_point(condition.sensor->name(), c.attribute->name, condition.set_point));
  }

  const State* state_definition = state ? state->state : nullptr;
  group_fused(actuator, state_definition);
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

  if (groups_ > 0) begin_fused(span.begins, actuator, state_definition);

  // §6 over the conditions that move the arm: a fused group moves by its lead alone.
  orthogonal_ = true;
  if (conditions_.size() > 1) {
    scratch_unit_.clear();
    for (std::size_t n = 0; n < conditions_.size(); ++n) {
      if (conditions_[n].leads(n)) scratch_unit_.push_back(conditions_[n].unit);
    }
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
      not_converged(actuator, state_definition, conditions, D, measured_, tolerance,
                    engine_.options.iteration_limit, "the iteration limit");
    }
    correct_by(actuator, D);
    if (watch) watch->stop();  // the safety levels, after every correction move (language.md *SAFETY*)
  }
  return moves;
}

void Engine::Impl::Servo::not_converged(const ActuatorSlot& actuator, const State* state,
                                        std::span<const ServoCondition> conditions, const Vector6& move,
                                        const Vector6& measured, const Vector6& tolerance, int iterations,
                                        std::string_view why) const {
  std::string outside;
  for (int i = 0; i < 6; ++i) {
    if (measured[i] != 0.0 && !(std::abs(move[i]) < tolerance[i])) {
      outside +=
          fmt::format("{}{}", outside.empty() ? "" : ", ", component_names[static_cast<std::size_t>(i)]);
    }
  }
  throw ServoError(ServoError::Kind::not_converged,
                   fmt::format("servo did not converge: `{}` at {} on {} still needed a move of {} (outside "
                               "tolerance in {}) after {} iterations ({})",
                               actuator.identity.name, pair_name(state, *actuator.definition),
                               describe_all(conditions), format_vector(move), outside, iterations, why));
}

void Engine::Impl::Servo::read_sensors(const ActuatorSlot& actuator) {
  for (SensorInUse& in_use : sensors_in_use_) {
    if (groups_ > 0) {
      // A fused servo goes on without a sensor that fails, while another reads its components.
      const std::size_t n = index_of(in_use);
      bool dropped = false;
      for (const Condition& c : conditions_) dropped = dropped || (c.in_use == n && c.dropped);
      if (dropped) continue;
      try {
        engine_.read_checked(*in_use.sensor_slot, in_use.reply);
      } catch (const DeviceError& e) {
        if (!drop_out(n, e)) throw;
        continue;
      }
      if (in_use.X_actuator_sensor)
        in_use.X_world_sensor = actuator.X_world_actuator * *in_use.X_actuator_sensor;
      continue;
    }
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
  for (std::size_t n = 0; n < conditions_.size(); ++n) {
    const Condition& c = conditions_[n];
    if (!c.leads(n)) continue;  // a fused group moves by its lead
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
    }
    if (span.ends && groups_ > 0) found += end_fused();
    for (const SensorInUse& in_use : sensors_in_use_) {
      if (state) state->last_pair = in_use.pair;
      ServoEnd end = end_;
      if (groups_ > 0) {
        end.share = fused_share(in_use);
        end.gated = fused_gated(in_use);
      }
      engine_.record_cycle(*in_use.pair, actuator, moves, servo_time_s, speed_in, end);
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
  const Vector6 h = c.along;
  const SensorSlot& sensor = *c.sensor_slot;
  Vector6 part = state ? engine_.state_slot(*state).noise : actuator.noise;
  Vector6 sensor_noise = sensor.noise;
  Vector6 actuator_noise = actuator.noise;
  bool landing_in_part = false;
  if (const auto t = truth ? engine_.true_noise(state, *sensor.definition, actuator) : std::nullopt) {
    // The simulator's truth, in its own shape: the arm lands with its noise and the rounding to its
    // resolution once per move and holds still while a sensor reads, so the landing of the transfer
    // is part of the start error's scatter and no reading's own noise (a dynamic sensor's too).
    const Vector6 landing = true_landing(*t, actuator);
    part = state ? Vector6(t->system_variance + landing) : landing;
    sensor_noise = t->measurement;
    landing_in_part = true;
  }
  // The sensor's noise along the attribute, in its own frame (as the simulator adds it), the
  // actuator's along h for a dynamic sensor (§8), and the rounding of a ranged reading to whole
  // units (a uniform error of one unit's move).
  const Eigen::Vector3d axis = c.translating ? c.attribute->correction.p : c.attribute->correction.q;
  const Eigen::Vector3d sensor_half = c.translating ? sensor_noise.head<3>() : sensor_noise.tail<3>();
  double reading = axis.cwiseProduct(axis).dot(sensor_half);
  if (!sensor.is_static && !landing_in_part) reading += h.cwiseProduct(h).dot(actuator_noise);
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
      // The step to this node landed as every move does (the oracle: the simulator's landing).
      const Vector6 actuator_noise = landing_noise(actuator, state);
      const Vector6 h = c.along;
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
        const Vector6& along = c.along;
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
  const Vector6 h = c.along;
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
  for (Condition& c : conditions_) {
    if (c.in_use != index_of(in_use)) continue;
    const int channel = c.channel();
    c.level_move = w.channels->end_cycle(channel);
    if (!c.fused()) moved += c.level_move * c.unit;  // a fused group's: end_fused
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
