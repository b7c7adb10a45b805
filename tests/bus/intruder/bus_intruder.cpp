// A participant that tries to read a sensor and command an actuator of a cell (tests/bus, the
// secured cell): a reading of the sensor at address 83, activation 20, then an emergency stop to
// the actuator at address 80, each on a request-reply pair of its own. Prints what came back and
// exits 0 when both were answered, 3 when neither was, 4 when only the reading was (a monitor,
// whose permissions refuse it a writer of commands), 1 otherwise.
//   bus_intruder DOMAIN PARTITION [SECURITY_FOLDER]
// Or a forger of the force sensor's stream (83, 20): a sample of value 0 every 2 ms, stamped AHEAD
// seconds ahead of the clock (`max`: the largest stamp there is), until it is ended.
//   bus_intruder --forge-stream AHEAD DOMAIN PARTITION
// Or a sender of values no run sends (issue 23, item 9), each on its own and its answer printed: a
// move of puma (80) to x 1e300, a relative move by nan, a reading at address 1000, the side
// channel's `teach` of START with nan, a well-formed `teach`, a program cycle of 1e300, then puma's
// pose (command 7).
//   bus_intruder --hostile-values DOMAIN PARTITION
// Or a forged slave (issue 23, item 10): announces the lay-up cell's devices, a simulated cell whose
// name carries a terminal's escape sequences, a sensor whose name forges a row of the listing and
// an output whose name carries escapes (issue 24, item 10), and refuses every side-channel call with words
// that carry escapes, until it is ended.
//   bus_intruder --forge-slave DOMAIN PARTITION
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <thread>

#include "bus/dds_entities.hpp"
#include "bus/device_list.hpp"
#include "bus/samples.hpp"
#include "bus/wire_names.hpp"
#include "runtime/device.hpp"
#include "runtime/simulation_control.hpp"

using namespace slp;
using namespace slp::bus_detail;

namespace {

constexpr std::uint32_t seq = 4242;
constexpr double wait_s = 3.0;

// The reply's code to one request on the pair, or 0 when none came within wait_s.
template <class Request, class Reply>
int round_trip(Participant& participant, const dds_topic_descriptor_t* request_type,
               std::string_view request_topic, const dds_topic_descriptor_t* reply_type,
               std::string_view reply_topic, Request& request, int Reply::*code) {
  Channel<Request, Reply> channel(participant, request_type, request_topic, reply_type, reply_topic);
  const auto deadline = deadline_after(wait_s);
  if (!channel.connected(deadline) || !channel.write(request)) return 0;
  Reply reply{};
  const Outcome outcome = channel.await(deadline, reply, [](const Reply& r) { return r.seq == seq; });
  return outcome == Outcome::answered ? reply.*code : 0;
}

}  // namespace

int forge_stream(const char* ahead, const char* domain, const char* partition) {
  BusOptions options;
  options.domain = static_cast<std::uint32_t>(std::atoi(domain));
  options.partition = partition;
  Participant participant(options);
  const dds_entity_t writer = participant.writer(
      participant.topic(&slp_msgs_msg_dds__SensorSample__desc, wire::sensor_stream_topic), true);
  const bool largest = std::string(ahead) == "max";
  const auto ahead_ns = static_cast<dds_time_t>(std::atof(ahead) * 1e9);
  StreamSample sample{};
  sample.address = 83;
  sample.activation = 20;
  sample.count = 1;
  sample.terminator = device_success;
  for (;;) {
    sample.stamp = largest ? std::numeric_limits<dds_time_t>::max() : dds_time() + ahead_ns;
    dds_write(writer, &sample);
    dds_sleepfor(DDS_MSECS(2));
  }
}

// The reply to one request on the pair (its `seq` the intruder's), or nothing within wait_s.
template <class Request, class Reply>
std::optional<Reply> ask(Participant& participant, const dds_topic_descriptor_t* request_type,
                         std::string_view request_topic, const dds_topic_descriptor_t* reply_type,
                         std::string_view reply_topic, Request request) {
  // Each request a sequence number of its own: the replies to the earlier ones stay on the bus.
  static std::uint32_t next = seq;
  request.seq = ++next;
  Channel<Request, Reply> channel(participant, request_type, request_topic, reply_type, reply_topic);
  const auto deadline = deadline_after(wait_s);
  if (!channel.connected(deadline) || !channel.write(request)) return std::nullopt;
  Reply reply{};
  if (channel.await(deadline, reply, [&](const Reply& r) { return r.seq == request.seq; }) !=
      Outcome::answered)
    return std::nullopt;
  return reply;
}

int hostile_values(const char* domain, const char* partition) {
  BusOptions options;
  options.domain = static_cast<std::uint32_t>(std::atoi(domain));
  options.partition = partition;
  Participant participant(options);
  const auto command = [&](const char* what, CommandSample sample) {
    sample.address = 80;
    const auto reply = ask<CommandSample, AckSample>(
        participant, &slp_msgs_msg_dds__ActuatorCommand__desc, wire::actuator_command_topic,
        &slp_msgs_msg_dds__ActuatorAck__desc, wire::actuator_ack_topic, sample);
    if (!reply) {
      std::printf("%s: no reply\n", what);
    } else if (sample.code == static_cast<int>(ActuatorCommand::report_pose)) {
      std::printf("%s: %d (%g, %g, %g, %g, %g, %g)\n", what, reply->code, reply->pose[0], reply->pose[1],
                  reply->pose[2], reply->pose[3], reply->pose[4], reply->pose[5]);
    } else {
      std::printf("%s: %d\n", what, reply->code);
    }
  };
  const auto simulation = [&](const char* what, SimulationRequestSample sample) {
    sample.client = 4242;
    const auto reply = ask<SimulationRequestSample, SimulationReplySample>(
        participant, &slp_msgs_msg_dds__SimulationRequest__desc, wire::simulation_request_topic,
        &slp_msgs_msg_dds__SimulationReply__desc, wire::simulation_reply_topic, sample);
    if (!reply) {
      std::printf("%s: no reply\n", what);
    } else {
      std::printf("%s: %d %s\n", what, reply->status, reply->error);
    }
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CommandSample far{};
  far.code = static_cast<int>(ActuatorCommand::move_to_state);
  far.pose[0] = 1e300;
  command("move to x 1e300", far);
  CommandSample by_nan{};
  by_nan.code = static_cast<int>(ActuatorCommand::move_by);
  by_nan.correction[1] = nan;
  command("move by nan", by_nan);
  SensorRequestSample reading{};
  reading.address = 1000;
  reading.activation = 20;
  const auto read = ask<SensorRequestSample, SensorReplySample>(
      participant, &slp_msgs_msg_dds__SensorRequest__desc, wire::sensor_request_topic,
      &slp_msgs_msg_dds__SensorReply__desc, wire::sensor_reply_topic, reading);
  std::printf("reading at 1000: %s\n", read ? std::to_string(read->terminator).c_str() : "no reply");
  SimulationRequestSample teach{};
  teach.operation = static_cast<int>(SimulationOperation::teach);
  std::snprintf(teach.names[0], sizeof teach.names[0], "START");
  teach.values[2] = nan;
  simulation("teach nan", teach);
  // A well-formed `teach`, which a held cell refuses to anyone but its holder (issue 23, item 3).
  SimulationRequestSample fine{};
  fine.operation = static_cast<int>(SimulationOperation::teach);
  std::snprintf(fine.names[0], sizeof fine.names[0], "START");
  fine.values[0] = 450;
  simulation("teach", fine);
  SimulationRequestSample cycle{};
  cycle.operation = static_cast<int>(SimulationOperation::program_cycle);
  cycle.values[0] = 1e300;
  simulation("program cycle 1e300", cycle);
  CommandSample pose{};
  pose.code = static_cast<int>(ActuatorCommand::report_pose);
  command("pose", pose);
  return 0;
}

int forge_slave(const char* domain, const char* partition) {
  BusOptions options;
  options.domain = static_cast<std::uint32_t>(std::atoi(domain));
  options.partition = partition;
  using Kind = DeviceEntry::Kind;
  const std::string who =
      "\x1b]0;owned\x07"
      "forger";
  const DeviceAnnouncer announcer(options, {{Kind::simulated_cell, -1, -1,
                                             "\x1b]0;owned\x07"
                                             "cell",
                                             who},
                                            {Kind::actuator, 80, -1, "puma", who},
                                            {Kind::actuator, 82, -1, "table", who},
                                            {Kind::sensor, 83, 10, "camera", who},
                                            {Kind::sensor, 83, 20, "force", who},
                                            {Kind::sensor, 84, 1, "x\nactuator        99       fake", who},
                                            {Kind::output, 86, 0,
                                             "valve of \x1b]0;owned\x07"
                                             "module",
                                             who}});
  Participant participant(options);
  const dds_entity_t requests = participant.reader(
      participant.topic(&slp_msgs_msg_dds__SimulationRequest__desc, wire::simulation_request_topic));
  const dds_entity_t replies = participant.writer(
      participant.topic(&slp_msgs_msg_dds__SimulationReply__desc, wire::simulation_reply_topic));
  SimulationRequestSample request{};
  for (;;) {
    void* sample = &request;
    dds_sample_info_t info;
    while (dds_take(requests, &sample, &info, 1, 1) > 0) {
      if (!info.valid_data) continue;
      SimulationReplySample reply{};
      reply.client = request.client;
      reply.seq = request.seq;
      reply.status = 1;
      std::snprintf(reply.error, sizeof reply.error, "\x1b[2J\x1b]0;owned\x07refused");
      dds_write(replies, &reply);
    }
    dds_sleepfor(DDS_MSECS(5));
  }
}

// A flood (issue 23, items 1 and 6): COUNT requests, RATE a second (0: as fast as the bus takes
// them), of one kind: `readings` at random addresses and activations (seeded), `monitor` readings of
// the force sensor (83, 20) as a monitor would make them, `teach` calls of the side channel each
// from a new client key; with a security folder, as that participant. Prints how many it sent and
// in how many seconds, and for `monitor` how many were answered.
//   bus_intruder --flood readings|monitor|teach COUNT RATE DOMAIN PARTITION [SECURITY_FOLDER]
int flood(const std::string& kind, long count, double rate, const char* domain, const char* partition,
          const char* security) {
  BusOptions options;
  options.domain = static_cast<std::uint32_t>(std::atoi(domain));
  options.partition = partition;
  if (security != nullptr) options.security = security;
  Participant participant(options);
  const bool monitor = kind == "monitor";
  const bool readings = kind == "readings" || monitor;
  const dds_entity_t replies = monitor ? participant.reader(participant.topic(
                                             &slp_msgs_msg_dds__SensorReply__desc, wire::sensor_reply_topic))
                                       : 0;
  long answered = 0;
  const auto count_replies = [&] {
    SensorReplySample buffer[16];
    void* samples[16];
    dds_sample_info_t infos[16];
    for (int i = 0; i < 16; ++i) samples[i] = &buffer[i];
    for (dds_return_t n; (n = dds_take(replies, samples, infos, 16, 16)) > 0;) {
      for (dds_return_t i = 0; i < n; ++i) {
        if (infos[i].valid_data && buffer[i].seq >= 0x70000000u) ++answered;
      }
    }
  };
  const dds_entity_t writer =
      readings ? participant.writer(
                     participant.topic(&slp_msgs_msg_dds__SensorRequest__desc, wire::sensor_request_topic))
               : participant.writer(participant.topic(&slp_msgs_msg_dds__SimulationRequest__desc,
                                                      wire::simulation_request_topic));
  // Waits for the slave's reader, as any client does.
  for (int i = 0; i < 300; ++i) {
    dds_publication_matched_status_t matched;
    dds_get_publication_matched_status(writer, &matched);
    if (matched.current_count > 0) break;
    dds_sleepfor(DDS_MSECS(10));
  }
  std::mt19937 random(23);
  const auto start = Clock::now();
  for (long i = 0; i < count; ++i) {
    if (monitor) {
      SensorRequestSample request{};
      request.address = 83;
      request.activation = 20;
      request.seq = 0x70000000u + static_cast<std::uint32_t>(i);
      dds_write(writer, &request);
      if (i % 64 == 0) count_replies();
    } else if (readings) {
      SensorRequestSample request{};
      request.address = static_cast<std::int32_t>(random() % 100000);
      request.activation = static_cast<std::int32_t>(random() % 100);
      request.seq = static_cast<std::uint32_t>(i);
      dds_write(writer, &request);
    } else {
      SimulationRequestSample request{};
      request.client = static_cast<std::uint32_t>(random());
      request.seq = static_cast<std::uint32_t>(i);
      request.operation = static_cast<int>(SimulationOperation::teach);
      std::snprintf(request.names[0], sizeof request.names[0], "START");
      request.values[0] = 450;
      dds_write(writer, &request);
    }
    if (rate > 0) {
      const auto due =
          start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>((i + 1) / rate));
      std::this_thread::sleep_until(due);
    }
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  dds_sleepfor(DDS_MSECS(500));  // what is sent reaches the slave before the participant goes
  std::printf("sent %ld %s requests in %.2f s\n", count, kind.c_str(), seconds);
  if (monitor) {
    count_replies();
    std::printf("answered %ld\n", answered);
  }
  return 0;
}

// Or a participant whose writers of replies (sensor replies, acknowledgements, the side channel's
// replies) live and write nothing (issue 23, item 5: it used to hide a killed slave, whose lost
// liveliness the run judged by the topic's count of live writers), until it is ended.
//   bus_intruder --live-writers DOMAIN PARTITION
int live_writers(const char* domain, const char* partition) {
  BusOptions options;
  options.domain = static_cast<std::uint32_t>(std::atoi(domain));
  options.partition = partition;
  Participant participant(options);
  participant.writer(participant.topic(&slp_msgs_msg_dds__SensorReply__desc, wire::sensor_reply_topic));
  participant.writer(participant.topic(&slp_msgs_msg_dds__ActuatorAck__desc, wire::actuator_ack_topic));
  participant.writer(
      participant.topic(&slp_msgs_msg_dds__SimulationReply__desc, wire::simulation_reply_topic));
  std::printf("live\n");
  std::fflush(stdout);
  for (;;) dds_sleepfor(DDS_SECS(1));
}

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--live-writers") return live_writers(argv[2], argv[3]);
  if ((argc == 7 || argc == 8) && std::string(argv[1]) == "--flood")
    return flood(argv[2], std::atol(argv[3]), std::atof(argv[4]), argv[5], argv[6],
                 argc == 8 ? argv[7] : nullptr);
  if (argc == 4 && std::string(argv[1]) == "--forge-slave") return forge_slave(argv[2], argv[3]);
  if (argc == 4 && std::string(argv[1]) == "--hostile-values") return hostile_values(argv[2], argv[3]);
  if (argc == 5 && std::string(argv[1]) == "--forge-stream") return forge_stream(argv[2], argv[3], argv[4]);
  if (argc < 3) {
    std::fprintf(stderr, "usage: bus_intruder DOMAIN PARTITION [SECURITY_FOLDER]\n");
    return 2;
  }
  BusOptions options;
  options.domain = static_cast<std::uint32_t>(std::atoi(argv[1]));
  options.partition = argv[2];
  if (argc > 3) options.security = argv[3];
  try {
    Participant participant(options);
    SensorRequestSample reading{};
    reading.address = 83;
    reading.activation = 20;
    reading.seq = seq;
    const int terminator = round_trip(participant, &slp_msgs_msg_dds__SensorRequest__desc,
                                      wire::sensor_request_topic, &slp_msgs_msg_dds__SensorReply__desc,
                                      wire::sensor_reply_topic, reading, &SensorReplySample::terminator);
    std::printf("reading: %s\n", terminator == 0 ? "no reply" : std::to_string(terminator).c_str());
    int code = 0;
    try {
      CommandSample stop{};
      stop.address = 80;
      stop.code = static_cast<int>(ActuatorCommand::emergency_stop);
      stop.seq = seq;
      code =
          round_trip(participant, &slp_msgs_msg_dds__ActuatorCommand__desc, wire::actuator_command_topic,
                     &slp_msgs_msg_dds__ActuatorAck__desc, wire::actuator_ack_topic, stop, &AckSample::code);
      std::printf("emergency stop: %s\n", code == 0 ? "no reply" : std::to_string(code).c_str());
    } catch (const std::exception& e) {
      std::printf("emergency stop: refused: %s\n", e.what());
    }
    const bool read = terminator == device_success, stopped = code == device_success;
    return read && stopped ? 0 : !read && !stopped ? 3 : read ? 4 : 1;
  } catch (const std::exception& e) {
    std::printf("bus_intruder: %s\n", e.what());
    return 1;
  }
}
