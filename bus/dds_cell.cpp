#include "bus/dds_cell.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>

#include "bus/dds_entities.hpp"
#include "bus/reply_matcher.hpp"
#include "bus/wire_names.hpp"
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

// A first sequence number no earlier client on the bus is likely to have used.
std::uint32_t random_start() {
  std::random_device device;
  return static_cast<std::uint32_t>(device());
}

bool is_motion(ActuatorCommand command) {
  switch (command) {
    case ActuatorCommand::move_to_state:
    case ActuatorCommand::move_by:
    case ActuatorCommand::move_to_state_joint:
    case ActuatorCommand::move_to_state_line:
      return true;
    default:
      return false;
  }
}

void copy_name(char* to, std::size_t capacity, std::string_view name) {
  const std::size_t n = std::min(name.size(), capacity - 1);
  if (n > 0) std::memcpy(to, name.data(), n);  // an empty view may have no data at all
  to[n] = '\0';
}

void copy_six(double* to, const Vector6& v) {
  for (int i = 0; i < 6; ++i) to[i] = v[i];
}

Vector6 six_from(const double* from) {
  Vector6 v;
  for (int i = 0; i < 6; ++i) v[i] = from[i];
  return v;
}

}  // namespace

struct DdsCell::Impl {
  explicit Impl(const BusOptions& options)
      : participant(options),
        sensors(participant, &slp_msgs_msg_dds__SensorRequest__desc, wire::sensor_request_topic,
                &slp_msgs_msg_dds__SensorReply__desc, wire::sensor_reply_topic),
        actuators(participant, &slp_msgs_msg_dds__ActuatorCommand__desc, wire::actuator_command_topic,
                  &slp_msgs_msg_dds__ActuatorAck__desc, wire::actuator_ack_topic),
        simulation(participant, &slp_msgs_msg_dds__SimulationRequest__desc, wire::simulation_request_topic,
                   &slp_msgs_msg_dds__SimulationReply__desc, wire::simulation_reply_topic),
        matcher(random_start()),
        client(random_start()) {}

  const TimeLimits& limits() const { return participant.options().limits; }
  // A lost slave (the last request went unanswered) gets the short limit until it answers again.
  double limit(double normal) const { return lost ? std::min(normal, limits().lost_s) : normal; }

  // One round trip on `channel`: false when no slave is connected or no matching reply came by
  // the limit (the slave is then taken as lost).
  template <class Request, class Reply>
  bool round_trip(Channel<Request, Reply>& channel, Request& request, int address, double limit_s,
                  Reply& reply) {
    const auto deadline = deadline_after(limit(limit_s));
    const std::uint32_t seq = matcher.send(address);
    request.seq = seq;
    if (!channel.connected(deadline) || !channel.write(request) ||
        !channel.await(deadline, reply, [&](const Reply& r) { return matcher.accept(r.address, r.seq); })) {
      matcher.give_up();
      channel.disconnect();
      lost = true;
      return false;
    }
    lost = false;
    return true;
  }

  // One call of the side channel; throws when the slave refuses it or does not answer.
  SimulationReplySample call(const SimulationCall& call) {
    SimulationRequestSample request{};
    request.client = client;
    request.operation = static_cast<int>(call.operation);
    for (const std::string_view name : call.names) {
      if (name.size() > wire::max_state_name) {
        throw std::invalid_argument(fmt::format(
            "the name `{}` is longer than the bus carries ({} characters)", name, wire::max_state_name));
      }
    }
    for (std::size_t i = 0; i < simulation_call_names; ++i)
      copy_name(request.names[i], sizeof request.names[i], call.names[i]);
    for (std::size_t i = 0; i < simulation_call_values; ++i) request.values[i] = call.values[i];
    SimulationReplySample reply{};
    const auto deadline =
        deadline_after(simulation_lost ? std::min(limits().command_s, limits().lost_s) : limits().command_s);
    const std::uint32_t seq = ++simulation_seq;
    request.seq = seq;
    const bool answered = simulation.connected(deadline) && simulation.write(request) &&
                          simulation.await(deadline, reply, [&](const SimulationReplySample& r) {
                            if (r.client == client && r.seq == seq) return true;
                            ++dropped_simulation;
                            return false;
                          });
    if (!answered) {
      simulation.disconnect();
      simulation_lost = true;
      throw std::runtime_error(fmt::format(
          "the simulated cell did not answer `{}` within {} s: is `slp slave` running on domain {}, "
          "partition `{}`?",
          to_string(call.operation), limits().command_s, participant.options().domain,
          participant.options().partition));
    }
    simulation_lost = false;
    if (reply.status != 0) throw std::invalid_argument(reply.error);
    return reply;
  }

  Participant participant;
  Channel<SensorRequestSample, SensorReplySample> sensors;
  Channel<CommandSample, AckSample> actuators;
  Channel<SimulationRequestSample, SimulationReplySample> simulation;
  ReplyMatcher matcher;
  std::uint32_t client;
  std::uint32_t simulation_seq = 0;
  std::uint64_t dropped_simulation = 0;
  bool lost = false;
  bool simulation_lost = false;  // the side channel's last call went unanswered
  double last_time_s = 0.0;      // the simulated time the slave last told
};

DdsCell::DdsCell(const BusOptions& options) : impl_(std::make_unique<Impl>(options)) {}

DdsCell::~DdsCell() = default;

SensorReply DdsCell::read(const SensorRequest& request) {
  SensorRequestSample sample{};
  sample.address = request.address;
  sample.activation = request.activation;
  SensorReplySample answer{};
  SensorReply reply;
  if (!impl_->round_trip(impl_->sensors, sample, request.address, impl_->limits().reading_s, answer)) {
    reply.terminator = device_code::no_reply;
    return reply;
  }
  reply.count = answer.count;
  const std::size_t n = std::min<std::size_t>(answer.count, max_sensor_attributes);
  for (std::size_t i = 0; i < n; ++i) reply.values[i] = answer.values[i];
  reply.terminator = answer.terminator;
  return reply;
}

ActuatorReply DdsCell::command(const ActuatorRequest& request) {
  ActuatorReply reply;
  if (request.state.size() > wire::max_state_name) {
    reply.code = device_code::bad_argument;  // cannot be carried: never sent
    return reply;
  }
  CommandSample sample{};
  sample.address = request.address;
  sample.code = static_cast<int>(request.command);
  sample.value = request.value;
  copy_six(sample.pose, request.pose.vector());
  copy_six(sample.correction, request.correction.vector());
  copy_name(sample.state, sizeof sample.state, request.state);
  AckSample answer{};
  const TimeLimits& limits = impl_->limits();
  if (!impl_->round_trip(impl_->actuators, sample, request.address,
                         is_motion(request.command) ? limits.motion_s : limits.command_s, answer)) {
    reply.code = device_code::no_reply;
    return reply;
  }
  reply.code = answer.code;
  reply.pose = Pose(six_from(answer.pose));
  return reply;
}

SimulationAnswer DdsCell::call(const SimulationCall& call) {
  SimulationAnswer answer;
  if (call.operation == SimulationOperation::time) {
    // Asked for reports after a fault too: a slave that is gone leaves the time it last told.
    try {
      impl_->last_time_s = impl_->call(call).values[0];
    } catch (const std::exception&) {
    }
    answer.values[0] = impl_->last_time_s;
    return answer;
  }
  const SimulationReplySample reply = impl_->call(call);
  for (std::size_t i = 0; i < simulation_answer_values; ++i) answer.values[i] = reply.values[i];
  return answer;
}

void DdsCell::start(std::uint64_t seed) {
  const std::string text = std::to_string(seed);
  SimulationCall call;
  call.operation = SimulationOperation::start;
  call.names[0] = text;
  impl_->call(call);
}

std::uint64_t DdsCell::dropped_replies() const {
  return impl_->matcher.dropped() + impl_->dropped_simulation;
}

}  // namespace slp
