#pragma once
// Digital I/O (docs/definitions.md, "Digital I/O"; docs/devices.md, commands 14 and 15): binary
// outputs and inputs of the cell, such as a gripper's valve or a part-present switch, each a bit of
// a slave at a bus address. The installed task holds the channels; these functions are the one way
// the language sets an output or reads a level, through Devices, with the checks of the replies.

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/device.hpp"

namespace slp {

enum class IoDirection { input, output };

// `output valve of gripper at 86 bit 0`: the channel `valve` of the device `gripper`.
struct IoChannel {
  std::string name;    // the channel, as defined
  std::string device;  // the device it belongs to (an I/O device of its own, or an actuator's tool)
  IoDirection direction = IoDirection::input;
  int address = 0;  // bus address of the slave, 0–255
  int bit = 0;      // the bit on that slave, 0–255

  bool is_output() const { return direction == IoDirection::output; }
  // "output `valve` of `gripper`"
  std::string description() const;
};

// The channels of a cell, in the order of definition, looked up by device and channel ignoring
// case. Devices share the name space of sensors (the installed task checks that).
class IoChannels {
 public:
  // Throws DefinitionError for a channel defined twice on one device or a bit used twice.
  const IoChannel& add(IoChannel channel);
  const IoChannel* find(std::string_view device, std::string_view channel) const;
  // The channel's position in all(), none when `device` has no such channel.
  std::optional<std::size_t> index_of(std::string_view device, std::string_view channel) const;
  // How many times find(), index_of() or has_device() has searched by name (the evaluator's test that a
  // checked program is run without looking its channels up, tests/language/session_test.cpp).
  std::size_t lookups() const { return lookups_; }
  // Whether some channel belongs to `device`.
  bool has_device(std::string_view device) const;
  // The channels of `device`, in the order of definition.
  std::vector<const IoChannel*> of_device(std::string_view device) const;
  // The devices, each once, spelled as first defined.
  std::vector<std::string> devices() const;
  const std::vector<IoChannel>& all() const { return channels_; }
  bool empty() const { return channels_.empty(); }

 private:
  std::vector<IoChannel> channels_;
  mutable std::size_t lookups_ = 0;
};

// What `WAIT FOR ... WITHIN` throws when the input has not reached its level in time: a fault of
// the cell (TRY's `TIMEOUT`), raised after every actuator has been halted.
class IoTimeoutError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The simulated seconds between two readings of an input while `WAIT FOR` waits (docs/language.md).
inline constexpr double io_poll_seconds = 0.1;
// The longest time limit of a `WAIT FOR`, an hour: 36000 reads at the most.
inline constexpr double io_wait_limit_seconds = 3600;

// Command 14 to the channel's slave, an output's new level. Throws DeviceError (an I/O device
// fault) when the reply is not 99.
void set_output(Devices& devices, const IoChannel& channel, bool on);
// Command 15: the channel's level, true for on. Throws DeviceError when the reply is not 99, or
// when its level is neither 0 nor 1 (a bad argument of the slave).
bool read_level(Devices& devices, const IoChannel& channel);

// "ON" or "OFF".
std::string_view level_word(bool on);

}  // namespace slp
