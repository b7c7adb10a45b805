#include "bus/dds_cell.hpp"

#include <atomic>
#include <chrono>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>

#include "bus/dds_entities.hpp"
#include "bus/slave.hpp"
#include "bus/wire_names.hpp"
#include "runtime/simulated_cell.hpp"
#include "slp_msgs.h"
#include "tests/runtime/layup_cell.hpp"

using namespace slp;

namespace {

// Every test case its own domain (the cases run in parallel as processes), loopback only.
BusOptions bus_on(std::uint32_t domain) {
  BusOptions options;
  options.domain = domain;
  options.limits.reading_s = 5.0;  // generous: a limit that turns a hang into a failure
  options.limits.command_s = 5.0;
  options.limits.motion_s = 5.0;
  return options;
}

// A slave serving the lay-up cell on a thread of its own while the test talks to it.
class SlaveThread {
 public:
  explicit SlaveThread(const BusOptions& options, SlaveBehaviour behaviour = {})
      : task_(test::layup_task()),
        states_(test::layup_states()),
        slave_(
            options,
            [this](std::uint64_t seed) { return std::make_unique<SimulatedCell>(task_, states_, seed); },
            std::move(behaviour)),
        thread_([this] { slave_.serve([this] { return stop_.load(); }); }) {}
  ~SlaveThread() {
    stop_ = true;
    thread_.join();
  }

 private:
  InstalledTask task_;
  StateTable states_;
  Slave slave_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace

TEST_CASE("a reading and a command across the bus answer as the simulated cell does", "[bus]") {
  const BusOptions options = bus_on(171);
  SlaveThread slave(options);
  DdsCell bus(options);
  bus.start(5);
  const InstalledTask task = test::layup_task();
  const StateTable states = test::layup_states();
  SimulatedCell local(task, states, 5);

  const ActuatorRequest speed = ActuatorRequest::set_speed(80, 50);
  CHECK(bus.command(speed).code == local.command(speed).code);
  const ActuatorRequest pose = ActuatorRequest::report_pose(80);
  CHECK(bus.command(pose).pose == local.command(pose).pose);
  const SensorRequest camera{83, 10};
  const SensorReply remote = bus.read(camera);
  const SensorReply here = local.read(camera);
  CHECK(remote.terminator == device_success);
  CHECK(remote.count == here.count);
  CHECK(remote.values == here.values);
  const ActuatorRequest unknown = ActuatorRequest::report_state(80, "nowhere");
  CHECK(bus.command(unknown).code == device_code::unknown_state);
  CHECK(bus.time_s() == local.time_s());
}

TEST_CASE("a name the slave's simulated cell does not know is refused in its words", "[bus]") {
  const BusOptions options = bus_on(172);
  SlaveThread slave(options);
  DdsCell bus(options);
  bus.start(1);
  const InstalledTask task = test::layup_task();
  const StateTable states = test::layup_states();
  SimulatedCell local(task, states, 1);
  std::string expected;
  try {
    local.new_cycle("nowhere");
  } catch (const std::invalid_argument& e) {
    expected = e.what();
  }
  REQUIRE_FALSE(expected.empty());
  CHECK_THROWS_WITH(bus.new_cycle("nowhere"), expected);
  CHECK_THROWS_WITH(bus.new_cycle(std::string(65, 'a')),
                    Catch::Contains("is longer than the bus carries (64 characters)"));
}

TEST_CASE("with no slave on the bus every request is answered no-reply within its limit", "[bus]") {
  BusOptions options = bus_on(173);
  options.limits.reading_s = 0.3;
  options.limits.command_s = 0.3;
  options.limits.motion_s = 0.3;
  options.limits.start_s = 0.3;  // each pair's first contact waits at least this long
  DdsCell bus(options);
  const auto started = std::chrono::steady_clock::now();
  CHECK(bus.read(SensorRequest{83, 10}).terminator == device_code::no_reply);
  CHECK(bus.command(ActuatorRequest::simple(80, ActuatorCommand::halt)).code == device_code::no_reply);
  CHECK_THROWS_WITH(bus.start(1),
                    "the simulated cell did not answer `start` within 0.3 s: is `slp slave` "
                    "running on domain 173, partition `cell`?");
  // Bounded: three limits at most, with room for a slow machine.
  CHECK(std::chrono::steady_clock::now() - started < std::chrono::seconds(20));
}

TEST_CASE("two cells on different partitions do not answer each other", "[bus]") {
  BusOptions cell_a = bus_on(174);
  cell_a.partition = "cell_a";
  BusOptions cell_b = cell_a;
  cell_b.partition = "cell_b";
  cell_b.limits.reading_s = 0.3;
  cell_b.limits.command_s = 0.3;
  cell_b.limits.start_s = 0.3;
  SlaveThread slave(cell_a);
  DdsCell a(cell_a);
  DdsCell b(cell_b);
  CHECK(a.read(SensorRequest{83, 10}).terminator == device_success);
  CHECK(b.read(SensorRequest{83, 10}).terminator == device_code::no_reply);
}

TEST_CASE("a slave gone between two requests is noticed by its lost liveliness, not a time limit", "[bus]") {
  BusOptions options = bus_on(175);
  options.lease_s = 0.2;
  options.limits.reading_s = 30.0;  // far longer than the lease: only liveliness can end the wait
  options.limits.command_s = 30.0;
  auto slave = std::make_unique<SlaveThread>(options);
  DdsCell bus(options);
  CHECK(bus.read(SensorRequest{83, 10}).terminator == device_success);
  slave.reset();  // its writers go while the client is between requests
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto started = std::chrono::steady_clock::now();
  CHECK(bus.read(SensorRequest{83, 10}).terminator == device_code::slave_lost);
  CHECK(bus.command(ActuatorRequest::simple(80, ActuatorCommand::halt)).code == device_code::slave_lost);
  CHECK(std::chrono::steady_clock::now() - started < std::chrono::seconds(20));
}

TEST_CASE("malformed replies are bus faults of their own", "[bus]") {
  BusOptions options = bus_on(176);
  options.limits.reading_s = 0.5;
  options.limits.command_s = 0.5;
  SlaveBehaviour behaviour;
  using Kind = InjectedFault::Kind;
  // One fault a request: the 1st, 2nd and 3rd reading of the camera's sensor (83/10), the 1st and
  // 2nd command to puma (80); the 2nd reading of the force sensor (83/20) counts only its own.
  const auto at = [&](Kind kind, bool sensor, int address, int activation, std::uint64_t nth) {
    InjectedFault fault;
    fault.kind = kind;
    fault.moment.sensor = sensor;
    fault.moment.address = address;
    fault.moment.activation = activation;
    fault.moment.nth = nth;
    behaviour.faults.push_back(fault);
  };
  at(Kind::not_finite, true, 83, 10, 1);
  at(Kind::bad_code, true, 83, 10, 2);
  at(Kind::wrong_seq, true, 83, 10, 3);
  at(Kind::not_finite, false, 80, 0, 1);
  at(Kind::bad_code, false, 80, 0, 2);
  at(Kind::error_code, true, 83, 20, 2);
  behaviour.faults.back().number = 2;
  SlaveThread slave(options, behaviour);
  DdsCell bus(options);
  CHECK(bus.read(SensorRequest{83, 10}).terminator == device_code::value_not_finite);
  CHECK(bus.read(SensorRequest{83, 10}).terminator == device_code::code_out_of_range);
  CHECK(bus.read(SensorRequest{83, 10}).terminator == device_code::wrong_seq);
  CHECK(bus.command(ActuatorRequest::report_pose(80)).code == device_code::value_not_finite);
  CHECK(bus.command(ActuatorRequest::report_pose(80)).code == device_code::code_out_of_range);
  CHECK(bus.read(SensorRequest{83, 10}).terminator == device_success);  // the slave is back in step
  CHECK(bus.read(SensorRequest{83, 20}).terminator == device_success);
  CHECK(bus.read(SensorRequest{83, 20}).terminator == device_code::sensor_failure);
  CHECK(bus.dropped_replies() >= 1);
}

TEST_CASE("a streamed sensor is read from its latest sample, refused when older than its maximum age",
          "[bus]") {
  BusOptions options = bus_on(177);
  options.limits.max_age_s = 5.0;
  SlaveBehaviour fresh;
  fresh.streams.push_back(StreamedSensor{83, 20, 200.0, 0.0});
  SlaveBehaviour late;
  late.streams.push_back(StreamedSensor{83, 20, 200.0, 60.0});
  for (const bool stale : {false, true}) {
    options.domain = stale ? 178 : 177;
    SlaveThread slave(options, stale ? late : fresh);
    DdsCell bus(options);
    bus.start(1);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // samples have come by now
    const SensorReply reply = bus.read(SensorRequest{83, 20});
    CHECK(reply.terminator == (stale ? device_code::stale_sample : device_success));
    if (!stale) CHECK(reply.count == 1);
    // The sensor's own maximum age wins over the limits' (a devices file's MAXIMUM AGE OF).
    bus.set_max_age(83, 20, stale ? 120.0 : 1e-9);
    // A sample is judged when it is taken: those that came before the stale one's new age were
    // too old when the run began, and are refused for good; those that come after are young enough.
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    CHECK(bus.read(SensorRequest{83, 20}).terminator == (stale ? device_success : device_code::stale_sample));
  }
}

TEST_CASE(
    "a streamed sample stamped in the future or before the run is refused and counted, the newest kept wins",
    "[bus]") {
  // A forger on the stream's topic (what tests/bus/intruder does across processes): samples of the
  // force sensor (83, 20) with a value of its own and a stamp of its choosing.
  BusOptions options = bus_on(208);
  options.limits.max_age_s = 5.0;
  DdsCell bus(options);
  std::vector<std::string> alarms;
  bus.on_refused_samples([&](int address, int activation, const std::string& how) {
    alarms.push_back(std::to_string(address) + "/" + std::to_string(activation) + " " + how);
  });
  bus_detail::Participant forger(options);
  const dds_entity_t writer =
      forger.writer(forger.topic(&slp_msgs_msg_dds__SensorSample__desc, wire::sensor_stream_topic), true);
  const auto publish = [&](dds_time_t stamp, double value) {
    slp_msgs_msg_dds__SensorSample_ sample{};
    sample.address = 83;
    sample.activation = 20;
    sample.stamp = stamp;
    sample.count = 1;
    sample.values[0] = value;
    sample.terminator = device_success;
    dds_write(writer, &sample);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // received by now (one process)
  };
  // Only samples from the far future: refused, and the reading says so (it used to take them).
  publish(std::numeric_limits<dds_time_t>::max(), 666.0);
  CHECK(bus.read(SensorRequest{83, 20}).terminator == device_code::future_sample);
  publish(dds_time() + DDS_SECS(60), 666.0);  // a clock step of a minute
  CHECK(bus.read(SensorRequest{83, 20}).terminator == device_code::future_sample);
  // A good one, then one from the future again: the good one stays the reading.
  publish(dds_time(), 1.5);
  publish(std::numeric_limits<dds_time_t>::max(), 666.0);
  SensorReply reply = bus.read(SensorRequest{83, 20});
  REQUIRE(reply.terminator == device_success);
  CHECK(reply.values[0] == 1.5);
  // The newest received wins, though its stamp is older than the one before.
  publish(dds_time() - DDS_MSECS(500), 2.5);
  reply = bus.read(SensorRequest{83, 20});
  REQUIRE(reply.terminator == device_success);
  CHECK(reply.values[0] == 2.5);
  // Stamped long before the run began (older than the maximum age then): refused, displaces nothing.
  publish(0, 666.0);
  publish(dds_time() - DDS_SECS(3600), 666.0);
  reply = bus.read(SensorRequest{83, 20});
  REQUIRE(reply.terminator == device_success);
  CHECK(reply.values[0] == 2.5);
  CHECK(bus.refused_samples() == 5);
  // One alarm per kind of stamp, at its first refused sample.
  REQUIRE(alarms.size() == 2);
  CHECK(alarms[0].rfind("83/20 stamped ", 0) == 0);
  CHECK(alarms[0].find(" s ahead of the run's clock (more than the 0.05 s it allows)") != std::string::npos);
  CHECK(alarms[1].rfind("83/20 stamped 1.8", 0) == 0);
  CHECK(alarms[1].find("s ago, before the run began") != std::string::npos);
}

TEST_CASE("a slave flooding replies that match nothing cannot make a reading hang", "[bus]") {
  BusOptions options = bus_on(209);
  options.limits.reading_s = 0.5;
  options.limits.start_s = 0.5;  // the flooder answers nothing: the first reading is a first contact
  std::atomic<bool> stop{false};
  // The flooder: a reader of the requests (so that the client sees a slave) that never answers
  // one, and a writer of replies for another address (84), as fast as it can.
  std::thread flooder([&] {
    bus_detail::Participant participant(options);
    participant.reader(participant.topic(&slp_msgs_msg_dds__SensorRequest__desc, wire::sensor_request_topic));
    const dds_entity_t writer =
        participant.writer(participant.topic(&slp_msgs_msg_dds__SensorReply__desc, wire::sensor_reply_topic));
    slp_msgs_msg_dds__SensorReply_ reply{};
    reply.address = 84;
    reply.terminator = device_success;
    for (std::uint32_t seq = 0; !stop.load(); ++seq) {
      reply.seq = seq * 7919u;
      dds_write(writer, &reply);
    }
  });
  DdsCell bus(options);
  const auto started = std::chrono::steady_clock::now();
  const int terminator = bus.read(SensorRequest{83, 10}).terminator;
  const auto took = std::chrono::steady_clock::now() - started;
  stop = true;
  flooder.join();
  CHECK(terminator == device_code::no_reply);
  CHECK(bus.dropped_replies() > 0);
  CHECK(took < std::chrono::seconds(20));
}

TEST_CASE("a slave answers only while it serves", "[bus]") {
  BusOptions options = bus_on(206);
  options.limits.reading_s = 0.3;
  options.limits.start_s = 0.3;
  const InstalledTask task = test::layup_task();
  const StateTable states = test::layup_states();
  Slave slave(options,
              [&](std::uint64_t seed) { return std::make_unique<SimulatedCell>(task, states, seed); });
  {
    DdsCell before(options);
    CHECK(before.read(SensorRequest{83, 10}).terminator == device_code::no_reply);
  }
  std::atomic<bool> stop{false};
  std::thread serving([&] { slave.serve([&] { return stop.load(); }); });
  BusOptions generous = options;
  generous.limits.start_s = 10.0;  // room for discovery: a limit that turns a hang into a failure
  DdsCell during(generous);
  const int terminator = during.read(SensorRequest{83, 10}).terminator;
  stop = true;
  serving.join();
  CHECK(terminator == device_success);
  CHECK(slave.requests_answered() >= 1);
}

TEST_CASE("more than 32 streamed sensors and maximum ages are kept, a sensor not expected is told", "[bus]") {
  // The run kept at most 32 stream entries and 32 maximum ages and dropped the rest without a word
  // (issue 23, item 11): the 33rd sensor's samples were never read, its own age never applied.
  BusOptions options = bus_on(201);
  options.limits.max_age_s = 1e-9;  // every sensor's own age below decides
  DdsCell bus(options);
  std::vector<std::pair<int, int>> sensors;
  for (int i = 0; i < 40; ++i) {
    sensors.emplace_back(i, 1);
    bus.set_max_age(i, 1, 60.0);
  }
  bus.expect_sensors(sensors);
  std::vector<std::string> alarms;
  bus.on_refused_samples([&](int address, int activation, const std::string& how) {
    alarms.push_back(std::to_string(address) + "/" + std::to_string(activation) + " " + how);
  });
  bus_detail::Participant forger(options);
  const dds_entity_t writer =
      forger.writer(forger.topic(&slp_msgs_msg_dds__SensorSample__desc, wire::sensor_stream_topic), true);
  for (int i = 0; i < 41; ++i) {
    slp_msgs_msg_dds__SensorSample_ sample{};
    sample.address = i;
    sample.activation = 1;
    sample.stamp = dds_time();
    sample.count = 1;
    sample.values[0] = i;
    sample.terminator = device_success;
    dds_write(writer, &sample);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // received by now (one process)
  for (int i = 0; i < 40; ++i) {
    const SensorReply reply = bus.read(SensorRequest{i, 1});
    INFO("sensor " << i);
    REQUIRE(reply.terminator == device_success);
    CHECK(reply.values[0] == i);
  }
  // The 41st is no sensor of the task: counted and told once, not kept.
  CHECK(bus.refused_samples() == 1);
  REQUIRE(alarms.size() == 1);
  CHECK(alarms[0].rfind("40/1 a sample of a sensor the installed task has not", 0) == 0);
}
