#pragma once
// The DDS side of the bus, for the bus library's own files only (nothing outside bus/ includes
// Cyclone DDS): a participant in a cell's domain and partition, its topics with the QoS of
// devices.md, and a request-reply channel.

#include <dds/dds.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <map>
#include <mutex>
#include <optional>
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
  // reader the last 16. A reader's listener, when given, is set as it is made (no event is missed).
  dds_entity_t writer(dds_entity_t topic, bool stream = false);
  dds_entity_t reader(dds_entity_t topic, bool stream = false, const dds_listener_t* listener = nullptr);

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

// Which writers of a reader's topic are alive, one by one (docs/devices.md, "Liveliness"): DDS
// counts them only together (alive_count), so that any other live writer on the topic would hide
// one that lost its lease. Fed with each liveliness change of the reader as its listener gets it,
// with that writer's handle. Changes that come together (a lease lost and regained at once, when
// this process goes on after a stall) may reach the listener as one, with no net change: so the
// record of one writer is asked only when the counts leave it open.
class WriterLiveliness {
 public:
  void changed(const dds_liveliness_changed_status_t& status) {
    if (status.alive_count_change == 0) return;  // no net change, or two writers' at once: open
    const std::lock_guard lock(mutex_);
    if (alive_.size() >= max_writers) alive_.clear();  // bounded; the counts decide meanwhile
    alive_[status.last_publication_handle] = status.alive_count_change > 0;
  }
  // Whether `writer` of `reader` is alive: matched, and either every matched writer is alive, or
  // its own last change said so (none known: taken as alive). Allocates nothing.
  bool alive(dds_entity_t reader, dds_instance_handle_t writer) const {
    dds_liveliness_changed_status_t status{};
    dds_get_liveliness_changed_status(reader, &status);
    if (status.alive_count == 0) return false;
    dds_instance_handle_t matched[64];
    const dds_return_t n = dds_get_matched_publications(reader, matched, 64);
    bool found = n > 64;  // more than it can list: not judged by the list
    for (dds_return_t i = 0; i < std::min<dds_return_t>(n, 64) && !found; ++i) found = matched[i] == writer;
    if (!found) return false;  // gone: unmatched
    if (status.not_alive_count == 0) return true;
    const std::lock_guard lock(mutex_);
    const auto known = alive_.find(writer);
    return known == alive_.end() || known->second;
  }

 private:
  static constexpr std::size_t max_writers = 1024;
  mutable std::mutex mutex_;
  std::map<dds_instance_handle_t, bool> alive_;
};

// The participant a matched writer of `reader` belongs to (its GUID), if it is still matched.
inline std::optional<dds_guid_t> participant_of(dds_entity_t reader, dds_instance_handle_t writer) {
  dds_builtintopic_endpoint_t* endpoint = dds_get_matched_publication_data(reader, writer);
  if (endpoint == nullptr) return std::nullopt;
  const dds_guid_t guid = endpoint->participant_key;
  dds_builtintopic_free_endpoint(endpoint);
  return guid;
}

inline bool same_guid(const dds_guid_t& a, const dds_guid_t& b) {
  return std::memcmp(a.v, b.v, sizeof a.v) == 0;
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
    dds_listener_t* listener = dds_create_listener(this);
    dds_lset_data_available(listener, [](dds_entity_t, void* self) { static_cast<Channel*>(self)->wake(); });
    // A lease that ran out, a writer gone: the wait ends, and `alive` says why.
    dds_lset_liveliness_changed(listener,
                                [](dds_entity_t, const dds_liveliness_changed_status_t status, void* self) {
                                  auto* channel = static_cast<Channel*>(self);
                                  channel->writers_.changed(status);
                                  channel->wake();
                                });
    try {
      reader_ = participant.reader(participant.topic(reply_type, reply_topic), false, listener);
    } catch (...) {
      dds_delete_listener(listener);
      throw;
    }
    dds_delete_listener(listener);
  }
  // Waits for a wake under way, and lets no other start, before the rest of the channel goes.
  ~Channel() { dds_set_listener(reader_, nullptr); }
  Channel(const Channel&) = delete;
  Channel& operator=(const Channel&) = delete;

  // Whether a slave's reader and writer on this pair have been discovered and its writer is
  // alive (unless `need_alive` is false: after this process stood still, when a writer that has
  // not written since seems not alive), waiting until `deadline` for them.
  bool connected(Clock::time_point deadline, bool need_alive = true) {
    if (connected_) return true;
    for (;;) {
      dds_publication_matched_status_t published{};
      dds_subscription_matched_status_t subscribed{};
      dds_get_publication_matched_status(writer_, &published);
      dds_get_subscription_matched_status(reader_, &subscribed);
      if (published.current_count > 0 && subscribed.current_count > 0 && (!need_alive || alive())) {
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
  // Whether a slave ever answered on this pair, and whether the writer of replies of `device`'s
  // slave is alive now (false once its lease ran out: a slave killed, frozen or cut off): the
  // writer of the last reply taken for the device (its address; the side channel's, -1), or before
  // one was taken any writer of replies. So another live writer on the topic (a second slave, an
  // intruder) cannot hide a lost slave.
  bool ever_connected() const { return ever_connected_; }
  // Whether a reply was ever taken on this pair: until then a round trip is the pair's first
  // contact, whose discovery (both ways) may take the start limit (TimeLimits::start_s).
  bool ever_answered() const { return ever_answered_; }
  bool alive(int device = -1) const {
    const auto writer = writer_of_.find(device);
    if (writer != writer_of_.end()) return writers_.alive(reader_, writer->second);
    dds_liveliness_changed_status_t status{};
    dds_get_liveliness_changed_status(reader_, &status);
    return status.alive_count > 0;
  }

  bool write(const Request& request) { return dds_write(writer_, &request) >= 0; }

  // Takes replies until `accept(reply)` is true (the reply is then in `reply`: answered), the
  // deadline passes (timed_out), or no writer of replies is alive any more (lost).
  // With `watch_liveliness` false the wait ends only by a reply or the deadline (after this
  // process stood still, when a lost lease means nothing: dds_cell.cpp).
  template <class Accept>
  Outcome await(Clock::time_point deadline, Reply& reply, Accept accept, int device = -1,
                bool watch_liveliness = true) {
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
          if (writer_of_.size() < max_devices || writer_of_.count(device) != 0)
            writer_of_[device] = infos[i].publication_handle;
          return Outcome::answered;
        }
      }
      if (n <= 0 && watch_liveliness && !alive(device)) return Outcome::lost;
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
  WriterLiveliness writers_;
  static constexpr std::size_t max_devices = 512;
  std::map<int, dds_instance_handle_t> writer_of_;  // the writer of the last reply taken, by device
  bool connected_ = false;
  bool ever_connected_ = false;
  bool ever_answered_ = false;
};

}  // namespace slp::bus_detail
