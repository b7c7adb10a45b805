#include "bus/device_list.hpp"

#include <unistd.h>

#include <algorithm>
#include <climits>
#include <cstring>
#include <map>
#include <set>
#include <tuple>

#include <fmt/format.h>

#include "bus/dds_entities.hpp"
#include "bus/wire_names.hpp"
#include "slp_devices.h"

namespace slp {

using namespace bus_detail;
using AnnouncementSample = slp_msgs_msg_dds__DeviceAnnouncement_;

namespace {

void copy_text(char* to, std::size_t capacity, std::string_view text) {
  const std::size_t n = std::min(text.size(), capacity - 1);
  if (n > 0) std::memcpy(to, text.data(), n);
  to[n] = '\0';
}

std::string text_of(const char* from, std::size_t capacity) {
  return std::string(from, strnlen(from, capacity));
}

}  // namespace

struct DeviceAnnouncer::Impl {
  explicit Impl(const BusOptions& options) : participant(options) {}
  Participant participant;
};

DeviceAnnouncer::DeviceAnnouncer(const BusOptions& options, const std::vector<DeviceEntry>& devices)
    : impl_(std::make_unique<Impl>(options)) {
  Participant& p = impl_->participant;
  const dds_entity_t writer =
      p.writer(p.topic(&slp_msgs_msg_dds__DeviceAnnouncement__desc, wire::devices_topic));
  for (const DeviceEntry& device : devices) {
    AnnouncementSample sample{};
    sample.kind = static_cast<int>(device.kind);
    sample.address = device.address;
    sample.activation = device.activation;
    copy_text(sample.name, sizeof sample.name, device.name);
    copy_text(sample.slave, sizeof sample.slave, device.slave);
    checked(dds_write(writer, &sample), "announce a device", options);
  }
}

DeviceAnnouncer::~DeviceAnnouncer() = default;

bool known_device_kind(int kind) {
  return kind >= static_cast<int>(DeviceEntry::Kind::sensor) &&
         kind <= static_cast<int>(DeviceEntry::Kind::hold);
}

bool same_device(const DeviceEntry& a, const DeviceEntry& b) {
  if (a.kind != b.kind) return false;
  switch (a.kind) {
    case DeviceEntry::Kind::simulated_cell:
    case DeviceEntry::Kind::hold:
      return true;
    case DeviceEntry::Kind::actuator:
      return a.address == b.address;
    case DeviceEntry::Kind::sensor:
    case DeviceEntry::Kind::input:
    case DeviceEntry::Kind::output:
      break;
  }
  return a.address == b.address && a.activation == b.activation;
}

std::vector<TaskDevice> task_devices(const InstalledTask& task, const std::string& slave,
                                     const std::function<bool(const std::string& name)>& served) {
  const auto serves = [&](const std::string& name) { return !served || served(name); };
  std::vector<TaskDevice> devices;
  for (const Actuator& a : task.actuators()) {
    if (!serves(a.name())) continue;
    devices.push_back({{DeviceEntry::Kind::actuator, a.address(), -1, a.name(), slave},
                       fmt::format("actuator `{}` (address {})", a.name(), a.address())});
  }
  for (const Sensor& s : task.sensors()) {
    if (s.is_compound() || !serves(s.name())) continue;  // a compound is read from its parts'
    devices.push_back(
        {{DeviceEntry::Kind::sensor, s.address(), s.activation(), s.name(), slave},
         fmt::format("sensor `{}` (address {}, activation {})", s.name(), s.address(), s.activation())});
  }
  for (const IoChannel& c : task.io_channels().all()) {
    if (!serves(c.device)) continue;
    devices.push_back({{c.is_output() ? DeviceEntry::Kind::output : DeviceEntry::Kind::input, c.address,
                        c.bit, fmt::format("{} of {}", c.name, c.device), slave},
                       fmt::format("{} (address {}, bit {})", c.description(), c.address, c.bit)});
  }
  return devices;
}

std::string this_slave() {
  char host[HOST_NAME_MAX + 1] = {};
  if (gethostname(host, sizeof host - 1) != 0) std::strcpy(host, "?");
  return fmt::format("{} pid {}", host, static_cast<long>(getpid()));
}

namespace {

DeviceEntry entry_of(const AnnouncementSample& s) {
  DeviceEntry entry;
  entry.kind = static_cast<DeviceEntry::Kind>(s.kind);
  entry.address = s.address;
  entry.activation = s.activation;
  entry.name = text_of(s.name, sizeof s.name);
  entry.slave = text_of(s.slave, sizeof s.slave);
  return entry;
}

// Where a kind is listed: the simulated cells and real cells' holds first, then the sensors and
// actuators, then the I/O lines.
int listing_group(DeviceEntry::Kind kind) {
  switch (kind) {
    case DeviceEntry::Kind::simulated_cell:
    case DeviceEntry::Kind::hold:
      return 0;
    case DeviceEntry::Kind::sensor:
    case DeviceEntry::Kind::actuator:
      return 1;
    case DeviceEntry::Kind::input:
    case DeviceEntry::Kind::output:
      break;
  }
  return 2;
}

}  // namespace

std::vector<DeviceEntry> announced_devices(const BusOptions& options, double seconds) {
  return announced_devices(options, seconds, [](const std::vector<DeviceEntry>&) { return false; });
}

std::vector<DeviceEntry> announced_devices(
    const BusOptions& options, double seconds,
    const std::function<bool(const std::vector<DeviceEntry>&)>& enough) {
  Participant p(options);
  const dds_entity_t reader =
      p.reader(p.topic(&slp_msgs_msg_dds__DeviceAnnouncement__desc, wire::devices_topic));
  std::map<std::tuple<int, int, int, int, std::string>, DeviceEntry> heard;
  const auto deadline = deadline_after(seconds);
  constexpr int batch = 16;
  AnnouncementSample buffer[batch]{};
  // Announcements arrive as slaves are discovered, which gives no sign of being complete: listen
  // for the whole time, or until the devices heard so far (read, not taken) are enough and every
  // announcer discovered has been heard (so that a second slave serving the same devices, already
  // discovered, is heard too: check_cell's duplicates).
  std::vector<DeviceEntry> so_far;
  std::set<dds_instance_handle_t> announcers;  // the writers heard from
  const auto every_announcer_heard = [&] {
    dds_instance_handle_t matched[64];
    const dds_return_t n = dds_get_matched_publications(reader, matched, 64);
    for (dds_return_t i = 0; i < std::min<dds_return_t>(n, 64); ++i) {
      if (announcers.count(matched[i]) == 0) return false;
    }
    return true;
  };
  while (Clock::now() < deadline) {
    dds_sleepfor(DDS_MSECS(20));
    for (;;) {
      void* samples[batch];
      dds_sample_info_t infos[batch];
      for (int i = 0; i < batch; ++i) samples[i] = &buffer[i];
      const dds_return_t n = dds_read_mask(reader, samples, infos, batch, batch, DDS_NOT_READ_SAMPLE_STATE);
      if (n <= 0) break;
      for (dds_return_t i = 0; i < n; ++i) {
        if (infos[i].valid_data && infos[i].instance_state == DDS_IST_ALIVE &&
            known_device_kind(buffer[i].kind)) {
          so_far.push_back(entry_of(buffer[i]));
          if (announcers.size() < 1024) announcers.insert(infos[i].publication_handle);
        }
      }
    }
    if (enough(so_far) && every_announcer_heard()) break;
  }
  // Every instance, as it stands at the end: alive ones only.
  for (;;) {
    void* samples[batch];
    dds_sample_info_t infos[batch];
    for (int i = 0; i < batch; ++i) samples[i] = &buffer[i];
    const dds_return_t n = dds_take(reader, samples, infos, batch, batch);
    if (n <= 0) break;
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data || infos[i].instance_state != DDS_IST_ALIVE) continue;
      const AnnouncementSample& s = buffer[i];
      if (!known_device_kind(s.kind)) continue;  // not one this version knows
      DeviceEntry entry = entry_of(s);
      heard[{listing_group(entry.kind), s.address, s.activation, s.kind, entry.slave}] = std::move(entry);
    }
  }
  std::vector<DeviceEntry> devices;
  for (auto& [key, entry] : heard) devices.push_back(std::move(entry));
  return devices;
}

}  // namespace slp
