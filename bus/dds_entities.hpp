#pragma once
// The DDS side of the bus, for the bus library's own files only (nothing outside bus/ includes
// Cyclone DDS): a participant in a cell's domain and partition, its topics with the QoS of
// devices.md, and a request-reply channel.

#include <dds/dds.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "bus/bus_options.hpp"

namespace slp::bus_detail {

// One DDS entity, deleted with its children when this goes.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  ~Entity() { reset(); }
  Entity(Entity&& other) noexcept : handle_(other.handle_) { other.handle_ = 0; }
  Entity& operator=(Entity&& other) noexcept {
    if (this != &other) {
      reset();
      handle_ = other.handle_;
      other.handle_ = 0;
    }
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;

  dds_entity_t get() const { return handle_; }
  void reset() {
    if (handle_ > 0) dds_delete(handle_);
    handle_ = 0;
  }

 private:
  dds_entity_t handle_ = 0;
};

// Throws std::runtime_error "cannot <what> on the bus (domain 7, partition `cell`): <DDS words>"
// for a negative return code, else returns it.
dds_entity_t checked(dds_entity_t result, const char* what, const BusOptions& options);

// The Cyclone DDS configuration of the participant's domain: the loopback configuration or
// $CYCLONEDDS_URI, with DDS Security's section when `options.security` names a folder.
std::string domain_configuration(const BusOptions& options);

// A participant of `options.domain` (its domain made with the loopback configuration when asked),
// with one publisher and one subscriber in `options.partition`. Every Participant of a domain in a
// process shares one DDS participant (participant.cpp says why); each deletes its own topics,
// readers and writers when it goes.
class Participant {
 public:
  explicit Participant(const BusOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  const BusOptions& options() const { return options_; }
  dds_entity_t participant() const { return participant_; }
  // A topic of the slave protocol: reliable, keep-last per key, automatic liveliness.
  dds_entity_t topic(const dds_topic_descriptor_t* type, std::string_view name);
  // A writer offers automatic liveliness with the lease of `options.lease_s`; a reader accepts
  // any lease. A stream's writer and reader are best-effort; its writer keeps the last sample per key, its
  // reader the last 16.
  dds_entity_t writer(dds_entity_t topic, bool stream = false);
  dds_entity_t reader(dds_entity_t topic, bool stream = false);

 private:
  void release();

  BusOptions options_;
  dds_entity_t participant_ = 0;  // shared: deleted by the last Participant of the domain
  Entity publisher_;
  Entity subscriber_;
  std::vector<Entity> topics_;
};

using Clock = std::chrono::steady_clock;

inline Clock::time_point deadline_after(double seconds) {
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

// How a round trip ended.
enum class Outcome { answered, timed_out, lost };

// The client's end of one request-reply pair: writes a request, then takes replies until one
// matches (`accept`) or the deadline passes, or the slave's writer of replies loses liveliness.
// Replies are taken into a buffer of its own, so that a round trip allocates nothing.
// A reply, or a change of the repliers' liveliness, wakes the waiting thread from DDS's receive
// thread by a listener, which releases the lock before it wakes the waiter (a DDS wait set wakes it
// holding its lock, so the waiter blocks once more at once: a second thread switch per reply).
template <class Request, class Reply>
class Channel {
 public:
  Channel(Participant& participant, const dds_topic_descriptor_t* request_type,
          std::string_view request_topic, const dds_topic_descriptor_t* reply_type,
          std::string_view reply_topic)
      : options_(participant.options()) {
    writer_ = participant.writer(participant.topic(request_type, request_topic));
    reader_ = participant.reader(participant.topic(reply_type, reply_topic));
    dds_listener_t* listener = dds_create_listener(this);
    dds_lset_data_available(listener, [](dds_entity_t, void* self) { static_cast<Channel*>(self)->wake(); });
    // A lease that ran out, a writer gone: the wait ends, and `alive` says why.
    dds_lset_liveliness_changed(listener, [](dds_entity_t, const dds_liveliness_changed_status_t,
                                             void* self) { static_cast<Channel*>(self)->wake(); });
    const dds_return_t set = dds_set_listener(reader_, listener);
    dds_delete_listener(listener);
    checked(set, "listen for replies", options_);
  }
  // Waits for a wake under way, and lets no other start, before the rest of the channel goes.
  ~Channel() { dds_set_listener(reader_, nullptr); }
  Channel(const Channel&) = delete;
  Channel& operator=(const Channel&) = delete;

  // Whether a slave's reader and writer on this pair have been discovered and its writer is
  // alive, waiting until `deadline` for them.
  bool connected(Clock::time_point deadline) {
    if (connected_) return true;
    for (;;) {
      dds_publication_matched_status_t published{};
      dds_subscription_matched_status_t subscribed{};
      dds_get_publication_matched_status(writer_, &published);
      dds_get_subscription_matched_status(reader_, &subscribed);
      if (published.current_count > 0 && subscribed.current_count > 0 && alive()) {
        connected_ = true;
        ever_connected_ = true;
        return true;
      }
      if (Clock::now() >= deadline) return false;
      dds_sleepfor(DDS_MSECS(2));
    }
  }
  // After a reply failed to come: discovery is checked again before the next request.
  void disconnect() { connected_ = false; }
  // Whether a slave ever answered on this pair, and whether one of its writers of replies is alive
  // now (false once the lease of the last ran out: a slave killed, frozen or cut off).
  bool ever_connected() const { return ever_connected_; }
  // Whether a reply was ever taken on this pair: until then a round trip is the pair's first
  // contact, whose discovery (both ways) may take the start limit (TimeLimits::start_s).
  bool ever_answered() const { return ever_answered_; }
  bool alive() const {
    dds_liveliness_changed_status_t status{};
    dds_get_liveliness_changed_status(reader_, &status);
    return status.alive_count > 0;
  }

  bool write(const Request& request) { return dds_write(writer_, &request) >= 0; }

  // Takes replies until `accept(reply)` is true (the reply is then in `reply`: answered), the
  // deadline passes (timed_out), or no writer of replies is alive any more (lost).
  template <class Accept>
  Outcome await(Clock::time_point deadline, Reply& reply, Accept accept) {
    for (;;) {
      // Counted before the take: a reply that comes after it ends the wait below at once.
      const std::uint64_t seen = wakes();
      void* samples[batch];
      dds_sample_info_t infos[batch];
      for (int i = 0; i < batch; ++i) samples[i] = &buffer_[i];
      const dds_return_t n = dds_take(reader_, samples, infos, batch, batch);
      for (dds_return_t i = 0; i < n; ++i) {
        if (infos[i].valid_data && accept(buffer_[i])) {
          reply = buffer_[i];
          ever_answered_ = true;
          return Outcome::answered;
        }
      }
      if (n <= 0 && !alive()) return Outcome::lost;
      // The deadline holds even while replies keep coming that match nothing (a slave flooding
      // the topic cannot make a round trip hang).
      if (Clock::now() >= deadline) return Outcome::timed_out;
      if (n > 0) continue;
      std::unique_lock lock(wake_mutex_);
      woken_.wait_until(lock, deadline, [&] { return wakes_ != seen; });
    }
  }

 private:
  static constexpr int batch = 8;
  void wake() {
    {
      const std::lock_guard lock(wake_mutex_);
      ++wakes_;
    }
    woken_.notify_one();
  }
  std::uint64_t wakes() {
    const std::lock_guard lock(wake_mutex_);
    return wakes_;
  }

  const BusOptions& options_;
  dds_entity_t writer_ = 0;
  dds_entity_t reader_ = 0;
  std::mutex wake_mutex_;
  std::condition_variable woken_;
  std::uint64_t wakes_ = 0;  // replies and liveliness changes so far
  Reply buffer_[batch]{};
  bool connected_ = false;
  bool ever_connected_ = false;
  bool ever_answered_ = false;
};

}  // namespace slp::bus_detail
