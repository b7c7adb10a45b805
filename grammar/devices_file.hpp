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
//
// Keywords ignore case; `#` starts a comment; every setting is optional and may be given once.
// Errors are positioned diagnostics like the definition files' (definition_parse.hpp), all of a
// file's at once.

#include <cstdint>
#include <optional>
#include <string>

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
};

inline constexpr std::uint32_t max_domain = 232;
inline constexpr double max_time_limit_s = 3600.0;
inline constexpr std::size_t max_partition_length = 64;

DefinitionResult<DevicesFileRecord> parse_devices_file(const SourceFile& source);

}  // namespace slp
