// Feed-forward (model.md §7): one reading of a state's attributes corrects its estimate, one cycle of
// the pair; nothing moves. With the state filter (the default and oracle) or as published.

#include <algorithm>
#include <array>
#include <cmath>

#include <fmt/format.h>

#include "runtime/conditions.hpp"
#include "runtime/confidence.hpp"
#include "runtime/servo.hpp"
#include "runtime/world_correction.hpp"

namespace slp {

void Engine::Impl::Servo::check_feed_forward(std::span<const ServoCondition> components,
                                             const Eigen::Isometry3d& X_world_sensor, const State& state) {
  // Several attributes of one FEED-FORWARD are one cycle of the pair: each corrects the state
  // along its own unit correction, and the sum is the state's move. Corrections that are not
  // independent would be counted twice in the components they share.
  if (components.size() < 2) return;
  scratch_unit_.clear();
  for (const ServoCondition& component : components) {
    const Attribute& attribute = component.sensor->attribute(component.attribute);
    scratch_unit_.push_back(servo_world_correction(attribute, attribute.correction.q.isZero(0.0), 1.0,
                                                   X_world_sensor, state.current().translation()));
  }
  if (pairwise_orthogonal(scratch_unit_)) return;
  for (std::size_t n = 0; n < components.size(); ++n) {
    for (std::size_t m = 0; m < n; ++m) {
      const std::array<Vector6, 2> two{scratch_unit_[m], scratch_unit_[n]};
      if (pairwise_orthogonal(two)) continue;
      throw ServoError(
          ServoError::Kind::conflicting_conditions,
          fmt::format("feed-forward to state `{}`: the attributes `{}` and `{}` of sensor `{}` correct the "
                      "state along directions that are not independent, so one cycle cannot tell their "
                      "errors apart; feed them forward in two statements",
                      state.name(), components[m].sensor->attribute(components[m].attribute).name,
                      components[n].sensor->attribute(components[n].attribute).name,
                      components[n].sensor->name()));
    }
  }
}

void Engine::Impl::Servo::feed_forward(std::span<const ServoCondition> components, State& state_definition,
                                       const Actuator* actuator_definition) {
  if (components.empty()) {
    throw ServoError(ServoError::Kind::invalid_request, "a feed-forward names no attribute");
  }
  if (!components.front().sensor) {
    throw ServoError(ServoError::Kind::invalid_request, "a feed-forward names no sensor");
  }
  const Sensor& sensor_definition = *components.front().sensor;
  asked_ = asked_confidence(components);
  for (std::size_t n = 0; n < components.size(); ++n) {
    const ServoCondition& component = components[n];
    if (component.sensor != &sensor_definition) {
      throw ServoError(
          ServoError::Kind::invalid_request,
          fmt::format("a feed-forward reads one sensor, not `{}` and `{}`", sensor_definition.name(),
                      component.sensor ? component.sensor->name() : "none"));
    }
    if (component.attribute >= sensor_definition.attributes().size()) {
      throw ServoError(ServoError::Kind::invalid_request,
                       fmt::format("sensor `{}` has no attribute number {}", sensor_definition.name(),
                                   component.attribute + 1));
    }
    for (std::size_t m = 0; m < n; ++m) {
      if (components[m].attribute == component.attribute) {
        throw ServoError(
            ServoError::Kind::invalid_request,
            fmt::format("attribute `{}` of sensor `{}` is twice in one feed-forward",
                        sensor_definition.attribute(component.attribute).name, sensor_definition.name()));
      }
    }
  }
  SensorSlot& sensor = engine_.sensor_slot(sensor_definition);
  // The actuator carrying (dynamic) or facing (static) the sensor.
  ActuatorSlot* carrier = nullptr;
  if (actuator_definition) {
    carrier = &engine_.actuator_slot(*actuator_definition);
  } else {
    int candidates = 0;
    for (ActuatorSlot& candidate : engine_.actuators) {
      const bool related = sensor.is_static ? true : sensor.X_actuator_sensor[candidate.index].has_value();
      if (related) carrier = &candidate, ++candidates;
    }
    if (candidates != 1) {
      throw ServoError(ServoError::Kind::invalid_request,
                       fmt::format("feed-forward from sensor `{}`: {} actuators could carry it; name one",
                                   sensor_definition.name(), candidates == 0 ? "no" : "several"));
    }
  }
  ActuatorSlot& actuator = *carrier;
  if (!sensor.relates(actuator)) {
    throw ServoError(
        ServoError::Kind::not_applicable,
        fmt::format("sensor `{}` cannot feed forward with actuator `{}`: the installed task relates "
                    "them by no block",
                    sensor_definition.name(), actuator.identity.name));
  }
  if (!sensor.is_static) engine_.ensure_pose(actuator);
  StateSlot& state = engine_.state_slot(state_definition);
  const Eigen::Isometry3d X_world_sensor = engine_.X_world_sensor(sensor, actuator);
  check_feed_forward(components, X_world_sensor, state_definition);

  engine_.tell(SimulationCall::working_at(actuator.identity.name, state_definition.name()));
  for (const ServoCondition& component : components) {
    engine_.tell(SimulationCall::set_point(sensor_definition.name(),
                                           sensor_definition.attribute(component.attribute).name,
                                           component.set_point));
  }
  PairSlot& pair = engine_.make_pair(&state, actuator, sensor, X_world_sensor);
  pair.actuator = actuator.definition;
  if (engine_.uses_state_filter()) {
    feed_forward_filtered(pair, actuator, state, components, X_world_sensor);
  } else {
    feed_forward_published(pair, actuator, state, components, X_world_sensor);
  }
  // Readings from here on are again of the state the actuator last reached.
  engine_.tell(SimulationCall::working_at(
      actuator.identity.name, actuator.last_state ? std::string_view(actuator.last_state->name()) : ""));
}

void Engine::Impl::Servo::feed_forward_filtered(PairSlot& w, ActuatorSlot& actuator, StateSlot& state,
                                                std::span<const ServoCondition> components,
                                                const Eigen::Isometry3d& X_world_sensor) {
  // The state filter (docs/model.md, "Feed-forward"): one cycle of each attribute's channel with
  // two readings at the actuator's pose (the second is the confirming reading: no move between
  // them), every attribute taken from the same two readings, and the state moved to the cycle's
  // posterior mean in each channel. A channel's origin is the level it predicted for this cycle;
  // the state's estimate stands `offset` from it along the channel (the last feed-forward's
  // finding of that part), so a reading y asks for y + offset from the level.
  State& state_definition = *state.state;
  SensorSlot& sensor = w.sensor_slot;
  conditions_.clear();
  sensors_in_use_.clear();
  SensorInUse reading_sensor;
  reading_sensor.pair = &w;
  reading_sensor.sensor_slot = &sensor;
  reading_sensor.X_world_sensor = X_world_sensor;
  sensors_in_use_.push_back(reading_sensor);
  // The corrections are applied to the state, so they are referred to the state's origin.
  Pose& X_state = state_definition.current();
  SensorInUse& in_use = sensors_in_use_.front();
  for (const ServoCondition& component : components) {
    Condition c;
    c.condition = &component;
    c.sensor_slot = &sensor;
    c.in_use = 0;
    c.attribute = &sensor.definition->attribute(component.attribute);
    aim(c, X_world_sensor, X_state.translation());
    in_use.H = in_use.H.cwiseMax(c.touched);
    conditions_.push_back(c);
  }
  begin_filter_cycle(in_use, actuator, state.state, true);
  const double started_s = engine_.now_s();
  // Readings in place until the estimate the state moves to (each channel's posterior mean) is
  // within the state's tolerance with the confidence asked, at least two (docs/model.md, "Stopping
  // by confidence"); at most the iteration limit after the first.
  const Vector6& tolerance = state_definition.tolerance();
  for (Condition& c : conditions_) c.tolerance_along = channel_tolerance(c.unit, c.touched, tolerance);
  readings_ = 0;
  bool at_limit = false;
  for (int reading = 0;; ++reading) {
    engine_.check_stop();
    engine_.read_checked(sensor, in_use.reply);
    ++readings_;
    for (Condition& c : conditions_) {
      const std::size_t attribute = c.condition->attribute;
      const double error = c.condition->set_point - condition_reading(c);
      const double size =
          std::abs(error) <= c.attribute->met_band ? 0.0 : sensor.definition->size(attribute, error);
      w.channels->read(c.channel(), size, w.moved_along[attribute]);
      // The state moves by the remaining error (to the posterior mean, or to the readings' where
      // they contradict the prior): what remains is its spread.
      const StateFilter::Remaining r = w.channels->remaining(c.channel(), w.moved_along[attribute], gate());
      c.remaining = r.mean;
      c.sd = r.sd;
      c.confidence = within_probability(0.0, c.sd, c.tolerance_along);
    }
    if (reading == 0) continue;
    bool confident = true;
    for (const Condition& c : conditions_) {
      if (c.tolerance_along > 0.0 && c.confidence < asked_) confident = false;
    }
    if (confident) break;
    if (reading >= engine_.options.iteration_limit) {
      at_limit = true;
      break;
    }
  }
  const ServoEnd end = servo_end(&state_definition, actuator, at_limit);
  // This cycle's location in each channel, from the level (the posterior mean, or the readings'
  // where they contradict the prior): the state goes there.
  Vector6 correction = Vector6::Zero();
  bool moved = false;
  for (const Condition& c : conditions_) {
    const double step = c.remaining;
    if (step == 0.0) continue;
    correction += step * c.unit;
    moved = true;
  }
  if (moved) {
    X_state =
        finite_estimate(state_definition, X_state + Correction(correction), "the feed-forward correction");
  }
  for (Condition& c : conditions_) {
    const int channel = c.channel();
    const std::size_t attribute = c.condition->attribute;
    const double posterior = w.moved_along[attribute] + c.remaining;
    c.moved_along = w.moved_along[attribute];
    const double level_moved = w.channels->end_cycle(channel);
    if (engine_.options.weighting != Weighting::oracle)
      keep_channel_noise(c, w.channels->state(channel).noise);
    w.moved_along[attribute] = posterior - level_moved;  // where the estimate stands from the next prediction
  }
  show_filter_cycle(in_use);
  state.last_pair = &w;
  engine_.record_feed_forward(w, actuator, moved ? 1 : 0, engine_.now_s() - started_s, state, end);
}

void Engine::Impl::Servo::feed_forward_published(PairSlot& pair, ActuatorSlot& actuator, StateSlot& state,
                                                 std::span<const ServoCondition> components,
                                                 const Eigen::Isometry3d& X_world_sensor) {
  State& state_definition = *state.state;
  const SensorSlot& sensor = pair.sensor_slot;
  const Sensor& sensor_definition = *sensor.definition;
  // Each attribute at most once (feed_forward checked): no more than the sensor has.
  std::array<std::size_t, max_sensor_attributes> used{};
  for (std::size_t n = 0; n < components.size(); ++n) used[n] = components[n].attribute;
  // The correction is applied to the state, so it is referred to the state's origin.
  Pose& X_state = state_definition.current();
  const Eigen::Vector3d p_point = X_state.translation();
  const Vector6 H = measurement_matrix(sensor_definition, std::span(used.data(), components.size()),
                                       X_world_sensor, p_point);
  const Vector6 K = engine_.begin_pair_cycle(pair, &state_definition, sensor, actuator, X_world_sensor, H);
  const double started_s = engine_.now_s();
  SensorReply reply;
  engine_.read_checked(sensor, reply);
  // model.md §7: X ← X + K ⊙ c, c the sum of the attributes' corrections (independent: checked).
  Vector6 correction = Vector6::Zero();
  bool corrected = false;
  for (const ServoCondition& component : components) {
    const Attribute& attr = sensor_definition.attribute(component.attribute);
    const double reading = reply.values[component.attribute];
    if (attr.range)
      check_reading_range(sensor.identity, attr.name, reading, attr.range->low, attr.range->high);
    const double error = component.set_point - reading;
    if (std::abs(error) <= attr.met_band) continue;
    const double size = sensor_definition.size(component.attribute, error);
    correction += masked(attr, world_correction(attr.correction, size, X_world_sensor, p_point).vector());
    corrected = true;
  }
  pair.moves.clear();
  if (corrected) {
    const Vector6 D = K.cwiseProduct(correction);
    X_state = finite_estimate(state_definition, X_state + Correction(D), "the feed-forward correction");
    pair.moves.push_back(D);
  }
  // §7.5: a feed-forward leaves the noise estimates as they are (its one move is no sample of them).
  const CycleEstimate estimate = pair.filter.end_cycle(pair.moves, false);
  engine_.split_noise(pair, estimate, X_world_sensor);
  state.last_pair = &pair;
  ServoEnd end;
  end.readings = 1;
  engine_.record_feed_forward(pair, actuator, static_cast<int>(pair.moves.size()),
                              engine_.now_s() - started_s, state, end);
}

}  // namespace slp
