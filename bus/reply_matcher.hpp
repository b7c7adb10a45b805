#pragma once
// `seq` matching (devices.md, "On the wire"): a reply counts only when its address and sequence
// number are those of the request outstanding; every other reply (late, duplicate, another
// client's) is dropped and counted.

#include <cstdint>

namespace slp {

class ReplyMatcher {
 public:
  // Sequence numbers start at `first` (a client starts at a random one, so that replies kept for
  // an earlier client on the bus never match its own).
  explicit ReplyMatcher(std::uint32_t first = 1) : first_(first), next_(first) {}

  // A new request to `address`: the sequence number it carries. The one before is forgotten.
  std::uint32_t send(int address) {
    address_ = address;
    seq_ = next_++;
    outstanding_ = true;
    return seq_;
  }
  // A reply arrived: true when it answers the outstanding request (which is then answered).
  bool accept(int address, std::uint32_t seq) {
    if (outstanding_ && address == address_ && seq == seq_) {
      outstanding_ = false;
      return true;
    }
    ++dropped_;
    // For the outstanding address, a number never sent (not a late reply to an earlier request):
    // the slave is out of step.
    if (outstanding_ && address == address_ && !sent(seq)) ++out_of_step_;
    return false;
  }
  // The request was given up (no reply in time): its reply, should it come, is dropped.
  void give_up() { outstanding_ = false; }

  bool outstanding() const { return outstanding_; }
  std::uint64_t dropped() const { return dropped_; }
  // Replies dropped that carried the outstanding address and a sequence number never sent.
  std::uint64_t out_of_step() const { return out_of_step_; }
  // Whether `seq` is one this matcher has sent (modulo 2^32).
  bool sent(std::uint32_t seq) const { return seq - first_ < next_ - first_; }

 private:
  std::uint32_t first_;
  std::uint32_t next_;
  std::uint32_t seq_ = 0;
  int address_ = -1;
  bool outstanding_ = false;
  std::uint64_t dropped_ = 0;
  std::uint64_t out_of_step_ = 0;
};

}  // namespace slp
