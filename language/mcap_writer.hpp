#pragma once
// A small MCAP writer (the container of Foxglove and PlotJuggler; the public specification at
// mcap.dev): JSON-schema channels with JSON messages, uncompressed chunks with their message
// indexes, and the summary (schemas, channels, statistics, chunk indexes, summary offsets) and
// footer that let a reader find everything without reading the file through. `slp run --mcap
// FILE` writes one (language/run_mcap.hpp); any other topic is one add_channel() call.

#include <cstdint>
#include <iosfwd>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace slp {

class McapWriter {
 public:
  // Writes the magic and the header (profile empty, `library` the writer's name) to `out`.
  McapWriter(std::ostream& out, std::string_view library);

  // A channel on `topic` whose messages are JSON objects the JSON Schema `json_schema` describes
  // (schema encoding `jsonschema`, message encoding `json`); its schema is written once under
  // `schema_name`. Returns the channel's id. Before the first message on it.
  std::uint16_t add_channel(std::string_view topic, std::string_view schema_name,
                            std::string_view json_schema);
  // A message on `channel` at `log_time_ns` (nanoseconds; here the simulated time).
  void write(std::uint16_t channel, std::uint64_t log_time_ns, std::string_view json);
  // The last chunk, the data end, the summary, the footer and the closing magic; nothing after.
  void finish();

 private:
  struct Schema {
    std::uint16_t id;
    std::string name;
    std::string data;
  };
  struct Channel {
    std::uint16_t id;
    std::uint16_t schema;
    std::string topic;
  };
  struct ChunkIndex {
    std::uint64_t start_ns, end_ns, offset, length, index_length, size;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
  };

  void emit(std::string_view bytes);  // to the file, counting its offset and data CRC
  void flush_chunk();

  std::ostream& out_;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::map<std::uint16_t, std::uint64_t> message_counts_;
  std::uint64_t messages_ = 0, first_ns_ = 0, last_ns_ = 0;
  std::map<std::uint32_t, std::uint32_t> sequences_;
  // The open chunk: its records, and per channel (log time, offset in the records).
  std::string chunk_;
  std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::vector<ChunkIndex> chunks_;
  bool finished_ = false;
};

// The CRC-32 of the MCAP specification (that of zlib and PNG), continued from `crc`.
std::uint32_t mcap_crc32(std::string_view bytes, std::uint32_t crc = 0);

}  // namespace slp
