#pragma once
// The devices file (docs/devices.md, "The devices file"): where a cell is on the bus and how long
// its slaves may take to answer, one setting a line, e.g.
//
//   # the lay-up cell
//   DOMAIN 7
//   PARTITION layup
//   NETWORK LOOPBACK
//   TIME LIMIT READING 0.5 SECONDS
//   TIME LIMIT COMMAND 1
//   TIME LIMIT MOTION 20
//   TIME LIMIT START 30
//   SPEED FLOOR 25 MM PER SECOND          # a motion's limit grows with its distance
//   MAXIMUM AGE 0.1 SECONDS               # of every streamed sensor's latest sample
//   MAXIMUM AGE OF force 0.02 SECONDS     # of one sensor's (any number of lines, a sensor once)
//
// Keywords ignore case; `#` starts a comment; every setting is optional and may be given once.
// Errors are positioned diagnostics like the definition files' (definition_parse.hpp), all of a
// file's at once.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "grammar/definition_parse.hpp"
#include "grammar/source.hpp"

namespace slp {

struct DevicesFileRecord {
  std::optional<std::uint32_t> domain;   // 0–232
  std::optional<std::string> partition;  // 1–64 letters, digits, `_`, `-`, `.`
  std::optional<bool> loopback;          // NETWORK LOOPBACK (true) or NETWORK CONFIGURED (false)
  std::optional<double> reading_s;       // seconds above 0, at most 3600
  std::optional<double> command_s;
  std::optional<double> motion_s;
  std::optional<double> start_s;      // TIME LIMIT START: the first contact when a run starts
  std::optional<double> speed_floor;  // SPEED FLOOR: mm (or degrees) per second at set speed 100, above 0
  std::optional<double> max_age_s;    // MAXIMUM AGE: seconds above 0, at most 3600
  struct SensorAge {
    std::string sensor;  // as written: the installed task is not known here
    double seconds = 0.0;
    SourceRange where;  // the sensor's name
  };
  std::vector<SensorAge> sensor_max_ages;  // MAXIMUM AGE OF sensor, in the file's order
};

inline constexpr std::uint32_t max_domain = 232;
inline constexpr double max_time_limit_s = 3600.0;
inline constexpr std::size_t max_partition_length = 64;
// A partition name as the devices file takes it, and `--partition` and the slave too: at most 64
// letters, digits, `_`, `-` and `.`; no DDS wildcards (`*`, `?`, `[`), which would make a slave
// serve every cell whose partition matches (docs/devices.md).
inline bool valid_partition_name(std::string_view name) {
  if (name.empty() || name.size() > max_partition_length) return false;
  for (const char c : name) {
    const bool letter_or_digit = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    if (!letter_or_digit && c != '_' && c != '-' && c != '.') return false;
  }
  return true;
}
inline constexpr double max_speed_floor = 100000.0;  // mm per second

DefinitionResult<DevicesFileRecord> parse_devices_file(const SourceFile& source);

}  // namespace slp
