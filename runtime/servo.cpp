// The servo loop (model.md §5), several conditions (§6), feed-forward (§7), the noise split (§9.5)
// with its alarms (§11), and long-term feedback (§10) after a servo at a state.

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "runtime/conditions.hpp"
#include "runtime/engine_impl.hpp"
#include "runtime/noise.hpp"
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

// c of model.md §2 for the current reading. A translating attribute (q = 0) moves by
// R_world_sensor · (m p) wherever the point is; the general case goes through the change of frame.
Vector6 world_correction_of(const Attribute& attribute, bool translating, double size,
                            const Eigen::Isometry3d& X_world_sensor, const Eigen::Vector3d& p_world_point) {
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

Correction Engine::Impl::run_servo(int a, int s, std::span<const ServoCondition> conditions, double speed_in,
                                   bool begins, bool ends) {
  ActuatorSlot& actuator = actuators[static_cast<std::size_t>(a)];
  const State* state = s >= 0 ? state_slots[static_cast<std::size_t>(s)].state : nullptr;
  ensure_pose(actuator);

  // ---- Set up: the conditions, their sensors' pairs, one Kalman cycle of each pair (§8).
  active_conditions.clear();
  active_pairs.clear();
  for (const ServoCondition& condition : conditions) {
    if (!condition.sensor) {
      throw ServoError(ServoError::Kind::invalid_request, "a servo condition names no sensor");
    }
    const int k = sensor_slot(*condition.sensor);
    const SensorSlot& sensor = sensors[static_cast<std::size_t>(k)];
    if (condition.attribute >= condition.sensor->attributes().size()) {
      throw ServoError(ServoError::Kind::invalid_request,
                       fmt::format("sensor `{}` has no attribute number {}", condition.sensor->name(),
                                   condition.attribute + 1));
    }
    if (!sensor.relates(static_cast<std::size_t>(a))) {
      throw ServoError(
          ServoError::Kind::not_applicable,
          fmt::format("sensor `{}` cannot servo actuator `{}`: the installed task relates them by no "
                      "block (condition {})",
                      condition.sensor->name(), actuator.identity.name, describe(condition)));
    }
    int active = -1;
    for (std::size_t p = 0; p < active_pairs.size(); ++p) {
      if (active_pairs[p].sensor == k) active = static_cast<int>(p);
    }
    if (active < 0) {
      ActivePair pair;
      pair.sensor = k;
      pair.X_actuator_sensor =
          sensor.is_static ? nullptr : &*sensor.X_actuator_sensor[static_cast<std::size_t>(a)];
      pair.X_world_sensor = X_world_sensor(sensor, actuator);
      pair.pair = make_pair(s, a, k, pair.X_world_sensor);
      active = static_cast<int>(active_pairs.size());
      active_pairs.push_back(pair);
    }
    ActiveCondition c;
    c.condition = &condition;
    c.sensor = k;
    c.active_pair = active;
    c.attribute = &condition.sensor->attribute(condition.attribute);
    c.translating = c.attribute->correction.q.isZero(0.0);
    c.unit = world_correction_of(*c.attribute, c.translating, 1.0,
                                 active_pairs[static_cast<std::size_t>(active)].X_world_sensor,
                                 actuator.X_world_actuator.translation());
    c.touched = touched_components(c.unit);
    active_conditions.push_back(c);
    if (simulation) simulation->set_point(condition.sensor->name(), c.attribute->name, condition.set_point);
  }

  Vector6 measured = Vector6::Zero();
  for (ActivePair& active : active_pairs) {
    ServoPair& pair = pairs[static_cast<std::size_t>(active.pair)];
    pair.actuator = actuator.definition;
    const SensorSlot& sensor = sensors[static_cast<std::size_t>(active.sensor)];
    // H: every attribute this servo uses of the sensor (model.md §2).
    for (const ActiveCondition& c : active_conditions) {
      if (c.active_pair == &active - active_pairs.data()) active.H = active.H.cwiseMax(c.touched);
    }
    if (uses_state_filter()) {
      begin_filter_cycle(active, actuator, state, begins);
    } else {
      active.gain = begin_pair_cycle(pair, state, sensor, actuator, active.X_world_sensor, active.H);
    }
    work[static_cast<std::size_t>(active.pair)].moves.clear();
    work[static_cast<std::size_t>(active.pair)].readings.clear();
    active.moved.setZero();
    measured = measured.cwiseMax(active.H);
  }

  bool orthogonal = true;
  if (active_conditions.size() > 1) {
    scratch_unit.clear();
    for (const ActiveCondition& c : active_conditions) scratch_unit.push_back(c.unit);
    orthogonal = pairwise_orthogonal(scratch_unit);
  }
  const Vector6 tolerance = state ? state->tolerance() : Vector6::Zero();
  const Vector6& resolution = actuator.resolution;
  const double started_s = now_s();

  // ---- The loop of model.md §5.
  int moves = 0;
  for (;;) {
    check_stop();  // every iteration (its readings and its move check again)
    for (ActivePair& active : active_pairs) {
      read_checked(sensors[static_cast<std::size_t>(active.sensor)], active.reply);
      if (active.X_actuator_sensor)
        active.X_world_sensor = actuator.X_world_actuator * *active.X_actuator_sensor;
    }
    bool all_met = true;
    for (ActiveCondition& c : active_conditions) {
      const ActivePair& active = active_pairs[static_cast<std::size_t>(c.active_pair)];
      const SensorSlot& sensor = sensors[static_cast<std::size_t>(c.sensor)];
      const double reading = condition_reading(c);
      const double error = c.condition->set_point - reading;  // §2.1
      c.met = std::abs(error) <= c.attribute->met_band;       // §5: the met-band (0: exactly)
      all_met = all_met && c.met;
      const double size = sensor.definition->size(c.condition->attribute, error);  // §2.2
      c.correction = world_correction_of(*c.attribute, c.translating, size, active.X_world_sensor,
                                         actuator.X_world_actuator.translation());
      if (PairWork& w = work[static_cast<std::size_t>(active.pair)]; w.channels) {
        // The state filter: this reading is news; one gain for the whole correction (rigid).
        c.gain = w.channels->read(static_cast<int>(c.condition->attribute), size, c.moved_along);
        c.move = c.gain * c.correction;
      } else {
        c.move = active.gain.cwiseProduct(c.correction);  // D = K ⊙ c
      }
    }
    if (!uses_state_filter()) record_readings();
    if (all_met) break;  // condition achieved

    Vector6 D = Vector6::Zero();
    if (orthogonal) {
      // §6, independent conditions: one motion by the sum of the weighted corrections of those not
      // yet met, within tolerance or below resolution (for one condition this is §5 exactly).
      bool all_done = true;
      for (const ActiveCondition& c : active_conditions) {
        if (c.met || all_below(c.move, tolerance, c.touched) || all_below(c.move, resolution, c.touched))
          continue;
        all_done = false;
        D += c.move;
      }
      if (all_done) break;
    } else {
      // §6, dependent conditions: to the centre of the intersection of their tolerance boxes.
      scratch_moves.clear();
      scratch_touched.clear();
      for (const ActiveCondition& c : active_conditions) {
        scratch_moves.push_back(c.move);
        scratch_touched.push_back(c.touched);
      }
      const BoxIntersection box = intersect_tolerance_boxes(scratch_moves, scratch_touched, tolerance);
      if (!box.meets) {
        const int i = box.component;
        throw ServoError(
            ServoError::Kind::conflicting_conditions,
            fmt::format("the conditions {} and {} cannot be met together within tolerance at {}: in {} they "
                        "ask for places {:.4g} apart, more than twice the tolerance {:g}",
                        describe(*active_conditions[box.lowest].condition),
                        describe(*active_conditions[box.highest].condition),
                        pair_name(state, *actuator.definition), component_names[static_cast<std::size_t>(i)],
                        box.spread, tolerance[i]));
      }
      D = box.centre;
      if (all_below(D, tolerance, measured) || all_below(D, resolution, measured)) break;
    }

    if (++moves > options.iteration_limit) {
      std::string outside;
      for (int i = 0; i < 6; ++i) {
        if (measured[i] != 0.0 && !(std::abs(D[i]) < tolerance[i])) {
          outside +=
              fmt::format("{}{}", outside.empty() ? "" : ", ", component_names[static_cast<std::size_t>(i)]);
        }
      }
      throw ServoError(
          ServoError::Kind::not_converged,
          fmt::format("servo did not converge: `{}` at {} on {} still needed a move of {} (outside "
                      "tolerance in {}) after {} iterations (the iteration limit)",
                      actuator.identity.name, pair_name(state, *actuator.definition),
                      describe_all(conditions), format_vector(D), outside, options.iteration_limit));
    }
    command(actuator, ActuatorRequest::move_by(actuator.identity.address, Correction(D)));
    actuator.X_world_actuator =
        motion_at(Correction(D), actuator.X_world_actuator.translation()) * actuator.X_world_actuator;
    for (ActivePair& active : active_pairs) {
      const Vector6 move = active.H.cwiseProduct(D);
      work[static_cast<std::size_t>(active.pair)].moves.push_back(move);  // record D_j
      active.moved += move;
    }
    for (ActiveCondition& c : active_conditions) {
      const double unit_squared = c.unit.squaredNorm();
      if (unit_squared > 0.0) c.moved_along += c.unit.dot(D) / unit_squared;
    }
  }
  if (uses_state_filter() && ends) confirming_reading();

  // ---- The end of the cycle: §8 P⁺, §9 the noises, §9.5 the split, §11 the alarms, the record.
  const double servo_time_s = now_s() - started_s;
  // What the servo found, for the long-term feedback: in each component a sensor measured, the mean
  // of the readings referred to the start (x̂), not the moves: with K < 1 the moves are a fraction of
  // the error, and none at all once K ⊙ c falls within tolerance. The servo moves in no other
  // component (K is 0 there), so nothing was found there.
  Vector6 found = Vector6::Zero();
  Vector6 covered = Vector6::Zero();
  if (uses_state_filter()) {
    // The state filter: the estimate's move is the filter's (its level and drift), and the noises
    // are its own; the published split of §9.5 does not apply.
    for (const ActivePair& active : active_pairs) {
      if (ends) {
        found += end_filter_cycle(active);
      } else {
        keep_filter_cycle(active);  // a line's node: the cycle goes on at the next
      }
      if (s >= 0) state_slots[static_cast<std::size_t>(s)].last_pair = active.pair;
      record_cycle(active.pair, a, moves, servo_time_s, speed_in);
    }
    return Correction(found);
  }
  for (const ActivePair& active : active_pairs) {
    PairWork& w = work[static_cast<std::size_t>(active.pair)];
    Vector6 start_error = Vector6::Zero();
    for (const Vector6& y : w.readings) start_error += y;
    if (!w.readings.empty()) start_error /= static_cast<double>(w.readings.size());
    for (int i = 0; i < 6; ++i) {
      if (active.H[i] != 0.0 && covered[i] == 0.0 && !w.readings.empty()) {
        found[i] = start_error[i];
        covered[i] = 1.0;
      }
    }
    const CycleEstimate estimate =
        pairs[static_cast<std::size_t>(active.pair)].filter.end_cycle(w.moves, w.readings);
    split_noise(active.pair, estimate, active.X_world_sensor);
    if (s >= 0) state_slots[static_cast<std::size_t>(s)].last_pair = active.pair;
    record_cycle(active.pair, a, moves, servo_time_s, speed_in);
  }
  return Correction(found);
}

void Engine::Impl::record_readings() {
  // y = the correction each pair's conditions ask for now (their mean where several constrain a
  // component) plus the moves made so far: an estimate of the error at the start of the cycle.
  for (ActivePair& active : active_pairs) {
    Vector6 sum = Vector6::Zero();
    Vector6 count = Vector6::Zero();
    for (const ActiveCondition& c : active_conditions) {
      if (c.active_pair != &active - active_pairs.data()) continue;
      sum += c.touched.cwiseProduct(c.correction);
      count += c.touched;
    }
    const Vector6 y =
        active.H.cwiseProduct(sum.cwiseQuotient(count.cwiseMax(Vector6::Ones())) + active.moved);
    work[static_cast<std::size_t>(active.pair)].readings.push_back(y);
  }
}

const Vector6& Engine::Impl::begin_pair_cycle(ServoPair& pair, const State* state, const SensorSlot& sensor,
                                              const ActuatorSlot& actuator, const Eigen::Isometry3d& X_ws,
                                              const Vector6& H) {
  if (options.weighting != Weighting::oracle) return pair.filter.begin_cycle(H);
  // The true u and v, shaped as the estimates are (model.md §8): v in the world frame plus, for a
  // dynamic sensor, the actuator noise. Without a simulator there is no truth to use: the pair's
  // own values stand in.
  Vector6 u = pair.filter.system_noise();
  Vector6 v = pair.filter.measurement_noise();
  // An (actuator, sensor) pair has no state; the truth of the sensor and actuator does not depend
  // on which state is asked for, so any state will do.
  const State* any_state = state ? state : (states.size() > 0 ? &*states.begin() : nullptr);
  if (simulation && any_state) {
    const TrueNoise truth =
        simulation->true_noise(any_state->name(), sensor.definition->name(), actuator.identity.name);
    u = state ? truth.system_variance : truth.actuator;
    v = initial_measurement_noise(X_ws.linear(), truth.measurement,
                                  sensor.is_static ? Vector6::Zero() : truth.actuator);
  }
  return pair.filter.begin_cycle(H, u, v);
}

void Engine::Impl::split_noise(int p, const CycleEstimate& estimate, const Eigen::Isometry3d& X_ws) {
  const PairWork& w = work[static_cast<std::size_t>(p)];
  const ServoPair& pair = pairs[static_cast<std::size_t>(p)];
  SensorSlot& sensor = sensors[static_cast<std::size_t>(w.sensor)];
  ActuatorSlot& actuator = actuators[static_cast<std::size_t>(actuator_slot(*pair.actuator))];
  StateSlot* state = w.state >= 0 ? &state_slots[static_cast<std::size_t>(w.state)] : nullptr;
  if (estimate.estimated.isZero(0.0)) return;  // nothing was re-estimated (no moves, unity, oracle)

  const Vector6& v_hat = pair.filter.measurement_noise();
  const Vector6& u_hat = pair.filter.system_noise();
  const Eigen::Matrix3d& R_ws = X_ws.linear();
  const Vector6 f_world = noise_to_frame(R_ws, sensor.noise);
  Vector6 f_after;
  if (sensor.is_static) {
    // model.md §9.5, static sensor: the actuator's noise is part of the system noise.
    const Vector6 u_state = state ? state->noise : Vector6::Zero();
    const StaticNoise after =
        split_static(v_hat, u_hat, {f_world, actuator.noise, u_state}, estimate.estimated);
    f_after = after.sensor;
    actuator.noise = after.actuator;
    if (state) state->noise = after.state;
  } else {
    const SensorActuatorNoise after = split_dynamic(v_hat, {f_world, actuator.noise}, estimate.estimated);
    f_after = after.sensor;
    actuator.noise = after.actuator;
    // The system noise of a state measured by a dynamic sensor is the pair's û.
    if (state) {
      for (int i = 0; i < 6; ++i) {
        if (estimate.estimated[i] != 0.0) state->noise[i] = u_hat[i];
      }
    }
  }
  sensor.noise = noise_to_frame(R_ws.transpose(), f_after);

  // model.md §11: once per crossing of alarm_factor × the initial value.
  const double factor = options.alarm_factor;
  sensor.watch.check(sensor.noise, factor, [&](int i) {
    raise_alarm(Alarm::Kind::sensor, sensor.definition->name(), i, sensor.noise[i],
                sensor.watch.initial()[i]);
  });
  actuator.watch.check(actuator.noise, factor, [&](int i) {
    raise_alarm(Alarm::Kind::actuator, actuator.definition->name(), i, actuator.noise[i],
                actuator.watch.initial()[i]);
  });
  if (state) {
    state->watch.check(state->noise, factor, [&](int i) {
      raise_alarm(Alarm::Kind::state, state->state->name(), i, state->noise[i], state->watch.initial()[i]);
    });
  }
}

void Engine::Impl::record_cycle(int p, int a, int iterations, double servo_time_s, double speed_in) {
  ServoPair& pair = pairs[static_cast<std::size_t>(p)];
  PairWork& w = work[static_cast<std::size_t>(p)];
  w.cycles += 1;
  ServoRecord record;
  record.program_cycle = program_cycle;
  record.pair_cycle = w.cycles;
  record.state = pair.state;
  record.actuator = actuators[static_cast<std::size_t>(a)].definition;
  record.sensor = pair.sensor;
  record.iterations = iterations;
  record.servo_time_s = servo_time_s;
  record.speed_in = speed_in;
  record.speed_out = w.state >= 0
                         ? fine_speed(state_slots[static_cast<std::size_t>(w.state)], pair.state->departure())
                         : 100.0;
  record.gain = pair.filter.gain();
  record.covariance = pair.filter.covariance();
  record.measurement_noise = pair.filter.measurement_noise();
  record.system_noise = pair.filter.system_noise();
  record.mean_system_error = pair.filter.mean_system_error();
  if (simulation && pair.state) {
    record.error = simulation->true_error(record.actuator->name(), pair.state->name());
    if (error_reference) *record.error -= error_reference->vector();
  }

  PairStatistics& stats = pair.statistics;
  stats.cycles += 1;
  stats.iterations_total += iterations;
  stats.iterations_max = std::max(stats.iterations_max, iterations);
  stats.servo_time_total_s += servo_time_s;
  stats.servo_time_max_s = std::max(stats.servo_time_max_s, servo_time_s);
  if (record.error) {
    stats.error_samples += 1;
    stats.error_sum_squares += record.error->cwiseProduct(*record.error);
    stats.error_max_abs = stats.error_max_abs.cwiseMax(record.error->cwiseAbs());
  }
  if (observer) observer->servo_cycle(record);
}

void Engine::Impl::long_term_feedback(StateSlot& state, const Pose& X_start, const Correction& found) {
  // model.md §10: what the servo found (X_start plus its moves) goes into the state's current value
  // (the working copy while indexing, §12). r̂ for the thesis rule: each pair's in the components it
  // measures.
  Vector6 r_hat = Vector6::Zero();
  Vector6 covered = Vector6::Zero();
  for (const ActivePair& active : active_pairs) {
    const ServoPair& pair = pairs[static_cast<std::size_t>(active.pair)];
    if (pair.state != state.state) continue;
    for (int i = 0; i < 6; ++i) {
      if (active.H[i] != 0.0 && covered[i] == 0.0) {
        r_hat[i] = pair.filter.mean_system_error()[i];
        covered[i] = 1.0;
      }
    }
  }
  if (uses_state_filter()) {
    // The state filter has already worked out the next cycle's prediction (end_filter_cycle).
    state.state->current() = finite_estimate(*state.state, X_start + found, "the state filter");
    return;
  }
  const Pose X_found = X_start + found;
  state.state->current() = finite_estimate(
      *state.state, state.feedback.next_estimate(X_start, X_found, r_hat), "long-term feedback");
}

ChannelNoise Engine::Impl::channel_noise(const ActiveCondition& c, const ActivePair& active,
                                         const ActuatorSlot& actuator, const State* state, bool truth) {
  // What the channel measures of a world correction: the turn about the attribute's axis (a
  // turning attribute) or the translation along its direction (a translating one), so that
  // h · unit = 1 (docs/model.md, "The state filter").
  Vector6 h = Vector6::Zero();
  if (c.translating) {
    h.head<3>() = c.unit.head<3>();
  } else {
    h.tail<3>() = c.unit.tail<3>();
  }
  const SensorSlot& sensor = sensors[static_cast<std::size_t>(c.sensor)];
  Vector6 part = state ? state_slots[static_cast<std::size_t>(state_slot(*state))].noise : actuator.noise;
  Vector6 sensor_noise = sensor.noise;
  Vector6 actuator_noise = actuator.noise;
  if (truth && simulation) {
    const State* any_state = state ? state : (states.size() > 0 ? &*states.begin() : nullptr);
    if (any_state) {
      const TrueNoise t =
          simulation->true_noise(any_state->name(), sensor.definition->name(), actuator.identity.name);
      part = state ? t.system_variance : t.actuator;
      sensor_noise = t.measurement;
      actuator_noise = t.actuator;
    }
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
  (void)active;
  return ChannelNoise{h.cwiseProduct(h).dot(part), reading};
}

void Engine::Impl::begin_filter_cycle(const ActivePair& active, const ActuatorSlot& actuator,
                                      const State* state, bool begins) {
  PairWork& w = work[static_cast<std::size_t>(active.pair)];
  const SensorSlot& sensor = sensors[static_cast<std::size_t>(active.sensor)];
  if (!w.channels) {
    StateFilterSettings settings;
    settings.learn_level = options.feedback == FeedbackMode::default_mode && state != nullptr;
    settings.estimate_noise = options.weighting != Weighting::oracle;
    w.channels.emplace(static_cast<int>(sensor.definition->attributes().size()), settings);
    w.moved_along.assign(sensor.definition->attributes().size(), 0.0);
  }
  if (!begins) {
    // A line's later node: the cycle the first node began goes on, with the moves made so far.
    for (ActiveCondition& c : active_conditions) {
      if (c.active_pair != &active - active_pairs.data()) continue;
      const int channel = static_cast<int>(c.condition->attribute);
      if (!w.channels->started(channel)) {
        throw ServoError(ServoError::Kind::invalid_request,
                         "a straight line's node servos on an attribute its first node did not");
      }
      c.moved_along = w.moved_along[static_cast<std::size_t>(channel)];
      // The step to this node moved the arm with its repeatability (the oracle: the true one).
      Vector6 actuator_noise = actuator.noise;
      if (options.weighting == Weighting::oracle && simulation && state) {
        actuator_noise =
            simulation->true_noise(state->name(), sensor.definition->name(), actuator.identity.name).actuator;
      }
      Vector6 h_squared = Vector6::Zero();
      if (c.translating) {
        h_squared.head<3>() = c.unit.head<3>().cwiseProduct(c.unit.head<3>());
      } else {
        h_squared.tail<3>() = c.unit.tail<3>().cwiseProduct(c.unit.tail<3>());
      }
      w.channels->widen(channel, h_squared.dot(actuator_noise));
      c.gain = w.channels->next_gain(channel);
    }
    return;
  }
  const bool oracle = options.weighting == Weighting::oracle;
  const bool learn_level = options.feedback == FeedbackMode::default_mode && state != nullptr;
  for (ActiveCondition& c : active_conditions) {
    if (c.active_pair != &active - active_pairs.data()) continue;
    const int channel = static_cast<int>(c.condition->attribute);
    if (!w.channels->started(channel)) {
      // A diffuse level: the first finding is taken whole. Without long-term feedback the taught
      // value is all there is, and the part's scatter alone is uncertain. Before any state (an
      // actuator's pair) the arm's pose is as uncertain as its own noise, once more (as §5's pair
      // starts with P⁺ = u): the first gain is 2u / (2u + v), not u / (u + v).
      const ChannelNoise prior = channel_noise(c, active, actuator, state, oracle);
      const double level_variance = learn_level ? diffuse_level_variance : state ? 0.0 : prior.part_scatter;
      // The oracle knows the part's true drift (a mistaught pallet pitch): its square is the
      // drift's prior variance (0 when the part does not drift); the others estimate it.
      std::optional<double> drift_variance;
      if (oracle && simulation && state) {
        const TrueNoise t =
            simulation->true_noise(state->name(), sensor.definition->name(), actuator.identity.name);
        Vector6 along = Vector6::Zero();
        if (c.translating) {
          along.head<3>() = c.unit.head<3>();
        } else {
          along.tail<3>() = c.unit.tail<3>();
        }
        const double drift = along.dot(t.system_mean);
        drift_variance = drift * drift;
      }
      w.channels->start_channel(channel, prior, level_variance, drift_variance);
    }
    ChannelNoise truth;
    if (oracle) truth = channel_noise(c, active, actuator, state, true);
    c.gain = w.channels->begin_cycle(channel, oracle ? &truth : nullptr);
    c.moved_along = 0.0;
  }
}

double Engine::Impl::condition_reading(const ActiveCondition& c) const {
  const ActivePair& active = active_pairs[static_cast<std::size_t>(c.active_pair)];
  const double reading = active.reply.values[c.condition->attribute];
  // §11, range: a reading at the edge of the field of view must not be chased.
  if (c.attribute->range) {
    const SensorSlot& sensor = sensors[static_cast<std::size_t>(c.sensor)];
    check_reading_range(sensor.identity, c.attribute->name, reading, c.attribute->range->low,
                        c.attribute->range->high);
  }
  return reading;
}

void Engine::Impl::confirming_reading() {
  // One more reading at the stopped pose (estimation.md point 5): it costs one reading and no move,
  // and with it every cycle has two readings, which tell the part's scatter from the reading noise.
  for (ActivePair& active : active_pairs) {
    read_checked(sensors[static_cast<std::size_t>(active.sensor)], active.reply);
  }
  for (ActiveCondition& c : active_conditions) {
    const ActivePair& active = active_pairs[static_cast<std::size_t>(c.active_pair)];
    const SensorSlot& sensor = sensors[static_cast<std::size_t>(c.sensor)];
    const double reading = condition_reading(c);
    const double size = sensor.definition->size(c.condition->attribute, c.condition->set_point - reading);
    PairWork& w = work[static_cast<std::size_t>(active.pair)];
    c.gain = w.channels->read(static_cast<int>(c.condition->attribute), size, c.moved_along);
  }
}

void Engine::Impl::keep_filter_cycle(const ActivePair& active) {
  PairWork& w = work[static_cast<std::size_t>(active.pair)];
  for (const ActiveCondition& c : active_conditions) {
    if (c.active_pair != &active - active_pairs.data()) continue;
    w.moved_along[c.condition->attribute] = c.moved_along;
  }
}

void Engine::Impl::keep_channel_noise(const ActiveCondition& c, const ChannelNoise& estimate) {
  // The channel's v less what the actuator and the rounding add is the sensor's noise along the
  // attribute (in the sensor's frame); its U is the state's along the correction (world frame).
  // Kept in the sensor's and the state's estimates, the alarms of §11 watch them, the learned
  // model keeps them, and a new pair of the sensor or the state starts from them.
  const ActivePair& active = active_pairs[static_cast<std::size_t>(c.active_pair)];
  const PairWork& w = work[static_cast<std::size_t>(active.pair)];
  SensorSlot& sensor = sensors[static_cast<std::size_t>(c.sensor)];
  const ActuatorSlot& actuator = actuators[static_cast<std::size_t>(
      actuator_slot(*pairs[static_cast<std::size_t>(active.pair)].actuator))];
  StateSlot* state = w.state >= 0 ? &state_slots[static_cast<std::size_t>(w.state)] : nullptr;
  const ChannelNoise now = channel_noise(c, active, actuator, state ? state->state : nullptr, false);
  const Eigen::Vector3d& axis = c.translating ? c.attribute->correction.p : c.attribute->correction.q;
  Vector6 axis_squared = Vector6::Zero();
  if (c.translating) {
    axis_squared.head<3>() = axis.cwiseProduct(axis);
  } else {
    axis_squared.tail<3>() = axis.cwiseProduct(axis);
  }
  const double others = now.reading - axis_squared.dot(sensor.noise);
  rescale_along(sensor.noise, axis_squared, std::max(estimate.reading - others, 0.0));
  const double factor = options.alarm_factor;
  sensor.watch.check(sensor.noise, factor, [&](int i) {
    raise_alarm(Alarm::Kind::sensor, sensor.definition->name(), i, sensor.noise[i],
                sensor.watch.initial()[i]);
  });
  if (!state) return;
  Vector6 h_squared = Vector6::Zero();
  if (c.translating) {
    h_squared.head<3>() = c.unit.head<3>().cwiseProduct(c.unit.head<3>());
  } else {
    h_squared.tail<3>() = c.unit.tail<3>().cwiseProduct(c.unit.tail<3>());
  }
  rescale_along(state->noise, h_squared, estimate.part_scatter);
  state->watch.check(state->noise, factor, [&](int i) {
    raise_alarm(Alarm::Kind::state, state->state->name(), i, state->noise[i], state->watch.initial()[i]);
  });
}

Vector6 Engine::Impl::end_filter_cycle(const ActivePair& active) {
  // Each channel's move of the estimate along its unit correction.
  PairWork& w = work[static_cast<std::size_t>(active.pair)];
  Vector6 moved = Vector6::Zero();
  for (const ActiveCondition& c : active_conditions) {
    if (c.active_pair != &active - active_pairs.data()) continue;
    const int channel = static_cast<int>(c.condition->attribute);
    moved += w.channels->end_cycle(channel) * c.unit;
    if (options.weighting != Weighting::oracle) keep_channel_noise(c, w.channels->state(channel).noise);
  }
  show_filter_cycle(active);
  return moved;
}

void Engine::Impl::show_filter_cycle(const ActivePair& active) {
  // The world view of the channels for the records: K and the noises where the correction moves,
  // P (the level's variance) there too; nothing is claimed in the components no channel moves
  // (confidence 1).
  const PairWork& w = work[static_cast<std::size_t>(active.pair)];
  Vector6 H = Vector6::Zero(), K = Vector6::Zero(), P = Vector6::Zero(), u = Vector6::Zero(),
          v = Vector6::Zero();
  for (const ActiveCondition& c : active_conditions) {
    if (c.active_pair != &active - active_pairs.data()) continue;
    const int channel = static_cast<int>(c.condition->attribute);
    const ChannelState& channel_state = w.channels->state(channel);
    const Vector6 unit_squared = c.unit.cwiseProduct(c.unit);
    for (int i = 0; i < 6; ++i) {
      if (c.touched[i] == 0.0) continue;
      H[i] = 1.0;
      K[i] = w.channels->first_gain(channel);
      P[i] = unit_squared[i] * channel_state.covariance(0, 0);
      u[i] = unit_squared[i] * channel_state.noise.part_scatter;
      v[i] = unit_squared[i] * channel_state.noise.reading;
    }
  }
  pairs[static_cast<std::size_t>(active.pair)].filter.show(H, K, P, u, v);
}

void Engine::Impl::feed_forward(const Sensor& sensor_definition, std::size_t attribute, double set_point,
                                State& state_definition, const Actuator* actuator_definition) {
  const int k = sensor_slot(sensor_definition);
  SensorSlot& sensor = sensors[static_cast<std::size_t>(k)];
  if (attribute >= sensor_definition.attributes().size()) {
    throw ServoError(ServoError::Kind::invalid_request, fmt::format("sensor `{}` has no attribute number {}",
                                                                    sensor_definition.name(), attribute + 1));
  }
  // The actuator carrying (dynamic) or facing (static) the sensor.
  int a = -1;
  if (actuator_definition) {
    a = actuator_slot(*actuator_definition);
  } else {
    int candidates = 0;
    for (std::size_t i = 0; i < actuators.size(); ++i) {
      const bool related = sensor.is_static ? true : sensor.X_actuator_sensor[i].has_value();
      if (related) a = static_cast<int>(i), ++candidates;
    }
    if (candidates != 1) {
      throw ServoError(ServoError::Kind::invalid_request,
                       fmt::format("feed-forward from sensor `{}`: {} actuators could carry it; name one",
                                   sensor_definition.name(), candidates == 0 ? "no" : "several"));
    }
  }
  ActuatorSlot& actuator = actuators[static_cast<std::size_t>(a)];
  if (!sensor.relates(static_cast<std::size_t>(a))) {
    throw ServoError(
        ServoError::Kind::not_applicable,
        fmt::format("sensor `{}` cannot feed forward with actuator `{}`: the installed task relates "
                    "them by no block",
                    sensor_definition.name(), actuator.identity.name));
  }
  if (!sensor.is_static) ensure_pose(actuator);
  const int s = state_slot(state_definition);
  const Attribute& attr = sensor_definition.attribute(attribute);

  if (simulation) {
    simulation->working_at(actuator.identity.name, state_definition.name());
    simulation->set_point(sensor_definition.name(), attr.name, set_point);
  }
  const Eigen::Isometry3d X_ws = X_world_sensor(sensor, actuator);
  const int p = make_pair(s, a, k, X_ws);
  ServoPair& pair = pairs[static_cast<std::size_t>(p)];
  pair.actuator = actuator.definition;
  if (uses_state_filter()) {
    feed_forward_filtered(p, a, s, attribute, set_point, X_ws);
  } else {
    feed_forward_published(p, a, s, attribute, set_point, X_ws);
  }
  // Readings from here on are again of the state the actuator last reached.
  if (simulation) {
    simulation->working_at(actuator.identity.name, actuator.last_state
                                                       ? std::string_view(actuator.last_state->name())
                                                       : std::string_view());
  }
}

void Engine::Impl::feed_forward_filtered(int p, int a, int s, std::size_t attribute, double set_point,
                                         const Eigen::Isometry3d& X_world_sensor) {
  // The state filter (docs/model.md, "Feed-forward"): one cycle of the attribute's channel with two
  // readings at the actuator's pose (the second is the confirming reading: no move between them),
  // and the state moved to the cycle's posterior mean. The channel's origin is the level it
  // predicted for this cycle; the state's estimate stands `offset` from it along the channel (the
  // last feed-forward's finding of that part), so a reading y asks for y + offset from the level.
  ActuatorSlot& actuator = actuators[static_cast<std::size_t>(a)];
  StateSlot& state = state_slots[static_cast<std::size_t>(s)];
  State& state_definition = *state.state;
  PairWork& w = work[static_cast<std::size_t>(p)];
  const SensorSlot& sensor = sensors[static_cast<std::size_t>(w.sensor)];
  ServoCondition condition{sensor.definition, attribute, set_point};
  active_conditions.clear();
  active_pairs.clear();
  ActivePair active;
  active.pair = p;
  active.sensor = w.sensor;
  active.X_world_sensor = X_world_sensor;
  active_pairs.push_back(active);
  ActiveCondition c;
  c.condition = &condition;
  c.sensor = w.sensor;
  c.active_pair = 0;
  c.attribute = &sensor.definition->attribute(attribute);
  c.translating = c.attribute->correction.q.isZero(0.0);
  // The correction is applied to the state, so it is referred to the state's origin.
  Pose& X_state = state_definition.current();
  c.unit = world_correction_of(*c.attribute, c.translating, 1.0, X_world_sensor, X_state.translation());
  c.touched = touched_components(c.unit);
  active_conditions.push_back(c);
  ActivePair& in_use = active_pairs.front();
  in_use.H = c.touched;
  begin_filter_cycle(in_use, actuator, state.state, true);
  ActiveCondition& condition_in_use = active_conditions.front();
  const int channel = static_cast<int>(attribute);
  const double offset = w.moved_along[attribute];
  const double started_s = now_s();
  double size = 0.0;
  for (int reading = 0; reading < 2; ++reading) {
    check_stop();
    read_checked(sensor, in_use.reply);
    const double value = condition_reading(condition_in_use);
    const double error = set_point - value;
    size = std::abs(error) <= c.attribute->met_band ? 0.0 : sensor.definition->size(attribute, error);
    w.channels->read(channel, size, offset);
  }
  // The posterior mean of this cycle's location, from the level: the state goes there.
  const double posterior = w.channels->posterior_mean(channel);
  const double step = posterior - offset;
  if (step != 0.0) {
    X_state =
        finite_estimate(state_definition, X_state + Correction(step * c.unit), "the feed-forward correction");
  }
  condition_in_use.moved_along = offset;
  const double level_moved = w.channels->end_cycle(channel);
  if (options.weighting != Weighting::oracle)
    keep_channel_noise(condition_in_use, w.channels->state(channel).noise);
  show_filter_cycle(in_use);
  w.moved_along[attribute] = posterior - level_moved;  // where the estimate stands from the next prediction
  state.last_pair = p;
  record_feed_forward(p, a, step != 0.0 ? 1 : 0, now_s() - started_s, state);
}

void Engine::Impl::feed_forward_published(int p, int a, int s, std::size_t attribute, double set_point,
                                          const Eigen::Isometry3d& X_ws) {
  ActuatorSlot& actuator = actuators[static_cast<std::size_t>(a)];
  StateSlot& state = state_slots[static_cast<std::size_t>(s)];
  State& state_definition = *state.state;
  ServoPair& pair = pairs[static_cast<std::size_t>(p)];
  PairWork& w = work[static_cast<std::size_t>(p)];
  const SensorSlot& sensor = sensors[static_cast<std::size_t>(w.sensor)];
  const Sensor& sensor_definition = *sensor.definition;
  const Attribute& attr = sensor_definition.attribute(attribute);
  const std::size_t used[] = {attribute};
  // The correction is applied to the state, so it is referred to the state's origin.
  Pose& X_state = state_definition.current();
  const Eigen::Vector3d p_point = X_state.translation();
  const Vector6 H = measurement_matrix(sensor_definition, used, X_ws, p_point);
  const Vector6 K = begin_pair_cycle(pair, &state_definition, sensor, actuator, X_ws, H);
  const double started_s = now_s();
  SensorReply reply;
  read_checked(sensor, reply);
  const double reading = reply.values[attribute];
  if (attr.range) check_reading_range(sensor.identity, attr.name, reading, attr.range->low, attr.range->high);
  const double error = set_point - reading;
  w.moves.clear();
  w.readings.clear();
  if (!(std::abs(error) <= attr.met_band)) {
    const double size = sensor_definition.size(attribute, error);
    const Correction c = world_correction(attr.correction, size, X_ws, p_point);
    const Vector6 D = K.cwiseProduct(c.vector());  // model.md §7: X ← X + K ⊙ c
    X_state = finite_estimate(state_definition, X_state + Correction(D), "the feed-forward correction");
    w.moves.push_back(D);
    w.readings.push_back(H.cwiseProduct(c.vector()));
  } else {
    w.readings.push_back(Vector6::Zero());  // met: the reading found no error
  }
  const CycleEstimate estimate = pair.filter.end_cycle(w.moves, w.readings);
  split_noise(p, estimate, X_ws);
  state.last_pair = p;
  record_feed_forward(p, a, static_cast<int>(w.moves.size()), now_s() - started_s, state);
}

void Engine::Impl::record_feed_forward(int p, int a, int moves, double servo_time_s, StateSlot& state) {
  // The record's error is the corrected estimate's (the actuator did not move).
  const ActuatorSlot& actuator = actuators[static_cast<std::size_t>(a)];
  error_reference = difference(Pose::from_transform(actuator.X_world_actuator), state.state->current());
  struct Reset {
    std::optional<Correction>& reference;
    ~Reset() { reference.reset(); }
  } reset{error_reference};
  record_cycle(p, a, moves, servo_time_s, fine_speed(state, state.state->departure()));
}

}  // namespace slp
