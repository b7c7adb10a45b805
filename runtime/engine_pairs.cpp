// The pairs' bookkeeping the servo and feed-forward share with the engine: §8's gain at the start of
// a published cycle, the noise split of §9.5 with its alarms (§11), the record of every cycle, and
// the long-term feedback of §10 after a servo at a state.

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "runtime/engine_impl.hpp"
#include "runtime/noise.hpp"
#include "runtime/servo.hpp"
#include "runtime/world_correction.hpp"

namespace slp {

std::optional<TrueNoise> Engine::Impl::true_noise(const State* state, const Sensor& sensor,
                                                  const ActuatorSlot& actuator) const {
  const State* any_state = state ? state : (states.size() > 0 ? &*states.begin() : nullptr);
  if (!any_state) return std::nullopt;
  const auto answer =
      ask(SimulationCall::true_noise(any_state->name(), sensor.name(), actuator.identity.name));
  if (!answer) return std::nullopt;
  return answer->true_noise();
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
  if (const auto truth = true_noise(state, *sensor.definition, actuator)) {
    u = state ? truth->system_variance : truth->actuator;
    v = initial_measurement_noise(X_ws.linear(), truth->measurement,
                                  sensor.is_static ? Vector6::Zero() : truth->actuator);
  }
  return pair.filter.begin_cycle(H, u, v);
}

void Engine::Impl::split_noise(const PairSlot& pair, const CycleEstimate& estimate,
                               const Eigen::Isometry3d& X_ws) {
  SensorSlot& sensor = pair.sensor_slot;
  ActuatorSlot& actuator = actuator_slot(*pair.actuator);
  StateSlot* state = pair.state_slot;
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

void Engine::Impl::restart_levels(StateSlot& state, const ActuatorSlot& actuator,
                                  std::optional<double> found_variance) {
  if (!uses_state_filter() || options.feedback != FeedbackMode::default_mode) return;
  const bool oracle = options.weighting == Weighting::oracle;
  for (PairSlot& w : pairs) {
    if (w.state_slot != &state || !w.channels) continue;
    const SensorSlot& sensor = w.sensor_slot;
    if (!sensor.relates(actuator)) continue;
    const std::optional<TrueNoise> truth =
        oracle ? true_noise(state.state, *sensor.definition, actuator) : std::nullopt;
    const Eigen::Isometry3d X_ws = X_world_sensor(sensor, actuator);
    const Vector6 estimate_offset = difference(state.state->current(), state.state->taught()).vector();
    for (int channel = 0; channel < w.channels->channels(); ++channel) {
      if (!w.channels->started(channel)) continue;
      const Attribute& attribute = sensor.definition->attribute(static_cast<std::size_t>(channel));
      const bool translating = attribute.correction.q.isZero(0.0);
      if (found_variance && !translating) continue;  // a search moves the estimate in x and y only
      const Vector6 unit =
          servo_world_correction(attribute, translating, 1.0, X_ws, state.state->current().translation());
      const Vector6 along = attribute.mask ? servo_channel_direction(attribute, translating, X_ws,
                                                                     state.state->current().translation())
                                           : channel_direction(unit, translating);
      double level_variance = found_variance.value_or(0.0);
      std::optional<double> drift_variance;
      if (truth) {
        const double remaining = along.dot(truth->offset - estimate_offset);
        const double drift = along.dot(truth->system_mean);
        level_variance = remaining * remaining;
        drift_variance = drift * drift;
      }
      w.channels->restart_level(channel, level_variance, drift_variance);
    }
    if (truth) w.told = truth;
  }
}

void Engine::Impl::record_cycle(PairSlot& pair, const ActuatorSlot& actuator, int iterations,
                                double servo_time_s, double speed_in, const ServoEnd& end) {
  pair.cycles += 1;
  ServoRecord record;
  record.program_cycle = program_cycle;
  record.pair_cycle = pair.cycles;
  record.state = pair.state;
  record.actuator = actuator.definition;
  record.sensor = pair.sensor;
  record.iterations = iterations;
  record.servo_time_s = servo_time_s;
  record.speed_in = speed_in;
  record.speed_out = pair.state_slot ? fine_speed(*pair.state_slot, pair.state->departure()) : 100.0;
  record.gain = pair.filter.gain();
  record.covariance = pair.filter.reported_covariance();
  record.measurement_noise = pair.filter.measurement_noise();
  record.system_noise = pair.filter.system_noise();
  record.mean_system_error = pair.filter.mean_system_error();
  if (const auto truth = pair.state
                             ? ask(SimulationCall::true_error(record.actuator->name(), pair.state->name()))
                             : std::nullopt) {
    record.error = truth->six();
    if (error_reference) *record.error -= error_reference->vector();
    // In every component a sensor measures: where the state filter's channels give an sd (the
    // pair's gain vector is only its end-of-cycle summary: within a straight line's nodes of a first
    // cycle it is still the definitions', 1 in x for a force servo that measures no x), else where
    // the gain is not 0.
    const Vector6& tolerance = pair.state->tolerance();
    bool within = true;
    for (int i = 0; i < 6; ++i) {
      const bool measured = end.sd ? !std::isnan((*end.sd)[i]) : record.gain[i] != 0.0;
      if (measured && !(std::abs((*record.error)[i]) <= tolerance[i])) within = false;
    }
    record.within_tolerance = within;
  }
  record.readings = end.readings;
  record.sd = end.sd;
  record.confidence = end.confidence;
  record.share = end.share;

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
  stats.readings_total += end.readings;
  if (record.within_tolerance) {
    stats.within_samples += 1;
    stats.within_tolerance += *record.within_tolerance ? 1 : 0;
  }
  if (end.confidence) {
    stats.confidence_samples += 1;
    stats.confidence_total += *end.confidence;
    if (*end.confidence < end.asked) stats.unconfirmed += 1;
  }
  stats.gated += end.gated;
  if (end.share) {
    for (int i = 0; i < 6; ++i) {
      if (std::isnan((*end.share)[i])) continue;
      stats.share_samples[i] += 1.0;
      stats.share_total[i] += (*end.share)[i];
    }
  }
  if (observer) observer->servo_cycle(record);
}

void Engine::Impl::long_term_feedback(StateSlot& state, const Pose& X_start, const Correction& found) {
  // model.md §10: what the servo found (X_start plus its moves) goes into the state's current value
  // (the working copy while indexing, §12). r̂ for the thesis rule: each pair's in the components it
  // measures.
  const Vector6 r_hat = servo->mean_system_error(*state.state);
  if (uses_state_filter()) {
    // The state filter has already worked out the next cycle's prediction (end_filter_cycle).
    // While indexing, what it learns is the offset the indexed places share: the estimate the next
    // round of places starts from takes it too (docs/model.md, "Indexed places learn").
    if (state.state->is_indexing()) {
      state.state->set_estimate(
          finite_estimate(*state.state, state.state->estimate() + found, "the state filter"));
    }
    state.state->current() = finite_estimate(*state.state, X_start + found, "the state filter");
    return;
  }
  const Pose X_found = X_start + found;
  state.state->current() = finite_estimate(
      *state.state, state.feedback.next_estimate(X_start, X_found, r_hat), "long-term feedback");
}

void Engine::Impl::record_feed_forward(PairSlot& pair, const ActuatorSlot& actuator, int moves,
                                       double servo_time_s, StateSlot& state, const ServoEnd& end) {
  // The record's error is the corrected estimate's (the actuator did not move).
  error_reference = difference(Pose::from_transform(actuator.X_world_actuator), state.state->current());
  struct Reset {
    std::optional<Correction>& reference;
    ~Reset() { reference.reset(); }
  } reset{error_reference};
  record_cycle(pair, actuator, moves, servo_time_s, fine_speed(state, state.state->departure()), end);
}

}  // namespace slp
