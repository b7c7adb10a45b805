// Time, digital I/O and the simulation (language.md, *WAIT*, *Digital I/O*, *Simulation
// statements*): WAIT and the pause it makes, SET OUTPUT and WAIT FOR an input, and the SIMULATE
// statements, which set up the truth of the simulated cell (a runtime error on a real cell on the
// bus).
#include "language/evaluator_impl.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <thread>

namespace slp::evaluation {

void Evaluator::run(const WaitStatement& n, const Statement& s) {
  const double seconds = number(n.seconds);
  if (seconds < 0) throw EvaluationError(n.seconds.range, fmt::format("cannot wait {} seconds", seconds));
  pause(seconds);
  tell_.wait(s.range, seconds);
}

// Time passes: the simulated clock advances, a real cell waits in real time (a stop request heard
// every 50 ms), a dry run does not wait.
void Evaluator::pause(double seconds) {
  if (SimulationControl* sim = simulation()) {
    sim->wait(seconds);
  } else if (real_bus_cell() && !in_.options.dry_run) {
    using Clock = std::chrono::steady_clock;
    const Clock::time_point until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                       std::chrono::duration<double>(std::min(seconds, 1e9)));
    for (Clock::time_point now = Clock::now(); now < until; now = Clock::now()) {
      check_stop();
      std::this_thread::sleep_for(std::min<Clock::duration>(until - now, std::chrono::milliseconds(50)));
    }
  }
}

void Evaluator::run(const SimulateMeasurementNoiseStatement& n, const Statement& s) {
  const Vector6 v = vector(n.variance);
  if (SimulationControl* sim = simulation(s, "SIMULATE MEASUREMENT NOISE"))
    sim->simulate_measurement_noise(names_.sensor(n.sensor).name(), v);
}

void Evaluator::run(const SimulateSystemNoiseStatement& n, const Statement& s) {
  const Vector6 v = vector(n.variance);
  const Vector6 mean = n.mean ? vector(*n.mean) : Vector6::Zero();
  if (SimulationControl* sim = simulation(s, "SIMULATE SYSTEM NOISE"))
    sim->simulate_system_noise(names_.state(n.state).name(), v, mean);
}

void Evaluator::run(const SimulateActuatorNoiseStatement& n, const Statement& s) {
  const Vector6 v = vector(n.variance);
  if (SimulationControl* sim = simulation(s, "SIMULATE ACTUATOR NOISE"))
    sim->simulate_actuator_noise(names_.actuator(n.actuator).name(), v);
}

void Evaluator::run(const SimulateOffsetStatement& n, const Statement& s) {
  const Vector6 v = vector(n.offset);
  if (SimulationControl* sim = simulation(s, "SIMULATE OFFSET"))
    sim->simulate_offset(names_.state(n.state).name(), v);
}

void Evaluator::run(const SimulateContactStatement& n, const Statement& statement) {
  const Sensor& s = names_.sensor(n.sensor);
  const std::size_t attribute = names_.attribute_of(s, n.attribute);
  State& st = names_.state(n.state);
  if (SimulationControl* sim = simulation(statement, "SIMULATE CONTACT"))
    sim->simulate_contact(s.name(), s.attribute(attribute).name, st.name());
}

template <class Call>
auto Evaluator::io_call(Call&& call) {
  try {
    engine();  // reaches a cell on the bus at its first use
    return call(in_.cell->devices());
  } catch (const DeviceError&) {
    engine().halt_all(false);
    throw;
  }
}

bool Evaluator::io_level(const IoChannel& channel) {
  return io_call([&](Devices& devices) { return read_level(devices, channel); });
}

void Evaluator::run(const SetOutputStatement& n, const Statement& s) {
  const IoChannel& channel = names_.io_channel(n.channel, n.device);
  io_call([&](Devices& devices) { set_output(devices, channel, n.on); });
  tell_.io_set(s.range, channel.description(), n.on);
}

void Evaluator::run(const SensorSwitchStatement& n, const Statement& s) {
  // language.md, *Switching a sensor off and on*: the engine reads it no more (a fused servo goes on
  // without it), until it is switched on.
  const Sensor& sensor = names_.sensor(n.sensor);
  engine().switch_sensor(
      sensor, n.on,
      fmt::format("`SENSOR {} OFF` at {}:{}", sensor.name(), s.range.file_name(), s.range.begin.line));
}

void Evaluator::run(const WaitForInputStatement& n, const Statement& s) {
  const IoChannel& channel = names_.io_channel(n.channel, n.device);
  const double limit = number(n.limit);
  if (limit < 0 || limit > io_wait_limit_seconds) {
    throw EvaluationError(
        n.limit.range,
        fmt::format("the time limit of `WAIT FOR` is 0 to {} seconds, not {}", io_wait_limit_seconds, limit));
  }
  // The input is read at once and then every io_poll_seconds of simulated time, the last time at
  // the limit. A dry run walks a perfect cell: the input is there when it is waited for.
  double waited = 0.0;
  for (;;) {
    if (io_level(channel) == n.on || in_.options.dry_run) {
      tell_.io_wait(s.range, channel.description(), n.on, waited, limit, true);
      return;
    }
    if (waited >= limit) break;
    const double step = std::min(io_poll_seconds, limit - waited);
    pause(step);  // simulated time, or real time on a real cell
    waited = limit - waited - step < 1e-9 ? limit : waited + step;
    spend(1);
    check_stop();
  }
  tell_.io_wait(s.range, channel.description(), n.on, waited, limit, false);
  engine().halt_all(false);
  throw IoTimeoutError(fmt::format("`WAIT FOR` timed out: {} did not read {} within {} second{}",
                                   channel.description(), level_word(n.on), limit, limit == 1.0 ? "" : "s"));
}

void Evaluator::run(const SimulateInputStatement& n, const Statement& s) {
  const IoChannel& channel = names_.io_channel(n.channel, n.device);
  const double after = n.after ? number(*n.after) : 0.0;
  if (after < 0)
    throw EvaluationError(n.after->range, fmt::format("the delay cannot be negative ({} seconds)", after));
  if (SimulationControl* sim = simulation(s, "SIMULATE INPUT"))
    sim->simulate_input(channel.device, channel.name, n.on, after);
}

void Evaluator::run(const SimulateFailureStatement& n, const Statement& s) {
  if (SimulationControl* sim = simulation(s, "SIMULATE FAILURE"))
    sim->simulate_failure(names_.failing_device(n.sensor), true);
}

void Evaluator::run(const SimulateRecoveryStatement& n, const Statement& s) {
  if (SimulationControl* sim = simulation(s, "SIMULATE RECOVERY"))
    sim->simulate_failure(names_.failing_device(n.sensor), false);
}

// The simulation statements set up the truth of the simulated cell; a dry run walks a perfect one.
SimulationControl* Evaluator::simulation() {
  if (in_.options.dry_run) return nullptr;
  engine();  // reaches a cell on the bus at its first use
  return in_.cell->control();
}

// The same for a SIMULATE statement: on a real cell on the bus, a runtime error at the statement.
SimulationControl* Evaluator::simulation(const Statement& statement, std::string_view what) {
  engine();  // a cell on the bus is reached first: whether it is a real one
  if (!in_.options.dry_run && real_bus_cell()) {
    throw EvaluationError(
        statement.range,
        fmt::format("{} needs a simulated cell, and the cell on the bus ({}) is a real one: its slaves "
                    "announce no simulated cell",
                    what, in_.options.remote->where));
  }
  return simulation();
}

}  // namespace slp::evaluation
