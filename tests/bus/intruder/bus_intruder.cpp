// A participant that tries to read a sensor and command an actuator of a cell (tests/bus, the
// secured cell): a reading of the sensor at address 83, activation 20, then an emergency stop to
// the actuator at address 80, each on a request-reply pair of its own. Prints what came back and
// exits 0 when both were answered, 3 when neither was, 4 when only the reading was (a monitor,
// whose permissions refuse it a writer of commands), 1 otherwise.
//   bus_intruder DOMAIN PARTITION [SECURITY_FOLDER]
// Or a forger of the force sensor's stream (83, 20): a sample of value 0 every 2 ms, stamped AHEAD
// seconds ahead of the clock (`max`: the largest stamp there is), until it is ended.
//   bus_intruder --forge-stream AHEAD DOMAIN PARTITION
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <string>

#include "bus/dds_entities.hpp"
#include "bus/samples.hpp"
#include "bus/wire_names.hpp"
#include "runtime/device.hpp"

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

int main(int argc, char** argv) {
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
