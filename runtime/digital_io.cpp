#include "runtime/digital_io.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "names/names.hpp"
#include "runtime/definition_error.hpp"
#include "runtime/named_table.hpp"

namespace slp {

std::string IoChannel::description() const {
  return fmt::format("{} `{}` of `{}`", is_output() ? "output" : "input", name, device);
}

const IoChannel& IoChannels::add(IoChannel channel) {
  if (const IoChannel* twice = find(channel.device, channel.name)) {
    throw DefinitionError(DefinitionKind::io_channel, channel.name,
                          fmt::format("channel `{}` of `{}` is defined twice (first as the {})", channel.name,
                                      channel.device, twice->description()));
  }
  const auto same_bit = std::find_if(channels_.begin(), channels_.end(), [&](const IoChannel& c) {
    return c.address == channel.address && c.bit == channel.bit;
  });
  if (same_bit != channels_.end()) {
    throw DefinitionError(DefinitionKind::io_channel, channel.name,
                          fmt::format("bit {} at address {} is already the {}", channel.bit, channel.address,
                                      same_bit->description()));
  }
  channels_.push_back(std::move(channel));
  return channels_.back();
}

const IoChannel* IoChannels::find(std::string_view device, std::string_view channel) const {
  const auto index = index_of(device, channel);
  return index ? &channels_[*index] : nullptr;
}

std::optional<std::size_t> IoChannels::index_of(std::string_view device, std::string_view channel) const {
  ++lookups_;
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const IoChannel& c = channels_[i];
    if (same_name(c.device, device) && same_name(c.name, channel)) return i;
  }
  return std::nullopt;
}

bool IoChannels::has_device(std::string_view device) const {
  ++lookups_;
  return std::any_of(channels_.begin(), channels_.end(),
                     [&](const IoChannel& c) { return same_name(c.device, device); });
}

std::vector<const IoChannel*> IoChannels::of_device(std::string_view device) const {
  std::vector<const IoChannel*> result;
  for (const IoChannel& c : channels_) {
    if (same_name(c.device, device)) result.push_back(&c);
  }
  return result;
}

std::vector<std::string> IoChannels::devices() const {
  std::vector<std::string> result;
  for (const IoChannel& c : channels_) {
    const bool seen = std::any_of(result.begin(), result.end(),
                                  [&](const std::string& d) { return same_name(d, c.device); });
    if (!seen) result.push_back(c.device);
  }
  return result;
}

namespace {

ActuatorIdentity identity(const IoChannel& channel) { return {channel.device, channel.address, true}; }

}  // namespace

void set_output(Devices& devices, const IoChannel& channel, bool on) {
  const ActuatorReply reply =
      send_command(devices, ActuatorRequest::set_output(channel.address, channel.bit, on), identity(channel));
  check_actuator_reply(reply, identity(channel), ActuatorCommand::set_output);
}

bool read_level(Devices& devices, const IoChannel& channel) {
  ActuatorReply reply =
      send_command(devices, ActuatorRequest::read_level(channel.address, channel.bit), identity(channel));
  if (reply.code == device_success && reply.level != 0 && reply.level != 1)
    reply.code = device_code::bad_argument;
  check_actuator_reply(reply, identity(channel), ActuatorCommand::read_level);
  return reply.level == 1;
}

std::string_view level_word(bool on) { return on ? "ON" : "OFF"; }

}  // namespace slp
