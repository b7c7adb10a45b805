#pragma once
// The DDS side of the bus, for the bus library's own files only (nothing outside bus/ includes
// Cyclone DDS): a participant in a cell's domain and partition, its topics with the QoS of
// devices.md, and a request-reply channel.

#include <dds/dds.h>

#include <chrono>
#include <string>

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

// A participant of `options.domain` (its domain made with the loopback configuration when asked),
// with one publisher and one subscriber in `options.partition`.
class Participant {
 public:
  explicit Participant(const BusOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  const BusOptions& options() const { return options_; }
  dds_entity_t participant() const { return participant_.get(); }
  // A topic of the slave protocol: reliable, keep-last per key, automatic liveliness.
  dds_entity_t topic(const dds_topic_descriptor_t* type, std::string_view name);
  dds_entity_t writer(dds_entity_t topic);
  dds_entity_t reader(dds_entity_t topic);

 private:
  void release_domain();

  BusOptions options_;
  bool owns_domain_ = false;
  Entity participant_;
  Entity publisher_;
  Entity subscriber_;
};

using Clock = std::chrono::steady_clock;

inline Clock::time_point deadline_after(double seconds) {
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

// The client's end of one request-reply pair: writes a request, then takes replies until one
// matches (`accept`) or the deadline passes. Replies are taken into a buffer of its own, so that
// a round trip allocates nothing.
template <class Request, class Reply>
class Channel {
 public:
  Channel(Participant& participant, const dds_topic_descriptor_t* request_type,
          std::string_view request_topic, const dds_topic_descriptor_t* reply_type,
          std::string_view reply_topic)
      : options_(participant.options()) {
    writer_ = participant.writer(participant.topic(request_type, request_topic));
    reader_ = participant.reader(participant.topic(reply_type, reply_topic));
    condition_ = checked(dds_create_readcondition(reader_, DDS_ANY_STATE), "make a read condition", options_);
    waitset_ = Entity(checked(dds_create_waitset(participant.participant()), "make a wait set", options_));
    checked(dds_waitset_attach(waitset_.get(), condition_, 0), "attach a read condition", options_);
  }

  // Whether a slave's reader and writer on this pair have been discovered, waiting until
  // `deadline` for them.
  bool connected(Clock::time_point deadline) {
    if (connected_) return true;
    for (;;) {
      dds_publication_matched_status_t published{};
      dds_subscription_matched_status_t subscribed{};
      dds_get_publication_matched_status(writer_, &published);
      dds_get_subscription_matched_status(reader_, &subscribed);
      if (published.current_count > 0 && subscribed.current_count > 0) {
        connected_ = true;
        return true;
      }
      if (Clock::now() >= deadline) return false;
      dds_sleepfor(DDS_MSECS(2));
    }
  }
  // After a reply failed to come: discovery is checked again before the next request.
  void disconnect() { connected_ = false; }

  bool write(const Request& request) { return dds_write(writer_, &request) >= 0; }

  // Takes replies until `accept(reply)` is true (the reply is then in `reply`) or `deadline`.
  template <class Accept>
  bool await(Clock::time_point deadline, Reply& reply, Accept accept) {
    for (;;) {
      void* samples[batch];
      dds_sample_info_t infos[batch];
      for (int i = 0; i < batch; ++i) samples[i] = &buffer_[i];
      const dds_return_t n = dds_take(reader_, samples, infos, batch, batch);
      for (dds_return_t i = 0; i < n; ++i) {
        if (infos[i].valid_data && accept(buffer_[i])) {
          reply = buffer_[i];
          return true;
        }
      }
      if (n > 0) continue;
      const auto left = deadline - Clock::now();
      if (left <= Clock::duration::zero()) return false;
      dds_waitset_wait(waitset_.get(), nullptr, 0,
                       std::chrono::duration_cast<std::chrono::nanoseconds>(left).count());
    }
  }

 private:
  static constexpr int batch = 8;
  const BusOptions& options_;
  dds_entity_t writer_ = 0;
  dds_entity_t reader_ = 0;
  dds_entity_t condition_ = 0;
  Entity waitset_;
  Reply buffer_[batch]{};
  bool connected_ = false;
};

}  // namespace slp::bus_detail
