#include "bus/slave.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cstring>
#include <exception>
#include <string>
#include <string_view>

#include "bus/dds_entities.hpp"
#include "bus/wire_names.hpp"
#include "runtime/random.hpp"
#include "slp_msgs.h"

namespace slp {

using namespace bus_detail;
using SensorRequestSample = slp_msgs_msg_dds__SensorRequest_;
using SensorReplySample = slp_msgs_msg_dds__SensorReply_;
using CommandSample = slp_msgs_msg_dds__ActuatorCommand_;
using AckSample = slp_msgs_msg_dds__ActuatorAck_;
using SimulationRequestSample = slp_msgs_msg_dds__SimulationRequest_;
using SimulationReplySample = slp_msgs_msg_dds__SimulationReply_;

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
  Impl(const BusOptions& options, CellFactory make) : participant(options), factory(std::move(make)) {
    cell = factory(Random::default_seed);
    sensor_requests = participant.reader(
        participant.topic(&slp_msgs_msg_dds__SensorRequest__desc, wire::sensor_request_topic));
    sensor_replies =
        participant.writer(participant.topic(&slp_msgs_msg_dds__SensorReply__desc, wire::sensor_reply_topic));
    commands = participant.reader(
        participant.topic(&slp_msgs_msg_dds__ActuatorCommand__desc, wire::actuator_command_topic));
    acks =
        participant.writer(participant.topic(&slp_msgs_msg_dds__ActuatorAck__desc, wire::actuator_ack_topic));
    simulation_requests = participant.reader(
        participant.topic(&slp_msgs_msg_dds__SimulationRequest__desc, wire::simulation_request_topic));
    simulation_replies = participant.writer(
        participant.topic(&slp_msgs_msg_dds__SimulationReply__desc, wire::simulation_reply_topic));
    waitset = Entity(checked(dds_create_waitset(participant.participant()), "make a wait set", options));
    for (const dds_entity_t reader : {sensor_requests, commands, simulation_requests}) {
      const dds_entity_t condition =
          checked(dds_create_readcondition(reader, DDS_ANY_STATE), "make a read condition", options);
      checked(dds_waitset_attach(waitset.get(), condition, 0), "attach a read condition", options);
    }
  }

  int answer_sensors() {
    void* samples[batch];
    dds_sample_info_t infos[batch];
    for (int i = 0; i < batch; ++i) samples[i] = &sensor_buffer[i];
    const dds_return_t n = dds_take(sensor_requests, samples, infos, batch, batch);
    int answered = 0;
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const SensorRequestSample& request = sensor_buffer[i];
      const SensorReply reply = cell->read(SensorRequest{request.address, request.activation});
      SensorReplySample out{};
      out.address = request.address;
      out.activation = request.activation;
      out.seq = request.seq;
      out.count = static_cast<std::uint32_t>(reply.count);
      for (std::size_t k = 0; k < max_sensor_attributes; ++k) out.values[k] = reply.values[k];
      out.terminator = reply.terminator;
      dds_write(sensor_replies, &out);
      ++answered;
    }
    return answered;
  }

  int answer_commands() {
    void* samples[batch];
    dds_sample_info_t infos[batch];
    for (int i = 0; i < batch; ++i) samples[i] = &command_buffer[i];
    const dds_return_t n = dds_take(commands, samples, infos, batch, batch);
    int answered = 0;
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const CommandSample& command = command_buffer[i];
      AckSample out{};
      out.address = command.address;
      out.seq = command.seq;
      if (command.code < 1 || command.code > 13) {
        out.code = device_code::unknown_command;
      } else {
        ActuatorRequest request;
        request.address = command.address;
        request.command = static_cast<ActuatorCommand>(command.code);
        request.value = command.value;
        request.pose = Pose(six_from(command.pose));
        request.correction = Correction(six_from(command.correction));
        request.state = name_of(command.state, sizeof command.state);
        const ActuatorReply reply = cell->command(request);
        out.code = reply.code;
        copy_six(out.pose, reply.pose.vector());
      }
      dds_write(acks, &out);
      ++answered;
    }
    return answered;
  }

  // One call of the side channel, carried out on the cell by the same `call` as in process
  // (SimulatedCell::call); what it returns in `out`. `start` is the slave's own: a fresh cell.
  void carry_out(const SimulationRequestSample& request, SimulationReplySample& out) {
    SimulationCall call;
    call.operation = static_cast<SimulationOperation>(request.operation);
    for (std::size_t i = 0; i < simulation_call_names; ++i)
      call.names[i] = name_of(request.names[i], sizeof request.names[i]);
    for (std::size_t i = 0; i < simulation_call_values; ++i) call.values[i] = request.values[i];
    if (call.operation == SimulationOperation::start) {
      const std::string_view a = call.names[0];
      std::uint64_t seed = 0;
      const auto [end, error] = std::from_chars(a.data(), a.data() + a.size(), seed);
      if (error != std::errc() || end != a.data() + a.size())
        throw std::invalid_argument(fmt::format("the seed `{}` is no whole number", a));
      cell = factory(seed);  // the old cell stays when the new one cannot be built
      return;
    }
    const SimulationAnswer answer = cell->call(call);
    for (std::size_t i = 0; i < simulation_answer_values; ++i) out.values[i] = answer.values[i];
  }

  int answer_simulation() {
    void* samples[batch];
    dds_sample_info_t infos[batch];
    for (int i = 0; i < batch; ++i) samples[i] = &simulation_buffer[i];
    const dds_return_t n = dds_take(simulation_requests, samples, infos, batch, batch);
    int answered = 0;
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const SimulationRequestSample& request = simulation_buffer[i];
      SimulationReplySample out{};
      out.client = request.client;
      out.seq = request.seq;
      try {
        carry_out(request, out);
      } catch (const std::exception& e) {
        out.status = 1;
        const std::string_view what = e.what();
        const std::size_t n_chars = std::min(what.size(), sizeof out.error - 1);
        std::memcpy(out.error, what.data(), n_chars);
      }
      dds_write(simulation_replies, &out);
      ++answered;
    }
    return answered;
  }

  int serve_once(double seconds) {
    int answered = answer_sensors() + answer_commands() + answer_simulation();
    if (answered == 0) {
      dds_waitset_wait(waitset.get(), nullptr, 0, static_cast<dds_duration_t>(seconds * 1e9));
      answered = answer_sensors() + answer_commands() + answer_simulation();
    }
    total += static_cast<std::uint64_t>(answered);
    return answered;
  }

  Participant participant;
  CellFactory factory;
  std::unique_ptr<SimulatedCell> cell;
  dds_entity_t sensor_requests = 0, sensor_replies = 0, commands = 0, acks = 0;
  dds_entity_t simulation_requests = 0, simulation_replies = 0;
  Entity waitset;
  SensorRequestSample sensor_buffer[batch]{};
  CommandSample command_buffer[batch]{};
  SimulationRequestSample simulation_buffer[batch]{};
  std::uint64_t total = 0;
};

Slave::Slave(const BusOptions& options, CellFactory factory)
    : impl_(std::make_unique<Impl>(options, std::move(factory))) {}

Slave::~Slave() = default;

void Slave::serve(const std::function<bool()>& stop) {
  while (!stop()) impl_->serve_once(0.05);
}

int Slave::serve_once(double seconds) { return impl_->serve_once(seconds); }

std::uint64_t Slave::requests_answered() const { return impl_->total; }

}  // namespace slp
