#include "language/recorded_cell.hpp"

#include <fmt/format.h>

#include <utility>

namespace slp {

namespace {

long long sensor_key(int address, int activation) {
  return static_cast<long long>(address) * 1000 + activation;
}

// A readings replay's key of a command answered from the record (4, 7, 8, 15): apart from the
// sensors' (which are below 256,000).
long long command_key(const ActuatorRequest& r) {
  return 1'000'000'000LL + static_cast<long long>(r.address) * 1'000'000 +
         static_cast<int>(r.command) * 1000 + (r.command == ActuatorCommand::read_level ? r.channel : 0);
}

bool is_move_to_state(ActuatorCommand c) {
  return c == ActuatorCommand::move_to_state || c == ActuatorCommand::move_to_state_joint ||
         c == ActuatorCommand::move_to_state_line;
}

// A move to a named state: what the stretches of a readings replay begin after.
bool is_anchor(const CellRecord& record, const RecordedExchange& e) {
  return e.kind == ExchangeKind::command && is_move_to_state(static_cast<ActuatorCommand>(e.code)) &&
         !record.actuator_request(e).state.empty();
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Recording

RecordingCell::RecordingCell(Devices& devices, SimulationControl* simulation, CellRecordWriter& writer)
    : devices_(devices), simulation_(simulation), writer_(writer) {
  writer_.begin(simulation ? "simulated" : "real");
}

SensorReply RecordingCell::read(const SensorRequest& request) {
  const SensorReply reply = devices_.read(request);
  writer_.write(request, reply);
  return reply;
}

ActuatorReply RecordingCell::command(const ActuatorRequest& request) {
  const ActuatorReply reply = devices_.command(request);
  writer_.write(request, reply);
  return reply;
}

SimulationAnswer RecordingCell::call(const SimulationCall& call) {
  const SimulationAnswer answer = simulation_->call(call);
  writer_.write(call, answer);
  return answer;
}

// ---------------------------------------------------------------------------------------------
// Replay

ReplayCell::ReplayCell(std::shared_ptr<const CellRecord> record, std::string path, ReplayMatch match,
                       const InstalledTask& task)
    : record_(std::move(record)), path_(std::move(path)), match_(match) {
  for (const Actuator& a : task.actuators()) actuator_names_.emplace(a.address(), a.name());
  for (const IoChannel& c : task.io_channels().all()) actuator_names_.emplace(c.address, c.device);
  for (const Sensor& s : task.sensors())
    sensor_names_.emplace(sensor_key(s.address(), s.activation()), s.name());
  if (match_ == ReplayMatch::readings) enter_stretch(0);
}

SimulationControl* ReplayCell::simulation() {
  return match_ == ReplayMatch::exact && record_->header.cell == "simulated" ? this : nullptr;
}

std::string ReplayCell::where(const RecordedExchange& e) const {
  return fmt::format("{}, exchange {} at byte {}", path_, &e - record_->exchanges().data() + 1, e.offset);
}

std::string ReplayCell::describe_sensor(const SensorRequest& request) const {
  const auto name = sensor_names_.find(sensor_key(request.address, request.activation));
  return "sensor " + describe(name == sensor_names_.end() ? "?" : "`" + name->second + "`", request);
}

std::string ReplayCell::describe_command(const ActuatorRequest& request) const {
  const auto name = actuator_names_.find(request.address);
  return describe(name == actuator_names_.end() ? "?" : "`" + name->second + "`", request);
}

std::string ReplayCell::describe_call(const SimulationCall& call) {
  std::string text = fmt::format("the simulator: {}", to_string(call.operation));
  for (const std::string_view name : call.names) {
    if (!name.empty()) text += fmt::format(" `{}`", name);
  }
  return text;
}

std::string ReplayCell::describe_exchange(const RecordedExchange& e) const {
  switch (e.kind) {
    case ExchangeKind::reading:
      return describe_sensor(record_->sensor_request(e));
    case ExchangeKind::command:
      return describe_command(record_->actuator_request(e));
    case ExchangeKind::call:
      return describe_call(record_->call(e));
  }
  return {};
}

void ReplayCell::depart(const std::string& message) {
  departed_ = true;
  departure_ = message;
  throw ReplayError(message);
}

template <class Request>
const RecordedExchange& ReplayCell::next_exact(const Request& request, const std::string& asked) {
  const auto& exchanges = record_->exchanges();
  if (next_ == exchanges.size()) {
    depart(
        fmt::format("the replay has nothing more to answer: the run asks {}, and the record ({}) ends "
                    "with its {} exchanges{}",
                    asked, path_, exchanges.size(),
                    record_->complete ? "" : " (it has no end: the run that wrote it did not finish)"));
  }
  // The clock is only read: a time the record was asked (by a wide trace, say) that this run does
  // not ask is passed over.
  while (next_ + 1 < exchanges.size() && exchanges[next_].kind == ExchangeKind::call &&
         exchanges[next_].code == static_cast<int>(SimulationOperation::time) &&
         !record_->same_request(exchanges[next_], request)) {
    last_time_ = record_->answer(exchanges[next_]);
    ++next_;
  }
  const RecordedExchange& e = exchanges[next_];
  if (!record_->same_request(e, request)) {
    const std::string held = describe_exchange(e);
    depart(
        fmt::format("the replay departs from the record: the run asks {}, where the record ({}) holds "
                    "{}{}; the record answers only the requests of the run that wrote it, in its order "
                    "(`--replay-match readings` serves the readings alone)",
                    asked, where(e), held,
                    held == asked ? " (the same in six digits: a number differs in its last digits)" : ""));
  }
  ++next_;
  return e;
}

SensorReply ReplayCell::read(const SensorRequest& request) {
  if (departed_) throw ReplayError(departure_);
  if (match_ == ReplayMatch::exact) {
    return record_->sensor_reply(next_exact(request, describe_sensor(request)));
  }
  const RecordedExchange& e = next_in_stretch(
      sensor_key(request.address, request.activation),
      [&](const RecordedExchange& x) { return record_->same_request(x, request); }, describe_sensor(request));
  ++next_;
  return record_->sensor_reply(e);
}

ActuatorReply ReplayCell::command(const ActuatorRequest& request) {
  const bool stop =
      request.command == ActuatorCommand::halt || request.command == ActuatorCommand::emergency_stop;
  if (departed_) {
    if (stop) return ActuatorReply{};  // the run halts at the fault: acknowledged
    throw ReplayError(departure_);
  }
  if (match_ == ReplayMatch::exact) {
    return record_->actuator_reply(next_exact(request, describe_command(request)));
  }
  const auto& exchanges = record_->exchanges();
  if (is_move_to_state(request.command) && !request.state.empty()) {
    // The record's next move of this actuator to this state, from the stretch's end on.
    for (std::size_t j = stretch_end_; j < exchanges.size(); ++j) {
      const RecordedExchange& e = exchanges[j];
      if (is_anchor(*record_, e) && e.address == request.address &&
          record_->actuator_request(e).state == request.state) {
        enter_stretch(j + 1);
        ++next_;
        return ActuatorReply{record_->actuator_reply(e).code, Pose(), 0};
      }
    }
    depart(fmt::format(
        "the replay has nothing more to answer: the run sends {}, and the record ({}) holds no "
        "further move of `{}` to {}",
        describe_command(request), path_,
        actuator_names_.count(request.address) ? actuator_names_.at(request.address) : "?", request.state));
  }
  switch (request.command) {
    case ActuatorCommand::define_state:
    case ActuatorCommand::report_pose:
    case ActuatorCommand::report_state:
    case ActuatorCommand::read_level: {
      // What the cell reported: served in its order within the stretch, as a reading.
      const RecordedExchange& e = next_in_stretch(
          command_key(request),
          [&](const RecordedExchange& x) {
            return x.kind == ExchangeKind::command && x.address == request.address &&
                   x.code == static_cast<int>(request.command) &&
                   (request.command != ActuatorCommand::read_level ||
                    record_->actuator_request(x).channel == request.channel);
          },
          describe_command(request));
      ++next_;
      return record_->actuator_reply(e);
    }
    default:
      return ActuatorReply{};  // acknowledged: what the cell would have said to a motion it never made is
                               // unknown
  }
}

SimulationAnswer ReplayCell::call(const SimulationCall& call) {
  // Only an exact replay of a simulated cell's record has the side channel (simulation()).
  if (call.operation == SimulationOperation::time) {
    // The clock is asked by the report too, after a departure or past the run the record holds:
    // the time the record told last, never a fault.
    const auto& exchanges = record_->exchanges();
    if (!departed_ && next_ < exchanges.size() && record_->same_request(exchanges[next_], call)) {
      last_time_ = record_->answer(exchanges[next_++]);
    }
    return last_time_;
  }
  if (departed_) throw ReplayError(departure_);
  return record_->answer(next_exact(call, describe_call(call)));
}

void ReplayCell::enter_stretch(std::size_t first) {
  const auto& exchanges = record_->exchanges();
  stretch_begin_ = first;
  stretch_end_ = first;
  while (stretch_end_ < exchanges.size() && !is_anchor(*record_, exchanges[stretch_end_])) ++stretch_end_;
  cursors_.clear();
}

template <class Holds>
const RecordedExchange& ReplayCell::next_in_stretch(long long key, Holds holds, const std::string& asked) {
  const auto& exchanges = record_->exchanges();
  auto [cursor, added] = cursors_.try_emplace(key, stretch_begin_);
  for (std::size_t j = cursor->second; j < stretch_end_; ++j) {
    if (holds(exchanges[j])) {
      cursor->second = j + 1;
      return exchanges[j];
    }
  }
  const std::string stretch =
      stretch_end_ < exchanges.size()
          ? fmt::format("before its next move to a state ({})", where(exchanges[stretch_end_]))
          : std::string("before the record ends");
  depart(
      fmt::format("the replay has nothing more to answer: the run asks {}, and the record ({}) holds no "
                  "further one {}: the run reads more here than the run that wrote it",
                  asked, path_, stretch));
}

}  // namespace slp
