#include "bus/dds_cell.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "bus/dds_entities.hpp"
#include "bus/device_list.hpp"
#include "bus/permissions.hpp"
#include "bus/reply_matcher.hpp"
#include "bus/samples.hpp"
#include "bus/wire_names.hpp"
#include "slp_msgs.h"

namespace slp {

using namespace bus_detail;

namespace {

// A first sequence number no earlier client on the bus is likely to have used.
std::uint32_t random_start() {
  std::random_device device;
  return static_cast<std::uint32_t>(device());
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

// A code a slave may send: 1–255 (a byte, as on a serial bus). Anything else is a malformed sample.
bool code_on_the_wire(int code) { return code >= 1 && code <= 255; }

bool all_finite(const double* values, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(values[i])) return false;
  }
  return true;
}

// A reading's reply (or a streamed sample) checked as the bus carries it: 99 when well-formed,
// else the bus fault (device_code::too_many_values, ...). Whether the count matches the sensor's
// definition is the engine's check, as in process.
template <class Sample>
int reading_fault(const Sample& sample) {
  if (!code_on_the_wire(sample.terminator)) return device_code::code_out_of_range;
  if (sample.count > max_sensor_attributes) return device_code::too_many_values;
  if (sample.terminator == device_success && !all_finite(sample.values, sample.count))
    return device_code::value_not_finite;
  return device_success;
}

template <class Sample>
SensorReply reply_from(const Sample& sample) {
  SensorReply reply;
  const int fault = reading_fault(sample);
  if (fault != device_success) {
    reply.terminator = fault;
    return reply;
  }
  reply.count = sample.count;
  for (std::size_t i = 0; i < reply.count; ++i) reply.values[i] = sample.values[i];
  reply.terminator = sample.terminator;
  return reply;
}

// How far a motion goes, for its time limit: the larger of its translation (mm) and its largest
// rotation (degrees, the short way round).
double distance_of(const Vector6& d) {
  double rotation = 0.0;
  for (int i = 3; i < 6; ++i) {
    const double turn = std::remainder(d[i], 360.0);
    rotation = std::max(rotation, std::abs(turn));
  }
  return std::max(std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), rotation);
}

// Whether this process itself stood still (docs/devices.md, "Liveliness"): a thread that ticks every
// 20 ms on the monotonic clock. A process stopped (SIGSTOP, a debugger, a VM paused) stops every
// thread, DDS's too; when it goes on, the slave's writers may seem to have lost their lease, and
// a reply's limit to have run out, only because this process heard nothing meanwhile. A gap in
// the ticks longer than `stall_s` is such a stall; it is told apart from a lost slave by that.
class StallWatch {
 public:
  StallWatch() : last_tick_(now_ns()), thread_([this] { tick(); }) {}
  ~StallWatch() {
    stop_ = true;
    thread_.join();
  }
  StallWatch(const StallWatch&) = delete;
  StallWatch& operator=(const StallWatch&) = delete;

  // Whether the process stood still at some moment since `since` (a Clock time), or stands still
  // now (the ticking thread has not run since it went on).
  bool stalled_since(Clock::time_point since) const {
    const std::int64_t now = now_ns();
    if (now - last_tick_.load() > stall_ns) return true;
    return last_stall_end_.load() >= since.time_since_epoch().count() && last_stall_end_.load() != 0;
  }
  // How long the last stall lasted, seconds.
  double last_stall_s() const { return static_cast<double>(last_stall_length_.load()) * 1e-9; }

 private:
  static constexpr std::int64_t stall_ns =
      250'000'000;  // 0.25 s: no sleep of 20 ms overshoots so far unloaded
  static std::int64_t now_ns() { return Clock::now().time_since_epoch().count(); }
  void tick() {
    while (!stop_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      const std::int64_t now = now_ns();
      const std::int64_t gap = now - last_tick_.load();
      if (gap > stall_ns) {
        last_stall_length_ = gap;
        last_stall_end_ = now;
      }
      last_tick_ = now;
    }
  }
  std::atomic<std::int64_t> last_tick_;
  std::atomic<std::int64_t> last_stall_end_{0};
  std::atomic<std::int64_t> last_stall_length_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// For tests of joining afresh (docs/devices.md, "Discovery"): the first N joins of this process's
// cells (the environment's SLP_BUS_TEST_STALLED_JOINS, 0 without it) are made in a partition no
// slave can serve (its name has a `/`, which no partition name may), so that their first contact
// stalls as a lost discovery does: nothing of the slaves' is ever matched.
bool stalled_join() {
  static std::atomic<int> left = [] {
    const char* n = std::getenv("SLP_BUS_TEST_STALLED_JOINS");
    return n != nullptr ? std::atoi(n) : 0;
  }();
  return left.fetch_sub(1) > 0;
}

BusOptions joined_options(const BusOptions& options, bool stalled) {
  BusOptions joined = options;
  if (stalled) joined.partition += "/stalled";
  return joined;
}

// What a run has on the bus: its participant, the request-reply pairs and the stream's reader.
// Made afresh when a first contact stalls (DdsCell::discover).
struct Joined {
  explicit Joined(const BusOptions& options)
      : participant(joined_options(options, stalled_join())),
        sensors(participant, &slp_msgs_msg_dds__SensorRequest__desc, wire::sensor_request_topic,
                &slp_msgs_msg_dds__SensorReply__desc, wire::sensor_reply_topic),
        actuators(participant, &slp_msgs_msg_dds__ActuatorCommand__desc, wire::actuator_command_topic,
                  &slp_msgs_msg_dds__ActuatorAck__desc, wire::actuator_ack_topic),
        simulation(participant, &slp_msgs_msg_dds__SimulationRequest__desc, wire::simulation_request_topic,
                   &slp_msgs_msg_dds__SimulationReply__desc, wire::simulation_reply_topic),
        stream_reader(participant.reader(
            participant.topic(&slp_msgs_msg_dds__SensorSample__desc, wire::sensor_stream_topic), true)) {}

  Participant participant;
  Channel<SensorRequestSample, SensorReplySample> sensors;
  Channel<CommandSample, AckSample> actuators;
  Channel<SimulationRequestSample, SimulationReplySample> simulation;
  dds_entity_t stream_reader = 0;
};

}  // namespace

struct DdsCell::Impl {
  explicit Impl(const BusOptions& bus_options)
      : options(bus_options),
        bus(std::make_unique<Joined>(options)),
        matcher(random_start()),
        client(random_start()),
        run_start_s(static_cast<double>(dds_time()) * 1e-9) {
    if (!options.security.empty()) permissions = permissions_validity(options.security);
  }

  // Leaves the bus and joins it afresh: this participant's readers and writers go (and with them
  // the process's DDS participant, when no other part of it is on the domain), new ones are made
  // and discovered anew. Before the first request only: the hold a `start` takes is the
  // participant's.
  void rejoin() {
    bus.reset();
    bus = std::make_unique<Joined>(options);
  }

  // What is wrong with this run's own permissions now (docs/devices.md, "A secured cell"), or
  // nothing: they were valid when it joined, but may expire while it runs, when DDS Security takes
  // it off the bus and every request goes unanswered.
  std::string own_permissions_problem() const {
    return permissions ? permissions_problem(*permissions, seconds_now()) : std::string();
  }

  const TimeLimits& limits() const { return options.limits; }
  // A lost slave (the last request went unanswered) gets the short limit until it answers again;
  // a pair's first contact (no reply taken on it yet) at least the start limit, for discovery.
  double limit(bool slave_lost, bool ever_answered, double normal) const {
    if (slave_lost) return std::min(normal, limits().lost_s);
    return ever_answered ? normal : std::max(normal, limits().start_s);
  }

  // One round trip on `channel`: device_success, or the bus fault that ended it. A slave whose
  // writers lost liveliness (its lease ran out while the engine was busy elsewhere, or during the
  // wait) is a fault at once; no slave connected or no matching reply by the limit is no_reply,
  // or wrong_seq when only replies with a number never sent came. After a fault the slave is taken
  // as lost until it answers again.
  template <class Request, class Reply>
  int round_trip(Channel<Request, Reply>& channel, Request& request, int address, double limit_s,
                 Reply& reply) {
    const auto sent = Clock::now();
    if (channel.ever_connected() && !alive_or_own_stall(channel, address, sent))
      return fail(channel, device_code::slave_lost);
    const double limit_of_pair = limit(lost, channel.ever_answered(), limit_s);
    auto deadline = deadline_after(limit_of_pair);
    const std::uint32_t seq = matcher.send(address);
    const std::uint64_t out_of_step = matcher.out_of_step();
    request.seq = seq;
    if (!channel.connected(deadline, !stalled_lately(sent)) || !channel.write(request)) {
      return fail(channel, gone || (channel.ever_connected() && !channel.alive(address))
                               ? device_code::slave_lost
                               : device_code::no_reply);
    }
    for (bool extended = false;;) {
      switch (channel.await(
          deadline, reply, [&](const Reply& r) { return matcher.accept(r.address, r.seq); }, address,
          !stalled_lately(sent))) {
        case Outcome::answered:
          lost = false;
          gone = false;
          return device_success;
        case Outcome::lost:
          if (stalled_lately(sent)) continue;  // waits on, by the limit alone
          return fail(channel, device_code::slave_lost);
        case Outcome::timed_out:
          break;
      }
      // The limit ran out while this process stood still, or just after (DDS catching up): the
      // slave had no fair chance, and gets its whole limit again, once.
      if (extended || !stalled_lately(sent)) break;
      extended = true;
      deadline = deadline_after(limit_of_pair);
    }
    return fail(channel,
                matcher.out_of_step() > out_of_step ? device_code::wrong_seq : device_code::no_reply);
  }

  // Whether the slave of `device` may be taken as alive (docs/devices.md, "Liveliness"): its writer
  // is, or this process itself stood still lately (since a grace before `since`: DDS declares a
  // lease lost when its own threads go on, a moment later), when a lost lease means only that
  // nothing was heard meanwhile. A slave's writer regains its liveliness only when it next writes,
  // so the request is sent and its time limit, not the lease, judges the slave.
  template <class Channel>
  bool alive_or_own_stall(Channel& channel, int device, Clock::time_point since) {
    return channel.alive(device) || stalled_lately(since);
  }
  bool stalled_lately(Clock::time_point since) const {
    const double grace_s = std::max(1.0, 2.0 * options.lease_s);
    return stall.stalled_since(
        since - std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(grace_s)));
  }

  template <class Channel>
  int fail(Channel& channel, int code) {
    if (!own_permissions_problem().empty()) code = device_code::permissions_expired;
    matcher.give_up();
    channel.disconnect();
    lost = true;
    if (code == device_code::slave_lost) gone = true;
    return code;
  }

  // What the run has of a streamed sensor (devices.md, "Streamed sensors"): the sample received
  // last of those it accepted, and the samples it refused on arrival.
  struct Streamed {
    int address = -1;
    int activation = 0;
    bool heard = false;     // whether a sample of it ever came: the sensor is streamed
    bool accepted = false;  // whether `sample` holds one
    StreamSample sample{};
    std::uint64_t refused_future = 0;  // stamped beyond the clock tolerance ahead of the run's clock
    std::uint64_t refused_early = 0;   // stamped before the run began by more than the maximum age
  };
  // The sensor at `address` and `activation`, if its slave streams it: every sample that arrived is
  // taken first, and kept or refused.
  const Streamed* latest_stream(int address, int activation) {
    // Bounded: a slave streaming faster than this takes cannot keep a reading here.
    for (int round = 0; round < 16; ++round) {
      void* samples[stream_batch];
      dds_sample_info_t infos[stream_batch];
      for (int i = 0; i < stream_batch; ++i) samples[i] = &stream_buffer[i];
      const dds_return_t n = dds_take(bus->stream_reader, samples, infos, stream_batch, stream_batch);
      for (dds_return_t i = 0; i < n; ++i) {
        if (infos[i].valid_data) keep(stream_buffer[i]);
      }
      if (n < stream_batch) break;
    }
    for (const Streamed& entry : streams) {
      if (entry.address == address && entry.activation == activation && entry.heard) return &entry;
    }
    return nullptr;
  }
  // The newest sample received wins, not the one with the largest stamp: a stamp is whatever its
  // sender wrote, and one from the far future would otherwise hold the sensor for good. A sample
  // stamped ahead of the run's clock by more than the tolerance, or so long before the run began
  // that it was too old already then, is refused and counted, and displaces nothing.
  void keep(const StreamSample& sample) {
    Streamed* entry = nullptr;
    for (std::size_t i = 0; i < streams.size() && entry == nullptr; ++i) {
      if (streams[i].address == sample.address && streams[i].activation == sample.activation)
        entry = &streams[i];
    }
    if (entry == nullptr && sensors_expected) {
      // Not a sensor of the installed task: no reading asks for it. Counted, and told once, not
      // kept (a forger's random addresses cannot grow the run).
      if (foreign_samples++ == 0 && on_refused) {
        on_refused(sample.address, sample.activation,
                   "a sample of a sensor the installed task has not: another slave's or a forger's (each one "
                   "is counted, none is read)");
      }
      return;
    }
    if (entry == nullptr) {
      streams.push_back(Streamed{sample.address, sample.activation});
      entry = &streams.back();
    }
    entry->heard = true;
    // In doubles: a stamp is any 64-bit number, and a difference of two may overflow.
    const double stamp_s = static_cast<double>(sample.stamp) * 1e-9;
    const double now_s = static_cast<double>(dds_time()) * 1e-9;
    if (!(stamp_s - now_s <= limits().clock_tolerance_s)) {
      if (entry->refused_future++ == 0) alarm(*entry, stamp_s - now_s, true);
      return;
    }
    if (stamp_s < run_start_s - max_age(sample.address, sample.activation)) {
      if (entry->refused_early++ == 0) alarm(*entry, now_s - stamp_s, false);
      return;
    }
    entry->sample = sample;
    entry->accepted = true;
  }
  void alarm(const Streamed& entry, double seconds, bool future) {
    if (!on_refused) return;
    constexpr const char* why =
        ": the slave's clock is off, or another participant forges samples (each one refused is counted, "
        "none "
        "is read)";
    on_refused(entry.address, entry.activation,
               future
                   ? fmt::format("stamped {:.3g} s ahead of the run's clock (more than the {} s it allows){}",
                                 seconds, limits().clock_tolerance_s, why)
                   : fmt::format("stamped {:.3g} s ago, before the run began{}", seconds, why));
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
    const double limit_s = limit(simulation_lost, bus->simulation.ever_answered(), limits().command_s);
    auto deadline = deadline_after(limit_s);
    const auto sent = Clock::now();
    const std::uint32_t seq = ++simulation_seq;
    request.seq = seq;
    const bool gone = bus->simulation.ever_connected() && !alive_or_own_stall(bus->simulation, -1, sent);
    Outcome outcome = Outcome::lost;
    if (!gone &&
        (!bus->simulation.connected(deadline, !stalled_lately(sent)) || !bus->simulation.write(request))) {
      outcome = Outcome::timed_out;
    } else if (!gone) {
      for (bool extended = false;;) {
        outcome = bus->simulation.await(
            deadline, reply,
            [&](const SimulationReplySample& r) {
              if (r.client == client && r.seq == seq) return true;
              ++dropped_simulation;
              return false;
            },
            -1, !stalled_lately(sent));
        if (outcome == Outcome::lost && stalled_lately(sent)) continue;  // by the limit alone
        if (outcome == Outcome::timed_out && !extended && stalled_lately(sent)) {
          extended = true;  // the limit ran out while this process stood still: once more
          deadline = deadline_after(limit_s);
          continue;
        }
        break;
      }
    }
    if (outcome == Outcome::lost) {
      bus->simulation.disconnect();
      simulation_lost = true;
      throw std::runtime_error(fmt::format(
          "the simulated cell lost liveliness before answering `{}`: its slave on domain {}, partition `{}` "
          "showed no sign of life within its lease",
          to_string(call.operation), options.domain, options.partition));
    }
    if (outcome != Outcome::answered && !own_permissions_problem().empty()) {
      bus->simulation.disconnect();
      simulation_lost = true;
      throw std::runtime_error(fmt::format(
          "the simulated cell did not answer `{}`: this run's own permissions expired while it ran ({}), so "
          "DDS "
          "Security took it off the bus and every participant of the cell refuses it; have the cell's "
          "authority sign new permissions (tools/make-secure-cell)",
          to_string(call.operation), own_permissions_problem()));
    }
    if (outcome != Outcome::answered) {
      bus->simulation.disconnect();
      simulation_lost = true;
      throw std::runtime_error(fmt::format(
          "the simulated cell did not answer `{}` within {} s: is `slp slave` running on domain {}, "
          "partition `{}`?",
          to_string(call.operation), limit_s, options.domain, options.partition));
    }
    simulation_lost = false;
    // The sender may not have ended the text: at most its capacity is read.
    if (reply.status != 0)
      throw std::invalid_argument(std::string(reply.error, strnlen(reply.error, sizeof reply.error)));
    return reply;
  }

  // What a motion's time limit needs of an actuator (devices.md, "Time limits"): its last set
  // speed, and where it was last told to be (or reported being).
  struct Motion {
    bool pose_known = false;
    Vector6 pose = Vector6::Zero();
    double speed_percent = 100.0;
  };
  Motion& motion_of(int address) { return motions[static_cast<std::size_t>(std::clamp(address, 0, 255))]; }

  double motion_limit(const ActuatorRequest& request) {
    const double floor = limits().speed_floor;
    if (!(floor > 0.0)) return limits().motion_s;
    const Motion& motion = motion_of(request.address);
    double distance = 0.0;
    if (request.command == ActuatorCommand::move_by) {
      distance = distance_of(request.correction.vector());
    } else if (motion.pose_known) {
      distance = distance_of(request.pose.vector() - motion.pose);
    }
    if (!(motion.speed_percent > 0.0) || !std::isfinite(distance)) return limits().motion_s;
    return std::min(limits().motion_s + distance / (floor * motion.speed_percent / 100.0), 86400.0);
  }

  // What an acknowledged command tells of the actuator's speed and pose.
  void acknowledged(const ActuatorRequest& request, const ActuatorReply& reply) {
    Motion& motion = motion_of(request.address);
    switch (request.command) {
      case ActuatorCommand::set_speed:
        motion.speed_percent = request.value;
        break;
      case ActuatorCommand::report_pose:
      case ActuatorCommand::define_state:
        motion.pose = reply.pose.vector();
        motion.pose_known = true;
        break;
      case ActuatorCommand::move_to_state:
      case ActuatorCommand::move_to_state_joint:
      case ActuatorCommand::move_to_state_line:
        motion.pose = request.pose.vector();
        motion.pose_known = true;
        break;
      default:  // a relative move's distance is its correction's: the pose held is not moved
        break;
    }
  }

  // A streamed sensor's maximum age: its own (set_max_age), or the limits'.
  double max_age(int address, int activation) const {
    for (const Age& age : ages) {
      if (age.address == address && age.activation == activation) return age.seconds;
    }
    return limits().max_age_s;
  }
  struct Age {
    int address = -1;
    int activation = 0;
    double seconds = 0.0;
  };

  std::array<Motion, 256> motions{};
  std::vector<Age> ages;  // set before the run (set_max_age), as many as the devices file has

  StallWatch stall;

  BusOptions options;
  std::unique_ptr<Joined> bus;
  static constexpr int stream_batch = 8;
  StreamSample stream_buffer[stream_batch]{};
  // The streamed sensors: the installed task's (expect_sensors), made before the run; without them,
  // each sensor as its first sample comes.
  std::vector<Streamed> streams;
  bool sensors_expected = false;
  std::uint64_t foreign_samples = 0;     // samples of a sensor not expected
  bool started = false;                  // `start` answered: the cell is this run's (released at the end)
  std::vector<std::string> held_slaves;  // the real cell's slaves whose hold this run took (released too)
  ReplyMatcher matcher;
  std::uint32_t client;
  std::uint32_t simulation_seq = 0;
  std::uint64_t dropped_simulation = 0;
  bool lost = false;
  // The slave lost liveliness on some pair: a pair not yet connected says so too, after the short limit.
  bool gone = false;
  bool simulation_lost = false;  // the side channel's last call went unanswered
  double last_time_s = 0.0;      // the simulated time the slave last told
  double run_start_s;            // when this client joined, seconds since 1970 on its clock
  RefusedSamples on_refused;
  std::optional<PermissionsValidity> permissions;  // this run's own, when secured (and readable)
};

DdsCell::DdsCell(const BusOptions& options) : impl_(std::make_unique<Impl>(options)) {}

DdsCell::~DdsCell() {
  // The explicit release at the run's end (docs/devices.md, "One run at a time"): the next run
  // need not wait for this one's participant to be seen gone. Not when the slave is lost.
  const auto release = [&](const std::string& slave) {
    if (impl_->simulation_lost) return;
    try {
      SimulationCall call;
      call.operation = SimulationOperation::release;
      call.names[2] = slave;
      impl_->call(call);
    } catch (const std::exception&) {
    }
  };
  if (impl_->started) release({});
  for (const std::string& slave : impl_->held_slaves) release(slave);
}

SensorReply DdsCell::read(const SensorRequest& request) {
  // A streamed sensor: its latest sample, when young enough (devices.md, "Streamed sensors").
  if (const Impl::Streamed* streamed = impl_->latest_stream(request.address, request.activation)) {
    const double age_s =
        (static_cast<double>(dds_time()) - static_cast<double>(streamed->sample.stamp)) * 1e-9;
    if (streamed->accepted && age_s <= impl_->max_age(request.address, request.activation))
      return reply_from(streamed->sample);
    SensorReply reply;
    reply.terminator = !streamed->accepted && streamed->refused_future > 0 ? device_code::future_sample
                                                                           : device_code::stale_sample;
    return reply;
  }
  SensorRequestSample sample{};
  sample.address = request.address;
  sample.activation = request.activation;
  SensorReplySample answer{};
  if (const int fault =
          impl_->round_trip(impl_->bus->sensors, sample, request.address, impl_->limits().reading_s, answer);
      fault != device_success) {
    SensorReply reply;
    reply.terminator = fault;
    return reply;
  }
  return reply_from(answer);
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
  sample.channel = request.channel;
  AckSample answer{};
  const TimeLimits& limits = impl_->limits();
  if (const int fault = impl_->round_trip(
          impl_->bus->actuators, sample, request.address,
          is_motion(request.command) ? impl_->motion_limit(request) : limits.command_s, answer);
      fault != device_success) {
    reply.code = fault;
    return reply;
  }
  if (!code_on_the_wire(answer.code)) {
    reply.code = device_code::code_out_of_range;
  } else if (!all_finite(answer.pose, 6)) {
    reply.code = device_code::value_not_finite;
  } else {
    reply.code = answer.code;
    reply.pose = Pose(six_from(answer.pose));
    reply.level = answer.level;
    if (reply.code == device_success) impl_->acknowledged(request, reply);
  }
  return reply;
}

void DdsCell::set_max_age(int address, int activation, double seconds) {
  for (Impl::Age& age : impl_->ages) {
    if (age.address == address && age.activation == activation) {
      age.seconds = seconds;
      return;
    }
  }
  impl_->ages.push_back(Impl::Age{address, activation, seconds});
}

void DdsCell::expect_sensors(const std::vector<std::pair<int, int>>& sensors) {
  impl_->sensors_expected = true;
  impl_->streams.clear();
  for (const auto& [address, activation] : sensors)
    impl_->streams.push_back(Impl::Streamed{address, activation});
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
  if (call.operation == SimulationOperation::program_cycle) {
    // Told for the slave's counting only: a slave gone shows at the next device request instead,
    // as a device fault at its statement.
    try {
      impl_->call(call);
    } catch (const std::exception&) {
    }
    return answer;
  }
  const SimulationReplySample reply = impl_->call(call);
  for (std::size_t i = 0; i < simulation_answer_values; ++i) answer.values[i] = reply.values[i];
  return answer;
}

void DdsCell::start(std::uint64_t seed) {
  const std::string text = std::to_string(seed);
  const std::string who = this_slave();  // "host pid 1234": the holder's name in the slave's words
  SimulationCall call;
  call.operation = SimulationOperation::start;
  call.names[0] = text;
  call.names[1] = std::string_view(who).substr(0, wire::max_state_name - 1);
  impl_->call(call);
  impl_->started = true;
}

DdsCell::Discovery DdsCell::discover(double seconds, bool actuators, bool sensors, bool simulated) {
  // A discovery lost is the whole of a remote participant's readers or writers (docs/devices.md,
  // "Discovery"): one pair discovered shows that the slaves' were received, and a pair still
  // missing then is one no slave serves (a forger's cell, a vendor's adapter), which its first
  // request tells. So the wait ends at the first pair discovered.
  const auto undiscovered = [&] {
    Joined& bus = *impl_->bus;
    const auto now = Clock::now();  // each pair asked once, without waiting
    std::vector<std::string> missing;
    if (actuators && !bus.actuators.connected(now)) missing.emplace_back("the actuators' commands");
    if (sensors && !bus.sensors.connected(now)) missing.emplace_back("the sensors' readings");
    if (simulated && !bus.simulation.connected(now))
      missing.emplace_back("the simulated cell's side channel");
    return missing;
  };
  const std::size_t pairs = (actuators ? 1 : 0) + (sensors ? 1 : 0) + (simulated ? 1 : 0);
  const auto wait = [&](Clock::time_point until) {
    for (;;) {
      std::vector<std::string> missing = undiscovered();
      if (missing.size() < pairs || Clock::now() >= until) return missing;
      dds_sleepfor(DDS_MSECS(2));
    }
  };
  Discovery discovery;
  if (pairs == 0) return discovery;
  const auto end = deadline_after(seconds);
  if (wait(deadline_after(seconds / 2)).size() < pairs) return discovery;
  impl_->rejoin();
  discovery.rejoined = true;
  std::vector<std::string> missing = wait(end);
  if (missing.size() == pairs) discovery.undiscovered = std::move(missing);
  return discovery;
}

namespace {

DdsCell::Hold hold_of(const SimulationReplySample& reply) {
  DdsCell::Hold hold;
  hold.held = reply.values[0] != 0.0;
  hold.alive = reply.values[1] != 0.0;
  hold.seconds = reply.values[2];
  hold.holder = std::string(reply.error, strnlen(reply.error, sizeof reply.error));
  return hold;
}

}  // namespace

namespace {

// A real cell's slave as a call names it (names[2]): its words, cut to what a name carries.
std::string_view addressed(const std::string& slave) {
  return std::string_view(slave).substr(0, wire::max_state_name);
}

}  // namespace

DdsCell::Hold DdsCell::hold(const std::string& slave) {
  SimulationCall call;
  call.operation = SimulationOperation::holder;
  call.names[2] = addressed(slave);
  return hold_of(impl_->call(call));
}

DdsCell::Hold DdsCell::break_hold(const std::string& slave) {
  SimulationCall call;
  call.operation = SimulationOperation::break_hold;
  call.names[2] = addressed(slave);
  return hold_of(impl_->call(call));
}

void DdsCell::take_hold(const std::string& slave) {
  const std::string who = this_slave();
  SimulationCall call;
  call.operation = SimulationOperation::hold;
  call.names[1] = std::string_view(who).substr(0, wire::max_state_name - 1);
  call.names[2] = addressed(slave);
  impl_->call(call);
  impl_->held_slaves.push_back(std::string(addressed(slave)));
}

void DdsCell::on_refused_samples(RefusedSamples alarm) { impl_->on_refused = std::move(alarm); }

std::uint64_t DdsCell::refused_samples() const {
  std::uint64_t refused = impl_->foreign_samples;
  for (const Impl::Streamed& entry : impl_->streams) refused += entry.refused_future + entry.refused_early;
  return refused;
}

std::uint64_t DdsCell::dropped_replies() const {
  return impl_->matcher.dropped() + impl_->dropped_simulation;
}

}  // namespace slp
