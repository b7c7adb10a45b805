#include "runtime/simulation_control.hpp"

namespace slp {

namespace {

SimulationCall named(SimulationOperation operation, std::string_view a, std::string_view b = {},
                     std::string_view c = {}) {
  SimulationCall call;
  call.operation = operation;
  call.names = {a, b, c};
  return call;
}

void put_six(SimulationCall& call, std::size_t first, const Vector6& v) {
  for (std::size_t i = 0; i < 6; ++i) call.values[first + i] = v[static_cast<Eigen::Index>(i)];
}

}  // namespace

std::string_view to_string(SimulationOperation operation) {
  switch (operation) {
    case SimulationOperation::start:
      return "start";
    case SimulationOperation::working_at:
      return "working at";
    case SimulationOperation::set_point:
      return "set point";
    case SimulationOperation::new_cycle:
      return "new cycle";
    case SimulationOperation::teach:
      return "teach";
    case SimulationOperation::index:
      return "index";
    case SimulationOperation::advance_working_copy:
      return "advance the working copy";
    case SimulationOperation::end_indexing:
      return "end indexing";
    case SimulationOperation::simulate_measurement_noise:
      return "SIMULATE MEASUREMENT NOISE";
    case SimulationOperation::simulate_system_noise:
      return "SIMULATE SYSTEM NOISE";
    case SimulationOperation::simulate_actuator_noise:
      return "SIMULATE ACTUATOR NOISE";
    case SimulationOperation::simulate_offset:
      return "SIMULATE OFFSET";
    case SimulationOperation::simulate_failure:
      return "SIMULATE FAILURE";
    case SimulationOperation::true_location:
      return "true location";
    case SimulationOperation::true_pose:
      return "true pose";
    case SimulationOperation::true_error:
      return "true error";
    case SimulationOperation::true_noise:
      return "true noise";
    case SimulationOperation::time:
      return "time";
    case SimulationOperation::wait:
      return "WAIT";
    case SimulationOperation::arrived:
      return "arrived";
    case SimulationOperation::simulate_contact:
      return "SIMULATE CONTACT";
    case SimulationOperation::simulate_input:
      return "SIMULATE INPUT";
    case SimulationOperation::program_cycle:
      return "program cycle";
    case SimulationOperation::release:
      return "release";
    case SimulationOperation::holder:
      return "holder";
    case SimulationOperation::break_hold:
      return "break the hold";
    case SimulationOperation::hold:
      return "hold";
  }
  return "call";
}

SimulationCall SimulationCall::working_at(std::string_view actuator, std::string_view state) {
  return named(SimulationOperation::working_at, actuator, state);
}

SimulationCall SimulationCall::set_point(std::string_view sensor, std::string_view attribute, double value) {
  SimulationCall call = named(SimulationOperation::set_point, sensor, attribute);
  call.values[0] = value;
  return call;
}

SimulationCall SimulationCall::new_cycle(std::string_view state) {
  return named(SimulationOperation::new_cycle, state);
}

SimulationCall SimulationCall::arrived(std::string_view actuator, std::string_view state) {
  return named(SimulationOperation::arrived, actuator, state);
}

SimulationCall SimulationCall::teach(std::string_view state, const Pose& X_taught) {
  SimulationCall call = named(SimulationOperation::teach, state);
  put_six(call, 0, X_taught.vector());
  return call;
}

SimulationCall SimulationCall::index(std::string_view state, std::string_view index_state) {
  return named(SimulationOperation::index, state, index_state);
}

SimulationCall SimulationCall::advance_working_copy(std::string_view state, std::string_view index_state) {
  return named(SimulationOperation::advance_working_copy, state, index_state);
}

SimulationCall SimulationCall::end_indexing(std::string_view state) {
  return named(SimulationOperation::end_indexing, state);
}

SimulationCall SimulationCall::simulate_measurement_noise(std::string_view sensor, const Vector6& variance) {
  SimulationCall call = named(SimulationOperation::simulate_measurement_noise, sensor);
  put_six(call, 0, variance);
  return call;
}

SimulationCall SimulationCall::simulate_system_noise(std::string_view state, const Vector6& variance,
                                                     const Vector6& mean) {
  SimulationCall call = named(SimulationOperation::simulate_system_noise, state);
  put_six(call, 0, variance);
  put_six(call, 6, mean);
  return call;
}

SimulationCall SimulationCall::simulate_actuator_noise(std::string_view actuator, const Vector6& variance) {
  SimulationCall call = named(SimulationOperation::simulate_actuator_noise, actuator);
  put_six(call, 0, variance);
  return call;
}

SimulationCall SimulationCall::simulate_offset(std::string_view state, const Vector6& offset) {
  SimulationCall call = named(SimulationOperation::simulate_offset, state);
  put_six(call, 0, offset);
  return call;
}

SimulationCall SimulationCall::simulate_failure(std::string_view sensor, bool failed) {
  SimulationCall call = named(SimulationOperation::simulate_failure, sensor);
  call.values[0] = failed ? 1.0 : 0.0;
  return call;
}

SimulationCall SimulationCall::simulate_contact(std::string_view sensor, std::string_view attribute,
                                                std::string_view state) {
  return named(SimulationOperation::simulate_contact, sensor, attribute, state);
}

SimulationCall SimulationCall::simulate_input(std::string_view device, std::string_view channel, bool on,
                                              double after_s) {
  SimulationCall call = named(SimulationOperation::simulate_input, device, channel);
  call.values[0] = on ? 1.0 : 0.0;
  call.values[1] = after_s;
  return call;
}

SimulationCall SimulationCall::wait(double seconds) {
  SimulationCall call;
  call.operation = SimulationOperation::wait;
  call.values[0] = seconds;
  return call;
}

SimulationCall SimulationCall::program_cycle(int n) {
  SimulationCall call;
  call.operation = SimulationOperation::program_cycle;
  call.values[0] = n;
  return call;
}

SimulationCall SimulationCall::true_location(std::string_view state) {
  return named(SimulationOperation::true_location, state);
}

SimulationCall SimulationCall::true_pose(std::string_view actuator) {
  return named(SimulationOperation::true_pose, actuator);
}

SimulationCall SimulationCall::true_error(std::string_view actuator, std::string_view state) {
  return named(SimulationOperation::true_error, actuator, state);
}

SimulationCall SimulationCall::true_noise(std::string_view state, std::string_view sensor,
                                          std::string_view actuator) {
  return named(SimulationOperation::true_noise, state, sensor, actuator);
}

SimulationCall SimulationCall::time() {
  SimulationCall call;
  call.operation = SimulationOperation::time;
  return call;
}

Vector6 SimulationAnswer::six(std::size_t first) const {
  Vector6 v;
  for (std::size_t i = 0; i < 6; ++i) v[static_cast<Eigen::Index>(i)] = values[first + i];
  return v;
}

TrueNoise SimulationAnswer::true_noise() const {
  TrueNoise noise;
  noise.system_variance = six(0);
  noise.system_mean = six(6);
  noise.measurement = six(12);
  noise.actuator = six(18);
  noise.offset = six(24);
  return noise;
}

}  // namespace slp
