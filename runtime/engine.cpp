#include "runtime/engine.hpp"

#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "runtime/compound_sensor.hpp"
#include "runtime/engine_impl.hpp"
#include "runtime/noise.hpp"
#include "runtime/servo.hpp"
#include "runtime/world_correction.hpp"

namespace slp {
namespace {

std::string six_text(const Vector6& v) {
  return fmt::format("({}, {}, {}, {}, {}, {})", v[0], v[1], v[2], v[3], v[4], v[5]);
}

}  // namespace

const Pose& finite_estimate(const State& state, const Pose& X, std::string_view cause) {
  if (!X.vector().allFinite()) {
    throw ServoError(ServoError::Kind::not_finite,
                     fmt::format("state `{}`: {} makes its estimate {}, which is not finite", state.name(),
                                 cause, six_text(X.vector())));
  }
  return X;
}

Vector6 PairStatistics::error_rms() const {
  if (error_samples == 0) return Vector6::Zero();
  return (error_sum_squares / error_samples).cwiseSqrt();
}

// ---------------------------------------------------------------------------------------------
// Impl: construction and lookups

Engine::Impl::Impl(const InstalledTask& task_, StateTable& states_, Devices& devices_,
                   SimulationControl* simulation_, EngineOptions options_)
    : task(task_),
      states(states_),
      devices(devices_),
      simulation(simulation_),
      options(std::move(options_)),
      servo(std::make_unique<Servo>(*this)) {
  if (options.iteration_limit < 0) options.iteration_limit = 0;
  task_fingerprint = fingerprint(task);
  states_fingerprint = fingerprint(states);
  for (const Actuator& actuator : task.actuators()) {
    ActuatorSlot slot;
    slot.index = actuators.size();
    slot.definition = &actuator;
    slot.identity = ActuatorIdentity{actuator.name(), actuator.address()};
    slot.resolution = actuator.resolution().six();
    slot.noise = actuator.initial_noise();  // model.md §8
    slot.watch = NoiseWatch(slot.noise);
    actuators.push_back(slot);
  }
  for (const Sensor& sensor : task.sensors()) {
    SensorSlot slot;
    slot.index = sensors.size();
    slot.definition = &sensor;
    slot.identity = SensorIdentity{sensor.name(), sensor.address(), sensor.activation()};
    slot.request = SensorRequest{sensor.address(), sensor.activation()};
    slot.is_static = sensor.is_static();
    slot.noise = sensor.noise();
    slot.watch = NoiseWatch(slot.noise);
    if (slot.is_static) {
      slot.X_world_sensor = task.X_world_sensor(sensor.name());
    } else {
      for (const ActuatorSlot& actuator : actuators) {
        slot.X_actuator_sensor.push_back(task.X_actuator_sensor(actuator.definition->name(), sensor.name()));
      }
    }
    sensors.push_back(std::move(slot));
  }
  for (State& state : states) state_slot(state);
}

// The engine's slots are the task's places (the constructor adds them in its order): a sensor or
// an actuator is found by its slot, checked to be the one this engine was made for.
const Engine::Impl::SensorSlot& Engine::Impl::sensor_slot(const Sensor& sensor) const {
  const std::size_t slot = sensor.slot();
  if (slot >= sensors.size() || sensors[slot].definition != &sensor) {
    throw ServoError(ServoError::Kind::invalid_request,
                     fmt::format("sensor `{}` is not a sensor of the installed task", sensor.name()));
  }
  return sensors[slot];
}

Engine::Impl::SensorSlot& Engine::Impl::sensor_slot(const Sensor& sensor) {
  return const_cast<SensorSlot&>(std::as_const(*this).sensor_slot(sensor));
}

const Engine::Impl::ActuatorSlot& Engine::Impl::actuator_slot(const Actuator& actuator) const {
  const std::size_t slot = actuator.slot();
  if (slot >= actuators.size() || actuators[slot].definition != &actuator) {
    throw ServoError(ServoError::Kind::invalid_request,
                     fmt::format("actuator `{}` is not an actuator of the installed task", actuator.name()));
  }
  return actuators[slot];
}

Engine::Impl::ActuatorSlot& Engine::Impl::actuator_slot(const Actuator& actuator) {
  return const_cast<ActuatorSlot&>(std::as_const(*this).actuator_slot(actuator));
}

const Engine::Impl::StateSlot* Engine::Impl::known_state_slot(const State& state) const {
  const std::size_t table_slot = state.slot();
  if (table_slot >= state_index.size()) return nullptr;
  const StateSlot* slot = state_index[table_slot];
  // Another table's state may have the same slot: only this table's is known.
  return slot && slot->state == &state ? slot : nullptr;
}

Engine::Impl::StateSlot* Engine::Impl::known_state_slot(const State& state) {
  return const_cast<StateSlot*>(std::as_const(*this).known_state_slot(state));
}

Engine::Impl::StateSlot& Engine::Impl::state_slot(const State& state) {
  if (StateSlot* known = known_state_slot(state)) return *known;
  // A state added to the table after the engine was made (TEACH, DEFINE) gets its slot on first
  // use, found by its slot in the table (no search by name).
  const std::size_t table_slot = state.slot();
  State* mutable_state = table_slot < states.slot_count() ? states.at_slot(table_slot) : nullptr;
  if (mutable_state != &state) {
    throw ServoError(ServoError::Kind::invalid_request,
                     fmt::format("state `{}` is not a state of the engine's state table", state.name()));
  }
  StateSlot& slot = state_slots.emplace_back();
  slot.index = state_slots.size() - 1;
  slot.state = mutable_state;
  slot.noise = state.system_noise();
  slot.watch = NoiseWatch(slot.noise);
  slot.feedback = LongTermFeedback(options.feedback);
  if (state_index.size() <= table_slot) state_index.resize(states.slot_count(), nullptr);
  state_index[table_slot] = &slot;
  return slot;
}

std::uint64_t Engine::Impl::pair_key(const StateSlot* state, const ActuatorSlot* actuator,
                                     const SensorSlot& sensor) {
  // A state pair ignores the actuator (model.md §8: one filter per (state, sensor)); an actuator
  // pair is keyed by the actuator with the top bit set.
  const std::uint64_t owner =
      state ? std::uint64_t{state->index} : (std::uint64_t{1} << 31) | actuator->index;
  return (owner << 32) | static_cast<std::uint32_t>(sensor.index);
}

const Engine::Impl::PairSlot* Engine::Impl::find_pair(const StateSlot* state, const ActuatorSlot* actuator,
                                                      const SensorSlot& sensor) const {
  const auto found = pair_index.find(pair_key(state, actuator, sensor));
  return found == pair_index.end() ? nullptr : found->second;
}

Engine::Impl::PairSlot* Engine::Impl::find_pair(const StateSlot* state, const ActuatorSlot* actuator,
                                                const SensorSlot& sensor) {
  return const_cast<PairSlot*>(std::as_const(*this).find_pair(state, actuator, sensor));
}

Engine::Impl::PairSlot& Engine::Impl::make_pair(StateSlot* state, const ActuatorSlot& actuator,
                                                SensorSlot& sensor, const Eigen::Isometry3d& X_ws) {
  if (PairSlot* existing = find_pair(state, &actuator, sensor)) return *existing;
  // model.md §8: u from the state (its current estimate), or the actuator's noise for an
  // (actuator, sensor) pair (§5); v = the sensor noise in the world frame plus, for a dynamic
  // sensor, the actuator noise. Both use the current estimates (§9.5: they seed later pairs).
  const Vector6 u = state ? state->noise : actuator.noise;
  const Vector6 v = initial_measurement_noise(X_ws.linear(), sensor.noise,
                                              sensor.is_static ? Vector6::Zero() : actuator.noise);
  const State* owner = state ? state->state : nullptr;
  PairSlot& pair = pairs.emplace_back(ServoPair{owner,
                                                actuator.definition,
                                                sensor.definition,
                                                KalmanPair(u, v, options.weighting, estimator()),
                                                {}},
                                      sensor, state);
  pair.moves.reserve(static_cast<std::size_t>(std::min(options.iteration_limit, 1024)) + 1);
  pair_index.emplace(pair_key(state, &actuator, sensor), &pair);
  return pair;
}

// ---------------------------------------------------------------------------------------------
// Impl: devices

ActuatorReply Engine::Impl::command(ActuatorSlot& actuator, const ActuatorRequest& request) {
  check_stop();
  // docs/definitions.md, "Reach": every target (a transfer's, a correction's, a search point, a
  // resumed estimate) within the actuator's reach before it is sent; a relative move's from where
  // the actuator stands, asked first when it is not known.
  if (const Reach& reach = actuator.definition->reach(); reach.any()) {
    if (request.command == ActuatorCommand::move_by && !actuator.pose_known) ensure_pose(actuator);
    check_reach(request, actuator.identity, reach, actuator.X_world_actuator.translation());
  }
  const ActuatorReply reply = send_command(devices, request, actuator.identity);
  check_actuator_reply(reply, actuator.identity, request.command);
  return reply;
}

void Engine::Impl::send_speed(ActuatorSlot& actuator, double percent) {
  // model.md §4: command 1 before a phase only when its speed differs from the last one sent.
  if (actuator.sent_speed && *actuator.sent_speed == percent) return;
  command(actuator, ActuatorRequest::set_speed(actuator.identity.address, percent));
  actuator.sent_speed = percent;
}

void Engine::Impl::ensure_pose(ActuatorSlot& actuator) {
  if (actuator.pose_known) return;
  const ActuatorReply reply = command(actuator, ActuatorRequest::report_pose(actuator.identity.address));
  actuator.X_world_actuator = reply.pose.transform();
  actuator.pose_known = true;
}

void Engine::Impl::check_attribute(const Sensor& sensor, std::size_t attribute) const {
  if (attribute >= sensor.attributes().size()) {
    throw ServoError(ServoError::Kind::invalid_request,
                     fmt::format("sensor `{}` has no attribute number {}", sensor.name(), attribute + 1));
  }
}

const SensorReply& Engine::Impl::read_checked(const SensorSlot& sensor, SensorReply& reply) {
  check_stop();
  if (sensor.off) {  // docs/language.md, `SENSOR s OFF`: nothing is asked of it
    DeviceFault fault;
    fault.kind = DeviceFault::Kind::switched_off;
    fault.device = std::string(sensor.identity.name);
    fault.address = sensor.identity.address;
    fault.activation = sensor.identity.activation;
    fault.command = "reading";
    fault.request = sensor.off_at;
    throw DeviceError(std::move(fault));
  }
  if (const Sensor& definition = *sensor.definition; definition.is_compound()) {
    // docs/model.md, "Compound sensors": one reading of each part, each checked as its own, then the
    // formulas; the compound has no slave.
    for (const std::size_t part : definition.parts()) read_checked(sensors[part], sensors[part].as_part);
    combine_reading(
        definition, task.sensors(),
        [&](std::size_t part) -> const SensorReply& { return sensors[part].as_part; }, reply);
    return reply;
  }
  reply = devices.read(sensor.request);
  // model.md §11, synchronisation: terminator and attribute count.
  check_sensor_reply(reply, sensor.identity, sensor.definition->attributes().size());
  return reply;
}

void Engine::Impl::simple_command(const Actuator& definition, ActuatorCommand what) {
  guarded(false, [&] {
    ActuatorSlot& slot = actuator_slot(definition);
    command(slot, ActuatorRequest::simple(slot.identity.address, what));
    if (what == ActuatorCommand::initialise) {
      // Calibration may move the arm and reset the controller: where it stands is asked anew.
      slot.pose_known = false;
      slot.at_state = false;
      slot.sent_speed.reset();
    }
  });
}

void Engine::Impl::throw_stop() const {
  throw StopError(options.stop->reason(), options.stop->requested(), options.stop->emergency());
}

void Engine::Impl::halt_all(bool emergency) noexcept {
  // model.md §11: every actuator is stopped before the fault is reported. A slave that fails to
  // acknowledge the stop cannot be helped here; the original fault is the one reported.
  for (ActuatorSlot& actuator : actuators) {
    try {
      devices.command(ActuatorRequest::simple(
          actuator.identity.address, emergency ? ActuatorCommand::emergency_stop : ActuatorCommand::halt));
    } catch (...) {
    }
    actuator.sent_speed.reset();  // a restarted controller may not keep it
  }
}

Eigen::Isometry3d Engine::Impl::X_world_sensor(const SensorSlot& sensor, const ActuatorSlot& actuator) const {
  if (sensor.is_static) return *sensor.X_world_sensor;
  return actuator.X_world_actuator * *sensor.X_actuator_sensor[actuator.index];
}

double Engine::Impl::now_s() const {
  if (const auto answer = ask(SimulationCall::time())) return answer->values[0];
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
}

void Engine::Impl::raise_alarm(Alarm::Kind kind, const std::string& name, int component, double value,
                               double initial, int limit, std::string reason) {
  Alarm alarm{program_cycle,    kind, name, component, value, initial, options.alarm_factor, limit,
              std::move(reason)};
  alarms.push_back(alarm);
  if (observer) observer->alarm(alarms.back());
}

// ---------------------------------------------------------------------------------------------
// Impl: the learned model

LearnedModel Engine::Impl::learned_model() const {
  LearnedModel model;
  model.task_fingerprint = task_fingerprint;
  model.states_fingerprint = states_fingerprint;
  model.program_cycles = program_cycles_completed;
  for (const StateSlot& slot : state_slots) {
    model.states.push_back({slot.state->name(), slot.state->estimate(), slot.noise, slot.feedback.learned()});
  }
  for (const PairSlot& pair : pairs) {
    model.pairs.push_back({pair.state ? pair.state->name() : std::string(), pair.actuator->name(),
                           pair.sensor->name(), pair.filter.learned(), pair.cycles, std::nullopt});
    if (const auto& channels = pair.channels; channels) {
      model.pairs.back().channels =
          LearnedModel::PairEntry::Channels{channels->settings(), channels->snapshot()};
    }
  }
  for (const auto& slot : sensors) model.sensors.push_back({slot.definition->name(), slot.noise});
  for (const auto& slot : actuators) model.actuators.push_back({slot.definition->name(), slot.noise});
  return model;
}

void Engine::Impl::restore(const LearnedModel& model, std::string_view source) {
  check_learned_model_fits(model, task_fingerprint, states_fingerprint, source);
  program_cycles_completed = model.program_cycles;
  const auto unknown = [&](std::string_view kind, std::string_view name) {
    return LearnedModelError(
        fmt::format("{}: the learned model names {} `{}`, which is not defined", source, kind, name));
  };
  for (const auto& entry : model.states) {
    State* state = states.find(entry.name);
    // A state the model names and the state file lacks was taught by the program (TEACH, DEFINE;
    // the fingerprint covers only the file's states): it is made again as the program made it, so
    // that what was learned about it applies; the program's TEACH will set where it is.
    if (!state) state = &states.add(State(entry.name, Correction(), Vector6::Zero(), Vector6::Zero()));
    StateSlot& slot = state_slot(*state);
    state->restore_estimate(entry.estimate);
    slot.noise = entry.noise;
    slot.feedback = LongTermFeedback(options.feedback, entry.feedback);
  }
  for (const auto& entry : model.sensors) {
    const Sensor* sensor = task.find_sensor(entry.name);
    if (!sensor) throw unknown("sensor", entry.name);
    sensor_slot(*sensor).noise = entry.noise;
  }
  for (const auto& entry : model.actuators) {
    const Actuator* actuator = task.find_actuator(entry.name);
    if (!actuator) throw unknown("actuator", entry.name);
    actuator_slot(*actuator).noise = entry.noise;
  }
  for (const auto& entry : model.pairs) {
    const Sensor* sensor = task.find_sensor(entry.sensor);
    if (!sensor) throw unknown("sensor", entry.sensor);
    const Actuator* actuator = task.find_actuator(entry.actuator);
    if (!actuator) throw unknown("actuator", entry.actuator);
    StateSlot* state = nullptr;  // none: an (actuator, sensor) pair
    if (!entry.state.empty()) {
      State* s = states.find(entry.state);
      if (!s) throw unknown("state", entry.state);
      state = &state_slot(*s);
    }
    PairSlot& w =
        make_pair(state, actuator_slot(*actuator), sensor_slot(*sensor), Eigen::Isometry3d::Identity());
    w.filter = KalmanPair(entry.filter, options.weighting, estimator());
    w.actuator = actuator;
    w.cycles = entry.cycles;
    if (state) state->last_pair = &w;
    // The state filter's channels go on where they were, when this run filters as that one did
    // (otherwise they start afresh from the saved noises, as with a format-3 model).
    const StateFilterSettings settings = filter_settings(state != nullptr);
    if (entry.channels && uses_state_filter() &&
        entry.channels->settings.learn_level == settings.learn_level &&
        entry.channels->settings.estimate_noise == settings.estimate_noise) {
      const std::size_t attributes = sensor->attributes().size();
      w.channels.emplace(static_cast<int>(attributes), settings);
      w.moved_along.assign(attributes, 0.0);
      for (const ChannelSnapshot& channel : entry.channels->channels) {
        try {
          w.channels->restore(channel);
        } catch (const std::invalid_argument& e) {
          throw LearnedModelError(
              fmt::format("{}: the learned model's channel {} of ({}, {}) is damaged: {}", source,
                          channel.channel, entry.state.empty() ? "-" : entry.state, entry.sensor, e.what()));
        }
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Engine

Engine::Engine(const InstalledTask& task, StateTable& states, Devices& devices, SimulationControl* simulation,
               EngineOptions options)
    : impl_(std::make_unique<Impl>(task, states, devices, simulation, std::move(options))) {
  if (impl_->options.resume && impl_->options.learned_model)
    load_learned_model(*impl_->options.learned_model);
}

Engine::~Engine() = default;

void Engine::set_observer(EngineObserver* observer) { impl_->observer = observer; }

GuardOutcome Engine::move_to(const Actuator& actuator, State& state,
                             std::span<const ServoCondition> conditions, const State* index_state,
                             const MotionGuard* guard) {
  return impl_->guarded(true, [&] {
    Impl& impl = *impl_;
    GuardOutcome outcome;
    Impl::ActuatorSlot& slot = impl.actuator_slot(actuator);
    Impl::StateSlot& state_slot = impl.state_slot(state);
    // model.md §12: an indexed move goes to the working copy (made from the estimate on first use).
    const Pose X_start = index_state ? state.working_copy() : state.estimate();
    double speed_in = 0.0;
    if (guard) {
      // A guarded transfer reads its guard on the way: the simulator must know the state first.
      impl.tell(SimulationCall::working_at(actuator.name(), state.name()));
      const std::optional<double> speed = impl.guarded_transfer(slot, state_slot, X_start, *guard, outcome);
      if (!speed) return outcome;  // stopped on the way: not at the state
      if (!guard->until.empty()) impl.guard_not_met(slot, *guard, outcome);
      speed_in = *speed;
      impl.tell(SimulationCall::new_cycle(state.name()));
    } else {
      speed_in = impl.transfer(slot, state_slot, X_start);
      impl.tell(SimulationCall::arrived(actuator.name(), state.name()));
    }
    if (!conditions.empty()) {
      // Safety levels after every correction move (the transfer's last increment was the last look).
      const Correction found = impl.servo->run(slot, &state_slot, conditions, speed_in, {true, true}, guard);
      impl.long_term_feedback(state_slot, X_start, found);
    }
    if (index_state) {
      // §12: after the move and its servo the working copy steps on by the index state.
      const Correction step = as_offset(index_state->estimate());
      finite_estimate(state, state.working_copy() + step,
                      fmt::format("the step of the working copy by `{}`", index_state->name()));
      state.advance_working_copy(step);
      impl.tell(SimulationCall::advance_working_copy(state.name(), index_state->name()));
    }
    return outcome;
  });
}

void Engine::servo(const Actuator& actuator, std::span<const ServoCondition> conditions,
                   const MotionGuard* guard) {
  impl_->guarded(true, [&] {
    Impl& impl = *impl_;
    Impl::ActuatorSlot& slot = impl.actuator_slot(actuator);
    State* state = slot.last_state;
    impl.tell(SimulationCall::working_at(actuator.name(), state ? std::string_view(state->name()) : ""));
    // The safety levels, once before the servo: read where the servo works (the simulator told
    // first, as for a guarded transfer), not where the last statement left the simulated cell.
    if (guard) guard->stop();
    if (conditions.empty()) return;
    impl.ensure_pose(slot);
    if (!state) {
      // model.md §5: the (actuator, sensor) pair
      impl.servo->run(slot, nullptr, conditions, 100.0, {true, true}, guard);
      return;
    }
    Impl::StateSlot& state_slot = impl.state_slot(*state);
    const Pose X_start = state->current();
    const double speed_in = impl.fine_speed(state_slot, state->departure());
    const Correction found = impl.servo->run(slot, &state_slot, conditions, speed_in, {true, true}, guard);
    impl.long_term_feedback(state_slot, X_start, found);  // and after every correction move
  });
}

GuardOutcome Engine::move_by(const Actuator& actuator, const Correction& correction,
                             const MotionGuard* guard) {
  return impl_->guarded(true, [&] {
    Impl& impl = *impl_;
    GuardOutcome outcome;
    Impl::ActuatorSlot& slot = impl.actuator_slot(actuator);
    const auto move = [&](const Correction& c) {
      impl.command(slot, ActuatorRequest::move_by(slot.identity.address, c));
      if (slot.pose_known)
        slot.X_world_actuator = motion_at(c, slot.X_world_actuator.translation()) * slot.X_world_actuator;
      slot.at_state = false;  // no longer at the state: the next transfer has no leave phase
    };
    if (!guard) {
      move(correction);
      return outcome;
    }
    // Equal relative moves, each referred to where the actuator is then: their sum is the motion.
    // Where it stops is reported, so it is known from the start (command 7 when it is not yet).
    impl.ensure_pose(slot);
    if (guard->stop()) {
      outcome.met = true;
      return outcome;
    }
    const int n = impl.increments_for(correction, *guard);
    const Correction increment(correction.translation / n, correction.rotation / n);
    for (int i = 1; i <= n; ++i) {
      move(increment);
      outcome.increments = i;
      if (guard->stop()) {
        outcome.met = true;
        return outcome;
      }
    }
    if (!guard->until.empty()) impl.guard_not_met(slot, *guard, outcome);
    return outcome;
  });
}

GuardOutcome Engine::move_straight(const Actuator& actuator, State& state, int steps,
                                   std::span<const ServoCondition> conditions, const MotionGuard* guard) {
  return impl_->guarded(true, [&] {
    Impl& impl = *impl_;
    Impl::ActuatorSlot& slot = impl.actuator_slot(actuator);
    Impl::StateSlot& state_slot = impl.state_slot(state);
    GuardOutcome outcome;
    if (guard && conditions.empty()) {
      // A guarded line: the nodes are its increments; it reaches the state only at its end.
      impl.tell(SimulationCall::working_at(actuator.name(), state.name()));
      impl.ensure_pose(slot);
      // A line watched by safety levels alone presents the state's part as the unguarded one does;
      // one with an UNTIL test ends where the test holds, not necessarily at the state.
      if (guard->until.empty()) impl.tell(SimulationCall::new_cycle(state.name()));
      if (guard->stop()) {
        outcome.met = true;
        return outcome;
      }
      slot.at_state = false;
      impl.send_speed(slot, slot.preset_speed);
      const Pose X_to = state.current();
      const int n =
          guard->increments > 0
              ? guard->increments
              : impl.increments_for(difference(X_to, Pose::from_transform(slot.X_world_actuator)), *guard);
      if (impl.guarded_line(slot, X_to, state.name(), *guard, n, outcome)) return outcome;
      if (!guard->until.empty()) impl.guard_not_met(slot, *guard, outcome);
      slot.last_state = &state;
      slot.at_state = true;
      return outcome;
    }
    impl.move_straight(slot, state_slot, steps, conditions, guard);
    return outcome;
  });
}

Pose Engine::current_pose(const Actuator& actuator) {
  return impl_->guarded(false, [&] {
    Impl& impl = *impl_;
    Impl::ActuatorSlot& slot = impl.actuator_slot(actuator);
    impl.ensure_pose(slot);
    return Pose::from_transform(slot.X_world_actuator);
  });
}

void Engine::feed_forward(const Sensor& sensor, std::size_t attribute, double set_point, State& state,
                          const Actuator* actuator) {
  const ServoCondition component{&sensor, attribute, set_point};
  feed_forward(std::span<const ServoCondition>(&component, 1), state, actuator);
}

void Engine::feed_forward(std::span<const ServoCondition> components, State& state,
                          const Actuator* actuator) {
  impl_->guarded(false, [&] { impl_->servo->feed_forward(components, state, actuator); });
}

double Engine::read(const Sensor& sensor, std::size_t attribute) {
  return impl_->guarded(false, [&] {
    impl_->check_attribute(sensor, attribute);  // before anything is asked of the sensor
    SensorReply reply;
    read(sensor, reply);
    return attribute_value(sensor, reply, attribute);
  });
}

void Engine::read(const Sensor& sensor, SensorReply& reply) {
  impl_->guarded(false, [&] {
    Impl& impl = *impl_;
    impl.read_checked(impl.sensor_slot(sensor), reply);
  });
}

void Engine::switch_sensor(const Sensor& sensor, bool on, std::string where) {
  Impl::SensorSlot& slot = impl_->sensor_slot(sensor);
  slot.off = !on;
  slot.off_at = on ? std::string() : std::move(where);
}

bool Engine::sensor_on(const Sensor& sensor) const { return !impl_->sensor_slot(sensor).off; }

double Engine::attribute_value(const Sensor& sensor, const SensorReply& reply, std::size_t attribute) {
  return impl_->guarded(false, [&] {
    Impl& impl = *impl_;
    const Impl::SensorSlot& slot = impl.sensor_slot(sensor);
    impl.check_attribute(sensor, attribute);
    const double value = reply.values[attribute];
    const Attribute& a = sensor.attribute(attribute);
    if (a.range) check_reading_range(slot.identity, a.name, value, a.range->low, a.range->high);
    return value;
  });
}

double Engine::reported_value(const Sensor& sensor, const SensorReply& reply, std::size_t attribute) {
  return impl_->guarded(false, [&] {
    impl_->check_attribute(sensor, attribute);
    return reply.values[attribute];
  });
}

void Engine::set_speed(const Actuator& actuator, double percent) {
  impl_->guarded(false, [&] {
    Impl& impl = *impl_;
    Impl::ActuatorSlot& slot = impl.actuator_slot(actuator);
    slot.preset_speed = percent;
    slot.sent_speed.reset();  // a SET SPEED statement is always sent
    impl.send_speed(slot, percent);
  });
}

void Engine::set_acceleration(const Actuator& actuator, double percent) {
  impl_->guarded(false, [&] {
    Impl& impl = *impl_;
    Impl::ActuatorSlot& slot = impl.actuator_slot(actuator);
    impl.command(slot, ActuatorRequest::set_acceleration(slot.identity.address, percent));
  });
}

void Engine::initialise(const Actuator& actuator) {
  impl_->simple_command(actuator, ActuatorCommand::initialise);
}
void Engine::halt(const Actuator& actuator) { impl_->simple_command(actuator, ActuatorCommand::halt); }
void Engine::emergency_stop(const Actuator& actuator) {
  impl_->simple_command(actuator, ActuatorCommand::emergency_stop);
}

void Engine::halt_all(bool emergency) noexcept { impl_->halt_all(emergency); }

void Engine::define_state(State& state, const Actuator& actuator) {
  impl_->guarded(false, [&] {
    Impl& impl = *impl_;
    Impl::ActuatorSlot& slot = impl.actuator_slot(actuator);
    const ActuatorReply reply =
        impl.command(slot, ActuatorRequest::define_state(slot.identity.address, state.name()));
    slot.X_world_actuator = reply.pose.transform();
    slot.pose_known = true;
    state.teach(reply.pose);  // the simulated cell anchors its truth on command 4 itself
  });
}

void Engine::teach(State& state, const Pose& X_taught) {
  state.teach(X_taught);
  impl_->tell(SimulationCall::teach(state.name(), X_taught));
}

void Engine::shift(State& state, const Correction& correction) {
  state.set_estimate(finite_estimate(state, state.estimate() + correction,
                                     fmt::format("the shift by {}", six_text(correction.vector()))));
}

void Engine::index(State& state, const State& index_state) {
  state.set_estimate(finite_estimate(state, state.estimate() + as_offset(index_state.estimate()),
                                     fmt::format("indexing by `{}`", index_state.name())));
  impl_->tell(SimulationCall::index(state.name(), index_state.name()));
}

void Engine::end_indexing(State& state) {
  state.end_indexing();
  impl_->tell(SimulationCall::end_indexing(state.name()));
}

void Engine::begin_program_cycle(int n) {
  program_cycle_ = n;
  impl_->program_cycle = n;
  impl_->tell(SimulationCall::program_cycle(n));
}

void Engine::end_program_cycle() {
  impl_->program_cycles_completed += 1;
  if (!impl_->options.learned_model) return;
  impl_->guarded(false, [&] { write_learned_model(*impl_->options.learned_model); });
}

LearnedModel Engine::learned_model() const { return impl_->learned_model(); }

void Engine::restore(const LearnedModel& model) { impl_->restore(model, "the learned model"); }

void Engine::write_learned_model(const std::filesystem::path& path) const {
  write_learned_model_file(path, impl_->learned_model());
}

void Engine::load_learned_model(const std::filesystem::path& path) {
  impl_->restore(read_learned_model_file(path), path.string());
}

std::vector<const ServoPair*> Engine::pairs() const {
  std::vector<const ServoPair*> all;
  for (const ServoPair& pair : impl_->pairs) all.push_back(&pair);
  return all;
}

const ServoPair* Engine::find_pair(const State& state, const Sensor& sensor) const {
  const Impl::StateSlot* slot = impl_->known_state_slot(state);
  if (!slot) return nullptr;
  return impl_->find_pair(slot, nullptr, impl_->sensor_slot(sensor));
}

const ServoPair* Engine::find_pair(const Actuator& actuator, const Sensor& sensor) const {
  return impl_->find_pair(nullptr, &impl_->actuator_slot(actuator), impl_->sensor_slot(sensor));
}

const std::vector<Alarm>& Engine::alarms() const { return impl_->alarms; }

const Vector6& Engine::sensor_noise(const Sensor& sensor) const { return impl_->sensor_slot(sensor).noise; }

const Vector6& Engine::actuator_noise(const Actuator& actuator) const {
  return impl_->actuator_slot(actuator).noise;
}

const Vector6& Engine::state_noise(const State& state) const { return impl_->state_slot(state).noise; }

const LongTermFeedback& Engine::feedback(const State& state) const {
  return impl_->state_slot(state).feedback;
}

std::optional<Pose> Engine::pose(const Actuator& actuator) const {
  const Impl::ActuatorSlot& slot = impl_->actuator_slot(actuator);
  if (!slot.pose_known) return std::nullopt;
  return Pose::from_transform(slot.X_world_actuator);
}

const State* Engine::last_state(const Actuator& actuator) const {
  return impl_->actuator_slot(actuator).last_state;
}

std::optional<double> Engine::simulated_time_s() const {
  if (const auto answer = impl_->ask(SimulationCall::time())) return answer->values[0];
  return std::nullopt;
}

const EngineOptions& Engine::options() const { return impl_->options; }

std::int64_t Engine::program_cycles_completed() const { return impl_->program_cycles_completed; }

}  // namespace slp
