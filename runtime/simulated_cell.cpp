#include "runtime/simulated_cell.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "names/names.hpp"
#include "runtime/compound_sensor.hpp"
#include "runtime/definition_error.hpp"
#include "runtime/named_table.hpp"

namespace slp {
namespace {

bool finite(const Vector6& v) { return v.allFinite(); }

// What a controller checks of a target (docs/devices.md, "What the bus guarantees"): finite, within
// target_limit, and within the actuator's reach.
bool reachable(const SimulatedActuator& actuator, const Vector6& numbers, const Eigen::Vector3d& target) {
  if (!finite(numbers) || numbers.cwiseAbs().maxCoeff() > target_limit) return false;
  for (int axis = 0; axis < 3; ++axis) {
    if (!actuator.reach().within(axis, target[axis])) return false;
  }
  return true;
}

double turn_degrees(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle() * degrees_per_radian; }

}  // namespace

SimulatedCell::SimulatedCell(const InstalledTask& task, const StateTable& states, std::uint64_t seed,
                             const ClockCosts& costs)
    : random_(seed), clock_(costs) {
  actuator_by_address_.fill(-1);
  for (const Actuator& actuator : task.actuators()) {
    const int index = static_cast<int>(actuators_.size());
    actuators_.emplace_back(actuator);
    actuator_index_.emplace(fold_case(actuator.name()), index);
    // Two actuators on one address: the first answers, as on a bus.
    if (actuator_by_address_[actuator.address()] < 0) actuator_by_address_[actuator.address()] = index;
  }
  for (const IoChannel& channel : task.io_channels().all()) io_.push_back(SimIo{channel});
  for (const Sensor& definition : task.sensors()) {
    if (definition.is_compound()) continue;  // no slave: after the simple sensors, below
    if (definition.attributes().size() > max_sensor_attributes) {
      throw DefinitionError(
          DefinitionKind::sensor, definition.name(),
          fmt::format("sensor `{}` has {} attributes; a reply carries at most {}", definition.name(),
                      definition.attributes().size(), max_sensor_attributes));
    }
    SimSensor sensor;
    sensor.name = definition.name();
    sensor.address = definition.address();
    sensor.activation = definition.activation();
    sensor.is_static = definition.is_static();
    sensor.definition = std::make_shared<const Sensor>(definition);
    for (std::size_t i = 0; i < definition.attributes().size(); ++i) {
      // The effective size function of model.md §2.2, through the shared copy of the definition.
      SizeFunction size = [owner = sensor.definition, i](double error) { return owner->size(i, error); };
      sensor.attributes.emplace_back(definition.attribute(i), size);
      sensor.set_points[i] = sensor.attributes.back().nominal_reading();
      sensor.any_turns = sensor.any_turns || sensor.attributes.back().turns();
    }
    const auto frames = [](const std::optional<Eigen::Isometry3d>& X) -> std::optional<Frames> {
      if (!X) return std::nullopt;
      return Frames{*X, X->inverse(Eigen::Isometry)};
    };
    if (sensor.is_static) {
      sensor.world = frames(task.X_world_sensor(definition.name()));
    } else {
      for (const SimulatedActuator& actuator : actuators_) {
        sensor.on_actuator.push_back(frames(task.X_actuator_sensor(actuator.name(), definition.name())));
      }
    }
    sensor.noise = definition.noise();
    sensor.noise_sd = sensor.noise.cwiseSqrt();
    sensor.contact_state.fill(-1);
    sensor_index_.emplace(fold_case(sensor.name), static_cast<int>(sensors_.size()));
    sensors_.push_back(std::move(sensor));
  }
  task_ = std::make_shared<const InstalledTask>(task);
  for (const Sensor& definition : task.sensors()) {
    if (!definition.is_compound()) continue;
    SimCompound compound{std::make_shared<const Sensor>(definition),
                         std::vector<int>(task.sensors().size(), -1)};
    for (const std::size_t part : definition.parts())
      compound.part_of_slot[part] = index_of(sensor_index_, task.sensors().at(part).name(), "sensor");
    compounds_.push_back(std::move(compound));
  }
  for (const State& definition : states) {
    SimState state;
    state.name = definition.name();
    state.taught = definition.taught();
    state.variance = definition.system_noise();
    update_truth(state);
    state_index_.emplace(fold_case(state.name), static_cast<int>(states_.size()));
    states_.push_back(std::move(state));
  }
}

// ---------------------------------------------------------------------------------------------
// Truth

void SimulatedCell::update_truth(SimState& state) {
  // Every contribution is a correction; they are summed component by component and applied once
  // to the taught value (exact for translations, to first order for turns).
  const Vector6 total = state.offset + state.drift + state.relocation + state.working + state.deviation;
  state.X_true = (state.taught + Correction(total)).transform();
}

Vector6 SimulatedCell::true_offset(const SimState& index_state) const {
  return as_offset(index_state.taught).vector() + index_state.offset;
}

Correction SimulatedCell::sensor_error(const SimSensor& sensor) const {
  return sensor_error(sensor, context_actuator_, context_state_);
}

int SimulatedCell::contact_actuator(const SimSensor& sensor) const {
  if (sensor.is_static) return context_actuator_;
  if (context_actuator_ >= 0 && sensor.on_actuator[static_cast<std::size_t>(context_actuator_)])
    return context_actuator_;
  for (std::size_t i = 0; i < sensor.on_actuator.size(); ++i) {
    if (sensor.on_actuator[i]) return static_cast<int>(i);
  }
  return -1;
}

Correction SimulatedCell::sensor_error(const SimSensor& sensor, int actuator, int state) const {
  if (actuator < 0 || state < 0) return Correction();
  const Eigen::Isometry3d& X_world_actuator = actuators_[static_cast<std::size_t>(actuator)].X_true();
  const Eigen::Isometry3d& X_world_location = states_[static_cast<std::size_t>(state)].X_true;
  // The error motion E (world frame) takes the actuator onto the location: E · X_actuator =
  // X_location. In the sensor's frame it is X_sensor_world · E · X_world_sensor (the inverse of
  // model.md §2.4), with the sensor where it really is: on the true pose for a dynamic sensor.
  Eigen::Isometry3d E_sensor;
  if (sensor.is_static) {
    if (!sensor.world) return Correction();
    E_sensor = sensor.world->X_sensor_frame * X_world_location * X_world_actuator.inverse(Eigen::Isometry) *
               sensor.world->X_frame_sensor;
  } else {
    const auto& frames = sensor.on_actuator[static_cast<std::size_t>(actuator)];
    if (!frames) return Correction();
    // X_sensor_world · X_location · X_actuator⁻¹ · X_world_sensor with X_world_sensor =
    // X_world_actuator · X_actuator_sensor: the location seen from the tool, in the sensor frame.
    E_sensor = frames->X_sensor_frame * (X_world_actuator.inverse(Eigen::Isometry) * X_world_location) *
               frames->X_frame_sensor;
  }
  // Referred to the sensor's origin, the correction model.md §2.3 writes the attribute's moves in.
  Correction error;
  error.translation = E_sensor.translation();
  if (sensor.any_turns) error.rotation = rotation_vector_of(E_sensor.linear());
  return error;
}

// ---------------------------------------------------------------------------------------------
// Devices

SensorReply SimulatedCell::read(const SensorRequest& request) {
  SensorReply reply;
  SimSensor* sensor = nullptr;
  for (SimSensor& candidate : sensors_) {
    if (candidate.address == request.address && candidate.activation == request.activation) {
      sensor = &candidate;
      break;
    }
  }
  if (sensor == nullptr) {
    reply.terminator = device_code::no_such_device;
    return reply;
  }
  clock_.advance_reading();
  if (sensor->failed) {
    reply.terminator = device_code::sensor_failure;
    return reply;
  }
  Correction seen = sensor_error(*sensor);
  // Measurement noise: one draw per sensor-frame component with a non-zero variance, in a fixed
  // order, added to the error the sensor sees; each attribute then sees its projection, so the
  // variance of an attribute is Σ axisᵢ² σᵢ² over the components it looks along.
  Correction noise;
  for (int i = 0; i < 3; ++i) {
    if (sensor->noise_sd[i] > 0.0) noise.translation[i] = sensor->noise_sd[i] * random_.normal();
  }
  for (int i = 0; i < 3; ++i) {
    if (sensor->noise_sd[3 + i] > 0.0) noise.rotation[i] = sensor->noise_sd[3 + i] * random_.normal();
  }
  seen.translation += noise.translation;
  seen.rotation += noise.rotation;
  reply.count = sensor->attributes.size();
  for (std::size_t i = 0; i < reply.count; ++i) {
    const SimulatedAttribute& attribute = sensor->attributes[i];
    if (sensor->any_contact && sensor->contact_state[i] >= 0) {
      // A contact: the surface through the state's true location pushes the sensor back along the
      // attribute's axis by how far the sensor has passed it; free of it, the attribute reads 0.
      Correction pressed = sensor_error(*sensor, contact_actuator(*sensor), sensor->contact_state[i]);
      pressed.translation += noise.translation;
      pressed.rotation += noise.rotation;
      const double depth = std::max(0.0, attribute.move_size(pressed));
      reply.values[i] = attribute.reading(-depth, attribute.free_reading().value_or(0.0));
      continue;
    }
    if (attribute.free_reading() && !sensor->set_point_given[i]) {
      // Free space, away from its part: its free-space reading and the noise, wherever it is.
      reply.values[i] = attribute.free_space_reading(attribute.move_size(noise));
      continue;
    }
    reply.values[i] = attribute.reading(attribute.move_size(seen), sensor->set_points[i]);
  }
  return reply;
}

ActuatorReply SimulatedCell::move_to(SimulatedActuator& actuator, const ActuatorRequest& request) {
  if (actuator.stopped) return {device_code::stopped, {}};
  if (!reachable(actuator, request.pose.vector(), request.pose.translation()))
    return {device_code::bad_argument, {}};
  if (actuator.speed_percent <= 0.0) return {device_code::zero_speed, {}};
  const Eigen::Isometry3d X_from = actuator.X_commanded();
  actuator.move_to(request.pose, random_);
  const Eigen::Isometry3d& X_to = actuator.X_commanded();
  clock_.advance_motion((X_to.translation() - X_from.translation()).norm(),
                        turn_degrees(X_to.linear() * X_from.linear().transpose()), actuator.speed_percent);
  if (!request.state.empty()) actuator.store_state(request.state, request.pose);
  return {};
}

ActuatorReply SimulatedCell::io_command(const ActuatorRequest& request) {
  const auto channel = std::find_if(io_.begin(), io_.end(), [&](const SimIo& io) {
    return io.definition.address == request.address && io.definition.bit == request.channel;
  });
  const bool any_at_address = std::any_of(
      io_.begin(), io_.end(), [&](const SimIo& io) { return io.definition.address == request.address; });
  if (!any_at_address) return {device_code::no_such_device, {}};
  if (channel == io_.end()) return {device_code::bad_argument, {}};
  const std::string device_key = fold_case(channel->definition.device);
  if (std::find(failed_io_devices_.begin(), failed_io_devices_.end(), device_key) !=
      failed_io_devices_.end()) {
    return {device_code::sensor_failure, {}};
  }
  if (channel->pending && clock_.now_s() >= channel->pending_at_s) {
    channel->level = channel->pending_level;
    channel->pending = false;
  }
  if (request.command == ActuatorCommand::set_output) {
    if (!channel->definition.is_output() || (request.value != 0.0 && request.value != 1.0)) {
      return {device_code::bad_argument, {}};
    }
    channel->level = request.value == 1.0;
    return {};
  }
  ActuatorReply reply;
  reply.level = channel->level ? 1 : 0;
  return reply;
}

SimulatedCell::SimIo& SimulatedCell::io_named(std::string_view device, std::string_view channel) {
  for (SimIo& io : io_) {
    if (same_name(io.definition.device, device) && same_name(io.definition.name, channel)) return io;
  }
  throw std::invalid_argument(
      fmt::format("simulated cell: no channel `{}` of I/O device `{}` is defined", channel, device));
}

void SimulatedCell::simulate_input(std::string_view device, std::string_view channel, bool on,
                                   double after_s) {
  SimIo& io = io_named(device, channel);
  if (io.definition.is_output()) {
    throw std::invalid_argument(
        fmt::format("simulated cell: `{}` is an output, not an input", io.definition.description()));
  }
  if (after_s > 0.0) {
    io.pending = true;
    io.pending_level = on;
    io.pending_at_s = clock_.now_s() + after_s;
  } else {
    io.pending = false;
    io.level = on;
  }
}

ActuatorReply SimulatedCell::command(const ActuatorRequest& request) {
  if (request.command == ActuatorCommand::set_output || request.command == ActuatorCommand::read_level) {
    return io_command(request);
  }
  if (request.address < 0 || request.address > 255 || actuator_by_address_[request.address] < 0) {
    return {device_code::no_such_device, {}};
  }
  SimulatedActuator& actuator = actuators_[static_cast<std::size_t>(actuator_by_address_[request.address])];
  switch (request.command) {
    case ActuatorCommand::set_speed:
    case ActuatorCommand::set_acceleration: {
      if (!(request.value >= 0.0 && request.value <= 100.0)) return {device_code::bad_argument, {}};
      (request.command == ActuatorCommand::set_speed ? actuator.speed_percent
                                                     : actuator.acceleration_percent) = request.value;
      return {};
    }
    case ActuatorCommand::move_to_state:
    case ActuatorCommand::move_to_state_joint:
    case ActuatorCommand::move_to_state_line:
      return move_to(actuator, request);
    case ActuatorCommand::define_state: {
      if (request.state.empty()) return {device_code::bad_argument, {}};
      // The teach-pendant "here": the controller stores where it believes it stands, and the
      // state's truth is anchored there (its offset and noises still apply).
      const Pose here = actuator.commanded_pose();
      actuator.store_state(request.state, here);
      teach(request.state, here);
      return {device_success, here};
    }
    case ActuatorCommand::move_by: {
      if (actuator.stopped) return {device_code::stopped, {}};
      if (!reachable(actuator, request.correction.vector(),
                     actuator.X_commanded().translation() + request.correction.translation))
        return {device_code::bad_argument, {}};
      actuator.move_by(request.correction, random_);
      clock_.advance_move();
      return {};
    }
    case ActuatorCommand::shift_state: {
      const Pose* stored = actuator.stored_state(request.state);
      if (stored == nullptr) return {device_code::unknown_state, {}};
      if (!finite(request.correction.vector()) ||
          request.correction.vector().cwiseAbs().maxCoeff() > target_limit)
        return {device_code::bad_argument, {}};
      actuator.store_state(request.state, *stored + request.correction);
      return {};
    }
    case ActuatorCommand::report_pose:
      return {device_success, actuator.commanded_pose()};
    case ActuatorCommand::report_state: {
      const Pose* stored = actuator.stored_state(request.state);
      if (stored == nullptr) return {device_code::unknown_state, {}};
      return {device_success, *stored};
    }
    case ActuatorCommand::initialise:
      actuator.stopped = false;
      return {};
    case ActuatorCommand::halt:
      return {};
    case ActuatorCommand::emergency_stop:
      actuator.stopped = true;
      return {};
    case ActuatorCommand::set_output:
    case ActuatorCommand::read_level:
      break;  // answered above, by the channels
  }
  return {device_code::unknown_command, {}};
}

// ---------------------------------------------------------------------------------------------
// SimulationControl: what the engine tells the simulator

void SimulatedCell::working_at(std::string_view actuator, std::string_view state) {
  context_actuator_ = index_of(actuator_index_, actuator, "actuator");
  context_state_ = state.empty() ? -1 : index_of(state_index_, state, "state");
}

void SimulatedCell::set_point(std::string_view sensor, std::string_view attribute, double value) {
  if (const SimCompound* compound = compound_named(sensor)) {
    // Readings are centred on the set-point (zero error reads it): the parts' set-points move by the
    // least change that makes the formula read `value` at zero error, along its factors.
    const auto index = compound->definition->attribute_index(attribute);
    if (!index) {
      throw std::invalid_argument(fmt::format("simulated cell: compound sensor `{}` has no attribute `{}`",
                                              compound->definition->name(), attribute));
    }
    const CompoundFormula& formula = compound->definition->formulas()[*index];
    double now = formula.constant;
    double factors = 0.0;
    for (const CompoundTerm& t : formula.terms) {
      now += t.factor *
             sensors_[static_cast<std::size_t>(compound->part_of_slot[t.part])].set_points[t.attribute];
      factors += t.factor * t.factor;
    }
    const double step = (value - now) / factors;
    for (const CompoundTerm& t : formula.terms) {
      SimSensor& part = sensors_[static_cast<std::size_t>(compound->part_of_slot[t.part])];
      part.set_points[t.attribute] += t.factor * step;
      part.set_point_given[t.attribute] = true;
    }
    return;
  }
  SimSensor& s = sensor_named(sensor);
  const auto index = s.definition->attribute_index(attribute);
  if (!index) {
    throw std::invalid_argument(
        fmt::format("simulated cell: sensor `{}` has no attribute `{}`", s.name, attribute));
  }
  s.set_points[*index] = value;
  s.set_point_given[*index] = true;
}

void SimulatedCell::new_cycle(std::string_view state) {
  SimState& s = state_named(state);
  // The location steps by the mean between cycles (model.md §8's state model), so the first
  // cycle sees no drift; the deviation is drawn afresh every cycle and does not accumulate.
  if (s.cycles > 0) s.drift += s.mean;
  for (int i = 0; i < 6; ++i) s.deviation[i] = random_.normal(0.0, s.variance[i]);
  ++s.cycles;
  update_truth(s);
}

void SimulatedCell::arrived(std::string_view actuator, std::string_view state) {
  working_at(actuator, state);
  new_cycle(state);
}

void SimulatedCell::teach(std::string_view state, const Pose& X_taught) {
  if (const auto found = state_index_.find(fold_case(state)); found != state_index_.end()) {
    SimState& s = states_[static_cast<std::size_t>(found->second)];
    s.taught = X_taught;
    update_truth(s);
    return;
  }
  SimState s;
  s.name = std::string(state);
  s.taught = X_taught;
  update_truth(s);
  state_index_.emplace(fold_case(state), static_cast<int>(states_.size()));
  states_.push_back(std::move(s));
}

void SimulatedCell::index(std::string_view state, std::string_view index_state) {
  const Vector6 step = true_offset(state_named(index_state));
  SimState& s = state_named(state);
  s.relocation += step;
  update_truth(s);
}

void SimulatedCell::advance_working_copy(std::string_view state, std::string_view index_state) {
  const Vector6 step = true_offset(state_named(index_state));
  SimState& s = state_named(state);
  s.working += step;
  update_truth(s);
}

void SimulatedCell::end_indexing(std::string_view state) {
  SimState& s = state_named(state);
  s.working.setZero();
  update_truth(s);
}

// ---------------------------------------------------------------------------------------------
// SimulationControl: the simulation statements

namespace {

void check_variance(const Vector6& variance, const char* what, std::string_view name) {
  if (!((variance.array() >= 0.0).all() && variance.allFinite())) {
    throw std::invalid_argument(
        fmt::format("simulated cell: the {} of `{}` must be finite and not negative", what, name));
  }
}

}  // namespace

void SimulatedCell::simulate_measurement_noise(std::string_view sensor, const Vector6& variance) {
  check_variance(variance, "measurement noise", sensor);
  SimSensor& s = sensor_named(sensor);
  s.noise = variance;
  s.noise_sd = variance.cwiseSqrt();
}

void SimulatedCell::simulate_system_noise(std::string_view state, const Vector6& variance,
                                          const Vector6& mean) {
  check_variance(variance, "system noise", state);
  if (!mean.allFinite())
    throw std::invalid_argument(fmt::format("simulated cell: the drift of `{}` must be finite", state));
  SimState& s = state_named(state);
  s.variance = variance;
  s.mean = mean;
}

void SimulatedCell::simulate_actuator_noise(std::string_view actuator, const Vector6& variance) {
  check_variance(variance, "actuator noise", actuator);
  actuator_named(actuator).set_noise(variance);
}

void SimulatedCell::simulate_offset(std::string_view state, const Vector6& offset) {
  if (!offset.allFinite())
    throw std::invalid_argument(fmt::format("simulated cell: the offset of `{}` must be finite", state));
  SimState& s = state_named(state);
  s.offset = offset;
  update_truth(s);
}

void SimulatedCell::simulate_failure(std::string_view sensor, bool failed) {
  const std::string key = fold_case(sensor);
  const bool io_device = std::any_of(io_.begin(), io_.end(),
                                     [&](const SimIo& io) { return same_name(io.definition.device, key); });
  if (io_device && !sensor_index_.contains(key)) {
    // An I/O device's slave fails as a whole: every channel answers code 2.
    std::erase(failed_io_devices_, key);
    if (failed) failed_io_devices_.push_back(key);
    return;
  }
  sensor_named(sensor).failed = failed;
}

void SimulatedCell::simulate_contact(std::string_view sensor, std::string_view attribute,
                                     std::string_view state) {
  SimSensor& s = sensor_named(sensor);
  const auto index = s.definition->attribute_index(attribute);
  if (!index) {
    throw std::invalid_argument(
        fmt::format("simulated cell: sensor `{}` has no attribute `{}`", s.name, attribute));
  }
  s.contact_state[*index] = index_of(state_index_, state, "state");
  s.any_contact = true;
}

// ---------------------------------------------------------------------------------------------
// SimulationControl: the truth

Pose SimulatedCell::true_location(std::string_view state) const {
  return Pose::from_transform(state_named(state).X_true);
}

Pose SimulatedCell::true_pose(std::string_view actuator) const {
  return Pose::from_transform(actuator_named(actuator).X_true());
}

Vector6 SimulatedCell::true_error(std::string_view actuator, std::string_view state) const {
  const Eigen::Isometry3d& X_actuator = actuator_named(actuator).X_true();
  const Eigen::Isometry3d& X_location = state_named(state).X_true;
  // difference() of correction.hpp: X_location + error = X_actuator.
  return Correction(X_actuator.translation() - X_location.translation(),
                    rotation_vector_of(X_actuator.linear() * X_location.linear().transpose()))
      .vector();
}

TrueNoise SimulatedCell::true_noise(std::string_view state, std::string_view sensor,
                                    std::string_view actuator) const {
  const SimState& s = state_named(state);
  if (const SimCompound* compound = compound_named(sensor)) {
    const Vector6 measurement =
        compound_noise(*compound->definition, task_->sensors(), [&](std::size_t part) {
          return sensors_[static_cast<std::size_t>(compound->part_of_slot[part])].noise;
        });
    return TrueNoise{s.variance, s.mean, measurement, actuator_named(actuator).noise(), s.offset};
  }
  return TrueNoise{s.variance, s.mean, sensor_named(sensor).noise, actuator_named(actuator).noise(),
                   s.offset};
}

// ---------------------------------------------------------------------------------------------
// Names

int SimulatedCell::index_of(const std::unordered_map<std::string, int>& table, std::string_view name,
                            const char* kind) const {
  const auto found = table.find(fold_case(name));
  if (found == table.end())
    throw std::invalid_argument(fmt::format("simulated cell: no {} `{}`", kind, name));
  return found->second;
}

const SimulatedCell::SimCompound* SimulatedCell::compound_named(std::string_view name) const {
  for (const SimCompound& compound : compounds_) {
    if (same_name(compound.definition->name(), name)) return &compound;
  }
  return nullptr;
}

SimulatedCell::SimSensor& SimulatedCell::sensor_named(std::string_view name) {
  if (const SimCompound* compound = compound_named(name)) {
    throw std::invalid_argument(
        fmt::format("simulated cell: `{}` is a compound sensor, read from its parts: "
                    "simulate its parts",
                    compound->definition->name()));
  }
  return sensors_[static_cast<std::size_t>(index_of(sensor_index_, name, "sensor"))];
}
const SimulatedCell::SimSensor& SimulatedCell::sensor_named(std::string_view name) const {
  return sensors_[static_cast<std::size_t>(index_of(sensor_index_, name, "sensor"))];
}
SimulatedActuator& SimulatedCell::actuator_named(std::string_view name) {
  return actuators_[static_cast<std::size_t>(index_of(actuator_index_, name, "actuator"))];
}
const SimulatedActuator& SimulatedCell::actuator_named(std::string_view name) const {
  return actuators_[static_cast<std::size_t>(index_of(actuator_index_, name, "actuator"))];
}
SimulatedCell::SimState& SimulatedCell::state_named(std::string_view name) {
  return states_[static_cast<std::size_t>(index_of(state_index_, name, "state"))];
}
const SimulatedCell::SimState& SimulatedCell::state_named(std::string_view name) const {
  return states_[static_cast<std::size_t>(index_of(state_index_, name, "state"))];
}

// ---------------------------------------------------------------------------------------------
// SimulationControl: the one way in

namespace {

void put_six(SimulationAnswer& answer, std::size_t first, const Vector6& v) {
  for (std::size_t i = 0; i < 6; ++i) answer.values[first + i] = v[static_cast<Eigen::Index>(i)];
}

Vector6 six_of(const SimulationCall& call, std::size_t first) {
  Vector6 v;
  for (std::size_t i = 0; i < 6; ++i) v[static_cast<Eigen::Index>(i)] = call.values[first + i];
  return v;
}

}  // namespace

SimulationAnswer SimulatedCell::call(const SimulationCall& call) {
  const std::string_view a = call.names[0], b = call.names[1], c = call.names[2];
  SimulationAnswer answer;
  switch (call.operation) {
    case SimulationOperation::working_at:
      working_at(a, b);
      return answer;
    case SimulationOperation::set_point:
      set_point(a, b, call.values[0]);
      return answer;
    case SimulationOperation::new_cycle:
      new_cycle(a);
      return answer;
    case SimulationOperation::arrived:
      arrived(a, b);
      return answer;
    case SimulationOperation::teach:
      teach(a, Pose(six_of(call, 0)));
      return answer;
    case SimulationOperation::index:
      index(a, b);
      return answer;
    case SimulationOperation::advance_working_copy:
      advance_working_copy(a, b);
      return answer;
    case SimulationOperation::end_indexing:
      end_indexing(a);
      return answer;
    case SimulationOperation::simulate_measurement_noise:
      simulate_measurement_noise(a, six_of(call, 0));
      return answer;
    case SimulationOperation::simulate_system_noise:
      simulate_system_noise(a, six_of(call, 0), six_of(call, 6));
      return answer;
    case SimulationOperation::simulate_actuator_noise:
      simulate_actuator_noise(a, six_of(call, 0));
      return answer;
    case SimulationOperation::simulate_offset:
      simulate_offset(a, six_of(call, 0));
      return answer;
    case SimulationOperation::simulate_failure:
      simulate_failure(a, call.values[0] != 0.0);
      return answer;
    case SimulationOperation::simulate_contact:
      simulate_contact(a, b, c);
      return answer;
    case SimulationOperation::simulate_input:
      simulate_input(a, b, call.values[0] != 0.0, call.values[1]);
      return answer;
    case SimulationOperation::true_location:
      put_six(answer, 0, true_location(a).vector());
      return answer;
    case SimulationOperation::true_pose:
      put_six(answer, 0, true_pose(a).vector());
      return answer;
    case SimulationOperation::true_error:
      put_six(answer, 0, true_error(a, b));
      return answer;
    case SimulationOperation::true_noise: {
      const TrueNoise noise = true_noise(a, b, c);
      put_six(answer, 0, noise.system_variance);
      put_six(answer, 6, noise.system_mean);
      put_six(answer, 12, noise.measurement);
      put_six(answer, 18, noise.actuator);
      put_six(answer, 24, noise.offset);
      return answer;
    }
    case SimulationOperation::time:
      answer.values[0] = time_s();
      return answer;
    case SimulationOperation::wait:
      wait(call.values[0]);
      return answer;
    case SimulationOperation::program_cycle:
      return answer;  // nothing changes: the truth does not know program cycles
    case SimulationOperation::start:
    case SimulationOperation::release:
    case SimulationOperation::holder:
    case SimulationOperation::break_hold:
    case SimulationOperation::hold:
      break;  // a slave's own (bus/slave.cpp)
  }
  throw std::invalid_argument(fmt::format("simulated cell: operation {} ({}) is not one it carries out",
                                          static_cast<int>(call.operation), to_string(call.operation)));
}

}  // namespace slp
