#include "bus/slave.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "bus/dds_entities.hpp"
#include "bus/device_list.hpp"
#include "bus/permissions.hpp"
#include "bus/samples.hpp"
#include "bus/wire_names.hpp"
#include "runtime/random.hpp"
#include "slp_msgs.h"

namespace slp {

using namespace bus_detail;

namespace {

Vector6 six_from(const double* from) {
  Vector6 v;
  for (int i = 0; i < 6; ++i) v[i] = from[i];
  return v;
}

void copy_six(double* to, const Vector6& v) {
  for (int i = 0; i < 6; ++i) to[i] = v[i];
}

// A bounded string of a sample, which the sender ended with '\0' (a sample that did not is cut
// at its capacity).
std::string_view name_of(const char* text, std::size_t capacity) {
  return std::string_view(text, strnlen(text, capacity));
}

constexpr int batch = 8;

}  // namespace

struct Slave::Impl {
  Impl(const BusOptions& options, CellFactory make, SlaveBehaviour how)
      : participant(options), factory(std::move(make)), behaviour(std::move(how)) {
    fault_done.assign(behaviour.faults.size(), false);
    fault_seen.assign(behaviour.faults.size(), 0);
    const auto now = Clock::now();
    for (const StreamedSensor& stream : behaviour.streams) {
      streams.push_back(Stream{
          stream, now,
          std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / stream.rate_hz))});
    }
    if (!streams.empty()) {
      stream_writer = participant.writer(
          participant.topic(&slp_msgs_msg_dds__SensorSample__desc, wire::sensor_stream_topic), true);
    }
    cell = factory(Random::default_seed);
    if (!options.security.empty()) permissions = permissions_validity(options.security);
    waitset = Entity(checked(dds_create_waitset(participant.participant()), "make a wait set", options));
    wake = Entity(
        checked(dds_create_guardcondition(participant.participant()), "make a guard condition", options));
    checked(dds_waitset_attach(waitset.get(), wake.get(), 0), "attach a guard condition", options);
    // Requests are answered as they arrive; each writer's liveliness is followed as it changes (the
    // hold's holder, docs/devices.md "One run at a time"). Set as each reader is made: nothing missed.
    dds_listener_t* listener = dds_create_listener(this);
    dds_lset_data_available(listener, &Impl::arrived);
    dds_lset_liveliness_changed(listener,
                                [](dds_entity_t, const dds_liveliness_changed_status_t status, void* self) {
                                  static_cast<Impl*>(self)->writers.changed(status);
                                });
    try {
      sensor_requests = participant.reader(
          participant.topic(&slp_msgs_msg_dds__SensorRequest__desc, wire::sensor_request_topic), false,
          listener);
      sensor_replies = participant.writer(
          participant.topic(&slp_msgs_msg_dds__SensorReply__desc, wire::sensor_reply_topic));
      commands = participant.reader(
          participant.topic(&slp_msgs_msg_dds__ActuatorCommand__desc, wire::actuator_command_topic), false,
          listener);
      acks = participant.writer(
          participant.topic(&slp_msgs_msg_dds__ActuatorAck__desc, wire::actuator_ack_topic));
      // The side channel: a simulated cell's calls and its hold, or a real cell's hold only (its
      // calls addressed to this slave alone: several real slaves may serve one cell).
      simulation_requests = participant.reader(
          participant.topic(&slp_msgs_msg_dds__SimulationRequest__desc, wire::simulation_request_topic),
          false, listener);
      simulation_replies = participant.writer(
          participant.topic(&slp_msgs_msg_dds__SimulationReply__desc, wire::simulation_reply_topic));
    } catch (...) {
      dds_delete_listener(listener);
      stop_listening();
      throw;
    }
    dds_delete_listener(listener);
  }
  ~Impl() { stop_listening(); }

  // No answer may start while the rest of the slave goes: this waits for one under way.
  void stop_listening() {
    for (const dds_entity_t reader : {sensor_requests, commands, simulation_requests}) {
      if (reader != 0) dds_set_listener(reader, nullptr);
    }
  }

  // Requests are answered on DDS's receive thread as they arrive (a listener), not handed over to
  // the serving thread: waking another thread costs more than the answer (docs/devices.md,
  // "Benchmark"). Only while `serve` runs; what came before is answered when it begins.
  static void arrived(dds_entity_t reader, void* arg) { static_cast<Impl*>(arg)->answer_arrived(reader); }
  void answer_arrived(dds_entity_t reader) {
    const std::lock_guard lock(mutex);
    if (!serving || failure) return;
    const std::size_t delayed = delayed_readings.size() + delayed_acks.size();
    try {
      if (reader == sensor_requests) answer_sensors();
      if (reader == commands) answer_commands();
      if (reader == simulation_requests) answer_simulation();
    } catch (...) {
      failure = std::current_exception();  // thrown by `serve`, on its own thread
    }
    // A reply to write later, or a failure: the serving thread's wait is cut short.
    if (failure || delayed_readings.size() + delayed_acks.size() != delayed)
      dds_set_guardcondition(wake.get(), true);
  }

  dds_return_t answer_sensors_batch() {
    void* samples[batch];
    dds_sample_info_t infos[batch];
    for (int i = 0; i < batch; ++i) samples[i] = &sensor_buffer[i];
    const dds_return_t n = dds_take(sensor_requests, samples, infos, batch, batch);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const SensorRequestSample& request = sensor_buffer[i];
      if (behaviour.serve_only && !serves_sensor(request.address, request.activation)) {
        ++ignored;  // another slave's (`--serve`)
        continue;
      }
      if (refused_by_hold(sensor_requests, infos[i].publication_handle)) {
        // Another run's cell: a reading would draw from the holder's random numbers, and a flood of
        // them (a monitor reading thousands a second) would load the holder's replies. Not
        // answered, only counted: the holder's requests come first (issue 23, item 6).
        ++refused_held;
        continue;
      }
      const InjectedFault* fault = due_fault(true, request.address, request.activation, 0);
      const SensorReply reply = cell->read(SensorRequest{request.address, request.activation});
      // Only what this slave serves is answered (docs/devices.md, "What the bus guarantees"):
      // another slave on the partition may serve the address, and a reply keyed by an address the
      // sender chose would stay in the reply topic's history.
      if (reply.terminator == device_code::no_such_device && fault == nullptr) {
        ++ignored;
        continue;
      }
      SensorReplySample out{};
      out.address = request.address;
      out.activation = request.activation;
      out.seq = request.seq;
      out.count = static_cast<std::uint32_t>(reply.count);
      for (std::size_t k = 0; k < max_sensor_attributes; ++k) out.values[k] = reply.values[k];
      out.terminator = reply.terminator;
      if (fault != nullptr) {
        if (fault->kind == InjectedFault::Kind::delay) {
          delayed_readings.push_back({deadline_after(fault->seconds), out});
          ++total;
          continue;
        }
        spoil(*fault, out.terminator, out.seq);
        if (fault->kind == InjectedFault::Kind::wrong_count)
          out.count = static_cast<std::uint32_t>(fault->number);
        if (fault->kind == InjectedFault::Kind::not_finite)
          out.values[0] = std::numeric_limits<double>::quiet_NaN();
      }
      dds_write(sensor_replies, &out);
      ++total;
    }
    return n;
  }
  // Everything waiting, not one batch: a flood must not leave a run's request behind it.
  void answer_sensors() {
    while (answer_sensors_batch() == batch) {
    }
  }

  dds_return_t answer_commands_batch() {
    void* samples[batch];
    dds_sample_info_t infos[batch];
    for (int i = 0; i < batch; ++i) samples[i] = &command_buffer[i];
    const dds_return_t n = dds_take(commands, samples, infos, batch, batch);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const CommandSample& command = command_buffer[i];
      if (behaviour.serve_only && std::find(behaviour.actuators.begin(), behaviour.actuators.end(),
                                            command.address) == behaviour.actuators.end()) {
        ++ignored;  // another slave's (`--serve`)
        continue;
      }
      AckSample out{};
      out.address = command.address;
      out.seq = command.seq;
      // Another run's cell: only what changes nothing, and the emergency stop, which anyone may send.
      const bool harmless = command.code == static_cast<int>(ActuatorCommand::report_pose) ||
                            command.code == static_cast<int>(ActuatorCommand::read_level) ||
                            command.code == static_cast<int>(ActuatorCommand::emergency_stop);
      if (!harmless && refused_by_hold(commands, infos[i].publication_handle)) {
        if (!serves_address(command.address)) {
          ++ignored;
          continue;
        }
        out.code = device_code::held;
        dds_write(acks, &out);
        ++refused_held;
        continue;
      }
      const InjectedFault* fault = due_fault(false, command.address, 0, command.code);
      if (command.code < 1 || command.code > static_cast<int>(ActuatorCommand::read_level)) {
        if (!serves_address(command.address)) {
          ++ignored;
          continue;
        }
        out.code = device_code::unknown_command;
      } else {
        ActuatorRequest request;
        request.address = command.address;
        request.command = static_cast<ActuatorCommand>(command.code);
        request.value = command.value;
        request.pose = Pose(six_from(command.pose));
        request.correction = Correction(six_from(command.correction));
        request.state = name_of(command.state, sizeof command.state);
        request.channel = command.channel;
        const ActuatorReply reply = cell->command(request);
        if (reply.code == device_code::no_such_device && fault == nullptr) {
          ++ignored;  // not this slave's (as a reading above)
          continue;
        }
        out.code = reply.code;
        copy_six(out.pose, reply.pose.vector());
        out.level = reply.level;
        if (behaviour.log != nullptr && (request.command == ActuatorCommand::halt ||
                                         request.command == ActuatorCommand::emergency_stop)) {
          *behaviour.log << fmt::format("slp slave: actuator at address {}: {} {}\n", command.address,
                                        command.code, to_string(request.command))
                         << std::flush;
        }
      }
      if (fault != nullptr) {
        if (fault->kind == InjectedFault::Kind::delay) {
          delayed_acks.push_back({deadline_after(fault->seconds), out});
          ++total;
          continue;
        }
        spoil(*fault, out.code, out.seq);
        if (fault->kind == InjectedFault::Kind::not_finite)
          out.pose[0] = std::numeric_limits<double>::quiet_NaN();
      }
      dds_write(acks, &out);
      ++total;
    }
    return n;
  }
  // Everything waiting, not one batch: a flood must not leave a run's request behind it.
  void answer_commands() {
    while (answer_commands_batch() == batch) {
    }
  }

  // One call of the side channel, carried out on the cell by the same `call` as in process
  // (SimulatedCell::call); what it returns in `out`. `start` is the slave's own: a fresh cell.
  void carry_out(const SimulationRequestSample& request, dds_instance_handle_t writer,
                 SimulationReplySample& out) {
    SimulationCall call;
    call.operation = static_cast<SimulationOperation>(request.operation);
    for (std::size_t i = 0; i < simulation_call_names; ++i)
      call.names[i] = name_of(request.names[i], sizeof request.names[i]);
    for (std::size_t i = 0; i < simulation_call_values; ++i) call.values[i] = request.values[i];
    // The hold first: a call of another participant is refused for whose cell it is, whatever it carries.
    if (answer_hold(call, writer, out)) return;
    check_values(call);
    if (call.operation == SimulationOperation::start) {
      const std::string_view a = call.names[0];
      std::uint64_t seed = 0;
      const auto [end, error] = std::from_chars(a.data(), a.data() + a.size(), seed);
      if (error != std::errc() || end != a.data() + a.size())
        throw std::invalid_argument(fmt::format("the seed `{}` is no whole number", a));
      cell = factory(seed);  // the old cell stays when the new one cannot be built
      take_hold(writer, call.names[1]);
      // A new run: the faults' moments are counted afresh.
      std::fill(fault_seen.begin(), fault_seen.end(), 0);
      cycle = 0;
      return;
    }
    if (call.operation == SimulationOperation::program_cycle) cycle = static_cast<int>(call.values[0]);
    const SimulationAnswer answer = cell->call(call);
    for (std::size_t i = 0; i < simulation_answer_values; ++i) out.values[i] = answer.values[i];
  }

  // The hold's own calls, and the hold's refusals (throws with the words); false for a call the
  // cell carries out.
  bool answer_hold(const SimulationCall& call, dds_instance_handle_t writer, SimulationReplySample& out) {
    const auto tell_hold = [&] {
      out.values[0] = hold.held ? 1.0 : 0.0;
      out.values[1] = hold.held && holder_alive() ? 1.0 : 0.0;
      out.values[2] = hold.held ? held_for_s() : 0.0;
      const std::size_t n = std::min(hold.who.size(), sizeof out.error - 1);
      if (hold.held) std::memcpy(out.error, hold.who.data(), n);
    };
    switch (call.operation) {
      case SimulationOperation::holder:
        tell_hold();
        return true;
      case SimulationOperation::break_hold:
        tell_hold();
        if (hold.held) {
          tell(fmt::format("slp slave: the hold of {} broken by an operator\n", hold.who));
          broken = hold.participant;
          hold = Hold{};
        }
        return true;
      case SimulationOperation::release: {
        const std::optional<dds_guid_t> from = sender(simulation_requests, writer);
        if (!hold.held || !from || !same_guid(*from, hold.participant))
          throw std::invalid_argument(fmt::format("release: this run does not hold {}", held_thing()));
        tell(fmt::format("slp slave: released by {}\n", hold.who));
        hold = Hold{};
        return true;
      }
      case SimulationOperation::start:
      case SimulationOperation::hold: {
        const std::optional<dds_guid_t> from = sender(simulation_requests, writer);
        if (hold.held && (!from || !same_guid(*from, hold.participant)) && holder_alive())
          throw std::invalid_argument(hold_words());
        if (call.operation == SimulationOperation::start) return false;
        take_hold(writer, call.names[1]);  // a real cell's: nothing to build
        return true;
      }
      default:
        if (refused_by_hold(simulation_requests, writer)) {
          if (!hold.held) {
            throw std::invalid_argument(
                fmt::format("{}'s hold of this run was broken by an operator: start it again", held_thing()));
          }
          throw std::invalid_argument(hold_words());
        }
        return false;
    }
  }
  void take_hold(dds_instance_handle_t writer, std::string_view who) {
    const std::optional<dds_guid_t> from = sender(simulation_requests, writer);
    if (!from) return;
    const bool same = hold.held && same_guid(*from, hold.participant);
    if (hold.held && !same)
      tell(fmt::format("slp slave: the stale hold of {} (its liveliness lost) taken over\n", hold.who));
    if (broken && same_guid(*from, *broken)) broken.reset();
    const std::string name =
        who.empty() ? std::string("a participant that did not say who it is") : std::string(who);
    if (!same) tell(fmt::format("slp slave: held by {}\n", name));
    hold = Hold{true, *from, writer, name, Clock::now()};
  }

  // The slave takes nothing on trust (docs/devices.md, "What the bus guarantees"): a call's numbers
  // are finite and within target_limit, a program cycle a whole number an int holds; anything else
  // is refused with the number's place, before the cell sees it.
  static void check_values(const SimulationCall& call) {
    if (call.operation == SimulationOperation::program_cycle) {
      const double cycle_number = call.values[0];
      if (!(cycle_number >= 0.0 && cycle_number <= std::numeric_limits<int>::max()) ||
          cycle_number != std::floor(cycle_number)) {
        throw std::invalid_argument(
            fmt::format("program cycle: the cycle number {} is no whole number from 0 to {}", cycle_number,
                        std::numeric_limits<int>::max()));
      }
      return;
    }
    for (std::size_t i = 0; i < simulation_call_values; ++i) {
      const double v = call.values[i];
      if (std::isfinite(v) && std::abs(v) <= target_limit) continue;
      throw std::invalid_argument(fmt::format("{}: value {} is {}, {}", to_string(call.operation), i + 1, v,
                                              std::isfinite(v) ? "beyond 1e6 in magnitude" : "not finite"));
    }
  }

  dds_return_t answer_simulation_batch() {
    if (simulation_requests == 0) return 0;
    void* samples[batch];
    dds_sample_info_t infos[batch];
    for (int i = 0; i < batch; ++i) samples[i] = &simulation_buffer[i];
    const dds_return_t n = dds_take(simulation_requests, samples, infos, batch, batch);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const SimulationRequestSample& request = simulation_buffer[i];
      if (!addressed_to_me(request)) {
        ++ignored;  // another slave's (a real cell's slaves answer only what is addressed to them)
        continue;
      }
      SimulationReplySample out{};
      out.client = request.client;
      out.seq = request.seq;
      keep_client(request.client);
      try {
        carry_out(request, infos[i].publication_handle, out);
      } catch (const std::exception& e) {
        out.status = 1;
        const std::string_view what = e.what();
        const std::size_t n_chars = std::min(what.size(), sizeof out.error - 1);
        std::memcpy(out.error, what.data(), n_chars);
      }
      dds_write(simulation_replies, &out);
      ++total;
    }
    return n;
  }
  // Everything waiting, not one batch: a flood must not leave a run's request behind it.
  void answer_simulation() {
    while (answer_simulation_batch() == batch) {
    }
  }

  // ---- The hold (docs/devices.md, "One run at a time"): the participant whose `start` built the
  // cell holds it; while it holds, another participant's side-channel calls, readings and commands
  // are refused (except a pose report, a level report and the emergency stop), and its own `start`
  // too unless the holder's liveliness is lost (a stale hold: the newcomer takes it). The holder
  // releases it at its run's end; an operator may break it (`slp devices --break-hold`), after which
  // the old holder is refused until it starts again.

  // The participant that wrote a request (its GUID), from the writer's matched publication; cached
  // per writer, and bounded.
  std::optional<dds_guid_t> sender(dds_entity_t reader, dds_instance_handle_t writer) {
    const auto found = senders.find(writer);
    if (found != senders.end()) return found->second;
    const std::optional<dds_guid_t> guid = participant_of(reader, writer);
    if (!guid) return std::nullopt;
    if (senders.size() >= 1024) senders.clear();
    senders.emplace(writer, *guid);
    return guid;
  }
  bool holder_alive() const { return writers.alive(simulation_requests, hold.writer); }
  double held_for_s() const { return std::chrono::duration<double>(Clock::now() - hold.since).count(); }
  // Whether a request from the writer `writer` of `reader` is refused by the hold: held by another
  // participant, or this one's hold was broken.
  bool refused_by_hold(dds_entity_t reader, dds_instance_handle_t writer) {
    if (!hold.held && !broken) return false;
    const std::optional<dds_guid_t> from = sender(reader, writer);
    if (!from) return true;  // a writer no longer matched: not the holder's to judge
    if (broken && same_guid(*from, *broken)) return true;
    return hold.held && !same_guid(*from, hold.participant);
  }
  std::string hold_words() const {
    return fmt::format(
        "{} is held by another run ({}, for {:.1f} s{}): a cell serves one run at a time; "
        "wait for that run to end, or break a stale hold with `slp devices --break-hold`",
        held_thing(), hold.who, held_for_s(), holder_alive() ? "" : ", its liveliness lost");
  }
  std::string held_thing() const {
    return behaviour.simulation ? std::string("the simulated cell") : fmt::format("the real cell of {}", me);
  }
  // Whether a side-channel call is this slave's to answer. The hold's calls (hold, release, holder,
  // break the hold) may be addressed to a real cell's slave by its words as it announces them
  // (names[2], cut to what a name carries): a real cell's slaves answer only those (several may
  // serve one cell, beside a simulated one), a simulated cell's slave every other call.
  bool addressed_to_me(const SimulationRequestSample& request) const {
    const auto operation = static_cast<SimulationOperation>(request.operation);
    const bool hold_call =
        operation == SimulationOperation::hold || operation == SimulationOperation::release ||
        operation == SimulationOperation::holder || operation == SimulationOperation::break_hold;
    const std::string_view to = hold_call ? name_of(request.names[2], sizeof request.names[2]) : "";
    if (to.empty()) return behaviour.simulation;
    return to == std::string_view(me).substr(0, sizeof request.names[2] - 1);
  }

  // Whether the slave serves the sensor (asked of its list, not read: a reading draws numbers).
  bool serves_sensor(int address, int activation) const {
    return std::find(behaviour.sensors.begin(), behaviour.sensors.end(), std::pair{address, activation}) !=
           behaviour.sensors.end();
  }

  // Whether an actuator or I/O device of the cell answers at `address` (a report of the pose, which
  // changes nothing, or of a level, asked of the cell itself).
  bool serves_address(int address) const {
    if (cell->command(ActuatorRequest::report_pose(address)).code != device_code::no_such_device) return true;
    for (int bit = 0; bit < 256; ++bit) {
      if (cell->command(ActuatorRequest::read_level(address, bit)).code != device_code::no_such_device)
        return true;
    }
    return false;
  }

  // The side channel's clients (docs/devices.md, "What the bus guarantees"): each is a key of the
  // reply topic, whose history the writer keeps for a late reader. At most max_clients are kept,
  // and none longer than client_age_s after its last call: the one called least recently is
  // unregistered, its replies dropped, so that new client keys cannot grow the slave.
  void keep_client(std::uint32_t client) {
    const auto now = Clock::now();
    const auto found =
        std::find_if(clients.begin(), clients.end(), [&](const auto& c) { return c.first == client; });
    if (found != clients.end()) {
      found->second = now;
      return;
    }
    if (clients.size() >= max_clients) {
      const auto oldest = std::min_element(clients.begin(), clients.end(),
                                           [](const auto& a, const auto& b) { return a.second < b.second; });
      forget_client(oldest->first);
      clients.erase(oldest);
    }
    clients.emplace_back(client, now);
  }
  void age_clients() {
    const auto now = Clock::now();
    const auto age = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(client_age_s));
    for (std::size_t i = 0; i < clients.size();) {
      if (now - clients[i].second > age) {
        forget_client(clients[i].first);
        clients.erase(clients.begin() + static_cast<std::ptrdiff_t>(i));
      } else {
        ++i;
      }
    }
  }
  void forget_client(std::uint32_t client) const {
    SimulationReplySample key{};
    key.client = client;
    dds_unregister_instance(simulation_replies, &key);
  }

  // The fault to make on the reply to this request (a reading of the sensor at `address` and
  // `activation`, or command `code` to the actuator at `address`), if its moment has come; marked
  // done. A fault that ends or stops the process does so here, before the request is answered.
  const InjectedFault* due_fault(bool reading, int address, int activation, int code) {
    const InjectedFault* due = nullptr;
    for (std::size_t i = 0; i < behaviour.faults.size(); ++i) {
      const InjectedFault& fault = behaviour.faults[i];
      const FaultMoment& moment = fault.moment;
      if (fault_done[i] || moment.sensor != reading || moment.address != address) continue;
      if (reading ? moment.activation != activation : moment.command != 0 && moment.command != code) continue;
      if (moment.cycle != 0 && moment.cycle != cycle) continue;
      if (++fault_seen[i] != moment.nth || due != nullptr) continue;
      fault_done[i] = true;
      due = &fault;
    }
    if (due != nullptr && due->kind == InjectedFault::Kind::exit) {
      tell(fmt::format("slp slave: ending abruptly at {} (--exit-at)\n", due->what));
      std::_Exit(137);
    }
    if (due != nullptr && due->kind == InjectedFault::Kind::freeze) {
      tell(fmt::format("slp slave: stopping itself at {} (--freeze-at)\n", due->what));
      std::raise(SIGSTOP);
      return nullptr;  // continued: the request is answered as usual
    }
    return due;
  }
  void tell(const std::string& line) const {
    if (behaviour.log != nullptr) *behaviour.log << line << std::flush;
  }
  static void spoil(const InjectedFault& fault, std::int32_t& code, std::uint32_t& seq) {
    if (fault.kind == InjectedFault::Kind::error_code) code = fault.number;
    if (fault.kind == InjectedFault::Kind::bad_code) code = 1000;
    if (fault.kind == InjectedFault::Kind::wrong_seq) seq += 0x40000000u;
  }

  // Writes the delayed replies and the stream samples that are due; the time of the next one.
  Clock::time_point write_due(Clock::time_point next) {
    const auto now = Clock::now();
    const auto flush = [&](auto& delayed, dds_entity_t writer) {
      for (std::size_t i = 0; i < delayed.size();) {
        if (delayed[i].due <= now) {
          dds_write(writer, &delayed[i].sample);
          delayed.erase(delayed.begin() + static_cast<std::ptrdiff_t>(i));
        } else {
          next = std::min(next, delayed[i].due);
          ++i;
        }
      }
    };
    flush(delayed_readings, sensor_replies);
    flush(delayed_acks, acks);
    for (Stream& stream : streams) {
      if (stream.next <= now) {
        publish(stream.sensor);
        stream.next += stream.period;
        if (stream.next <= now) stream.next = now + stream.period;  // fell behind: no burst
      }
      next = std::min(next, stream.next);
    }
    return next;
  }

  void publish(const StreamedSensor& sensor) {
    const SensorReply reply = cell->read(SensorRequest{sensor.address, sensor.activation});
    StreamSample out{};
    out.address = sensor.address;
    out.activation = sensor.activation;
    out.stamp = dds_time() - static_cast<dds_time_t>(sensor.lag_s * 1e9);
    out.count = static_cast<std::uint32_t>(reply.count);
    for (std::size_t k = 0; k < max_sensor_attributes; ++k) out.values[k] = reply.values[k];
    out.terminator = reply.terminator;
    dds_write(stream_writer, &out);
    ++streamed;
  }

  // Answers what the listener left (requests that came before serving began), writes what is due,
  // and waits for the next thing due, at most `seconds`.
  void serve_once(double seconds) {
    check_permissions();
    Clock::time_point next;
    {
      const std::lock_guard lock(mutex);
      rethrow_failure();
      answer_sensors();
      answer_commands();
      answer_simulation();
      next = write_due(deadline_after(seconds));
      if (simulation_replies != 0) age_clients();
    }
    const auto left = std::max(Clock::duration::zero(), next - Clock::now());
    dds_waitset_wait(waitset.get(), nullptr, 0,
                     std::chrono::duration_cast<std::chrono::nanoseconds>(left).count());
    dds_set_guardcondition(wake.get(), false);
    const std::lock_guard lock(mutex);
    rethrow_failure();
    write_due(Clock::now());
  }
  // A secured slave whose permissions expire stops (docs/devices.md, "A secured cell"): DDS Security
  // deletes its participant then, and every other participant refuses it, so that it would go on
  // as a process that nothing on the bus can reach while runs are told "nothing answers".
  void check_permissions() const {
    if (!permissions) return;
    const std::string problem = permissions_problem(*permissions, seconds_now());
    if (problem.empty()) return;
    throw std::runtime_error(fmt::format(
        "its permissions are no longer valid: {}: DDS Security has taken this slave off the bus (every "
        "participant of the cell refuses it), so it stops serving; have the cell's authority sign new "
        "permissions (tools/make-secure-cell) and start it again",
        problem));
  }
  void rethrow_failure() {
    if (failure) std::rethrow_exception(std::exchange(failure, nullptr));
  }

  template <class Sample>
  struct Delayed {
    Clock::time_point due;
    Sample sample;
  };
  struct Stream {
    StreamedSensor sensor;
    Clock::time_point next;
    Clock::duration period;
  };

  Participant participant;
  std::string me = this_slave();  // as the slave announces itself: a real cell's calls are addressed so
  std::optional<PermissionsValidity> permissions;  // a secured slave's, when its document gives them
  CellFactory factory;
  SlaveBehaviour behaviour;
  std::vector<bool> fault_done;
  std::vector<std::uint64_t> fault_seen;  // requests of each fault's moment seen so far this run
  int cycle = 0;                          // the run's program cycle, as its engine told (0: not yet)
  std::vector<Delayed<SensorReplySample>> delayed_readings;
  std::vector<Delayed<AckSample>> delayed_acks;
  std::vector<Stream> streams;
  dds_entity_t stream_writer = 0;
  std::atomic<std::uint64_t> streamed{0};
  std::unique_ptr<SimulatedCell> cell;
  dds_entity_t sensor_requests = 0, sensor_replies = 0, commands = 0, acks = 0;
  dds_entity_t simulation_requests = 0, simulation_replies = 0;
  Entity waitset;
  Entity wake;                 // set by the listener: a delayed reply to write, or a failure
  std::mutex mutex;            // the cell, the faults and the delayed replies: the listener's and serve's
  bool serving = false;        // under `mutex`: whether `serve` runs
  std::exception_ptr failure;  // what the listener's answer threw
  SensorRequestSample sensor_buffer[batch]{};
  CommandSample command_buffer[batch]{};
  SimulationRequestSample simulation_buffer[batch]{};
  std::atomic<std::uint64_t> total{0};
  std::atomic<std::uint64_t> ignored{0};       // requests for what the slave does not serve: no reply
  std::atomic<std::uint64_t> refused_held{0};  // requests refused because another run holds the cell
  struct Hold {
    bool held = false;
    dds_guid_t participant{};
    dds_instance_handle_t writer = 0;  // the holder's writer of side-channel requests: its liveliness
    std::string who;
    Clock::time_point since;
  };
  Hold hold;                                            // under `mutex`
  std::optional<dds_guid_t> broken;                     // under `mutex`: whose hold an operator broke
  std::map<dds_instance_handle_t, dds_guid_t> senders;  // under `mutex`
  WriterLiveliness writers;                             // of every request reader's writers
  static constexpr std::size_t max_clients = 32;
  static constexpr double client_age_s = 60.0;
  std::vector<std::pair<std::uint32_t, Clock::time_point>> clients;  // under `mutex`: the last call's time
};

Slave::Slave(const BusOptions& options, CellFactory factory, SlaveBehaviour behaviour)
    : impl_(std::make_unique<Impl>(options, std::move(factory), std::move(behaviour))) {}

Slave::~Slave() = default;

void Slave::serve(const std::function<bool()>& stop) {
  // Set and cleared under the listener's lock: once `serve` has returned, no answer is under way.
  struct Serving {
    Impl& impl;
    explicit Serving(Impl& slave) : impl(slave) { set(true); }
    ~Serving() { set(false); }
    void set(bool on) {
      const std::lock_guard lock(impl.mutex);
      impl.serving = on;
    }
  } serving(*impl_);
  while (!stop()) impl_->serve_once(0.05);
}

std::string Slave::permissions_valid_until() const {
  return impl_->permissions ? impl_->permissions->not_after : std::string();
}

std::uint64_t Slave::requests_answered() const { return impl_->total; }

std::uint64_t Slave::samples_streamed() const { return impl_->streamed; }

std::uint64_t Slave::requests_ignored() const { return impl_->ignored; }

std::uint64_t Slave::requests_refused_held() const { return impl_->refused_held; }

}  // namespace slp
