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
  explicit ReplyMatcher(std::uint32_t first = 1) : next_(first) {}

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
    return false;
  }
  // The request was given up (no reply in time): its reply, should it come, is dropped.
  void give_up() { outstanding_ = false; }

  bool outstanding() const { return outstanding_; }
  std::uint64_t dropped() const { return dropped_; }

 private:
  std::uint32_t next_;
  std::uint32_t seq_ = 0;
  int address_ = -1;
  bool outstanding_ = false;
  std::uint64_t dropped_ = 0;
};

}  // namespace slp
