#include "language/mcap_writer.hpp"

#include <array>
#include <ostream>

namespace slp {

namespace {

// The record opcodes of the specification.
enum Opcode : unsigned char {
  header = 0x01,
  footer = 0x02,
  schema = 0x03,
  channel = 0x04,
  message = 0x05,
  chunk = 0x06,
  message_index = 0x07,
  chunk_index = 0x08,
  statistics = 0x0b,
  summary_offset = 0x0e,
  data_end = 0x0f,
};

constexpr std::string_view magic("\x89MCAP0\r\n", 8);
constexpr std::size_t chunk_bytes = std::size_t(1) << 20;  // a chunk is closed past 1 MiB of records

// Little-endian integers, strings with a 32-bit length: the specification's serialisation.
void u8(std::string& out, unsigned char v) { out.push_back(static_cast<char>(v)); }
void u16(std::string& out, std::uint16_t v) {
  for (int i = 0; i < 2; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void u64(std::string& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void str(std::string& out, std::string_view s) {
  u32(out, static_cast<std::uint32_t>(s.size()));
  out.append(s);
}
// A whole record: opcode, the content's length, the content.
std::string record(unsigned char opcode, std::string_view content) {
  std::string r;
  u8(r, opcode);
  u64(r, content.size());
  r.append(content);
  return r;
}

}  // namespace

std::uint32_t mcap_crc32(std::string_view bytes, std::uint32_t crc) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xedb88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (const char ch : bytes) crc = table[(crc ^ static_cast<unsigned char>(ch)) & 0xff] ^ (crc >> 8);
  return ~crc;
}

McapWriter::McapWriter(std::ostream& out, std::string_view library) : out_(out) {
  emit(magic);
  std::string content;
  str(content, "");  // profile: none of the well-known ones
  str(content, library);
  emit(record(header, content));
}

void McapWriter::emit(std::string_view bytes) {
  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  offset_ += bytes.size();
  data_crc_ = mcap_crc32(bytes, data_crc_);
}

std::uint16_t McapWriter::add_channel(std::string_view topic, std::string_view schema_name,
                                      std::string_view json_schema) {
  const auto schema_id = static_cast<std::uint16_t>(schemas_.size() + 1);
  schemas_.push_back({schema_id, std::string(schema_name), std::string(json_schema)});
  const auto channel_id = static_cast<std::uint16_t>(channels_.size() + 1);
  channels_.push_back({channel_id, schema_id, std::string(topic)});
  // In the data section before any message on them (outside chunks), and again in the summary.
  std::string content;
  u16(content, schema_id);
  str(content, schema_name);
  str(content, "jsonschema");
  str(content, json_schema);
  emit(record(schema, content));
  content.clear();
  u16(content, channel_id);
  u16(content, schema_id);
  str(content, topic);
  str(content, "json");
  u32(content, 0);  // no metadata
  emit(record(channel, content));
  message_counts_[channel_id] = 0;
  return channel_id;
}

void McapWriter::write(std::uint16_t channel_id, std::uint64_t log_time_ns, std::string_view json) {
  if (chunk_.empty()) chunk_start_ns_ = chunk_end_ns_ = log_time_ns;
  chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  chunk_index_[channel_id].emplace_back(log_time_ns, chunk_.size());
  std::string content;
  u16(content, channel_id);
  u32(content, sequences_[channel_id]++);
  u64(content, log_time_ns);
  u64(content, log_time_ns);  // published when logged
  content.append(json);
  chunk_ += record(message, content);
  if (messages_ == 0) first_ns_ = last_ns_ = log_time_ns;
  first_ns_ = std::min(first_ns_, log_time_ns);
  last_ns_ = std::max(last_ns_, log_time_ns);
  ++messages_;
  ++message_counts_[channel_id];
  if (chunk_.size() >= chunk_bytes) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (chunk_.empty()) return;
  ChunkIndex index{};
  index.start_ns = chunk_start_ns_;
  index.end_ns = chunk_end_ns_;
  index.offset = offset_;
  index.size = chunk_.size();
  std::string content;
  u64(content, chunk_start_ns_);
  u64(content, chunk_end_ns_);
  u64(content, chunk_.size());
  u32(content, mcap_crc32(chunk_));
  str(content, "");  // uncompressed
  u64(content, chunk_.size());
  content += chunk_;
  const std::string chunk_record = record(chunk, content);
  emit(chunk_record);
  index.length = chunk_record.size();
  const std::uint64_t indexes_start = offset_;
  for (const auto& [channel_id, entries] : chunk_index_) {
    index.index_offsets[channel_id] = offset_;
    std::string m;
    u16(m, channel_id);
    u32(m, static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [time, at] : entries) {
      u64(m, time);
      u64(m, at);
    }
    emit(record(message_index, m));
  }
  index.index_length = offset_ - indexes_start;
  chunks_.push_back(std::move(index));
  chunk_.clear();
  chunk_index_.clear();
}

void McapWriter::finish() {
  if (finished_) return;
  finished_ = true;
  flush_chunk();
  std::string content;
  u32(content, data_crc_);
  emit(record(data_end, content));

  // The summary: each group of records of one opcode, and where it is.
  const std::uint64_t summary_start = offset_;
  std::string summary;
  std::vector<std::pair<unsigned char, std::pair<std::uint64_t, std::uint64_t>>> groups;
  const auto group = [&](unsigned char opcode, const std::string& records) {
    if (records.empty()) return;
    groups.push_back({opcode, {summary_start + summary.size(), records.size()}});
    summary += records;
  };
  std::string records;
  for (const Schema& s : schemas_) {
    content.clear();
    u16(content, s.id);
    str(content, s.name);
    str(content, "jsonschema");
    str(content, s.data);
    records += record(schema, content);
  }
  group(schema, records);
  records.clear();
  for (const Channel& c : channels_) {
    content.clear();
    u16(content, c.id);
    u16(content, c.schema);
    str(content, c.topic);
    str(content, "json");
    u32(content, 0);
    records += record(channel, content);
  }
  group(channel, records);
  content.clear();
  u64(content, messages_);
  u16(content, static_cast<std::uint16_t>(schemas_.size()));
  u32(content, static_cast<std::uint32_t>(channels_.size()));
  u32(content, 0);  // attachments
  u32(content, 0);  // metadata
  u32(content, static_cast<std::uint32_t>(chunks_.size()));
  u64(content, messages_ ? first_ns_ : 0);
  u64(content, messages_ ? last_ns_ : 0);
  u32(content, static_cast<std::uint32_t>(message_counts_.size() * 10));
  for (const auto& [id, count] : message_counts_) {
    u16(content, id);
    u64(content, count);
  }
  group(statistics, record(statistics, content));
  records.clear();
  for (const ChunkIndex& c : chunks_) {
    content.clear();
    u64(content, c.start_ns);
    u64(content, c.end_ns);
    u64(content, c.offset);
    u64(content, c.length);
    u32(content, static_cast<std::uint32_t>(c.index_offsets.size() * 10));
    for (const auto& [id, at] : c.index_offsets) {
      u16(content, id);
      u64(content, at);
    }
    u64(content, c.index_length);
    str(content, "");
    u64(content, c.size);  // compressed size: uncompressed, the same
    u64(content, c.size);
    records += record(chunk_index, content);
  }
  group(chunk_index, records);
  const std::uint64_t summary_offset_start = summary_start + summary.size();
  for (const auto& [opcode, where] : groups) {
    content.clear();
    u8(content, opcode);
    u64(content, where.first);
    u64(content, where.second);
    summary += record(summary_offset, content);
  }
  // The footer; its CRC covers the summary up to the footer's own summary_offset_start.
  std::string footer_record;
  u8(footer_record, footer);
  u64(footer_record, 8 + 8 + 4);
  u64(footer_record, summary.empty() ? 0 : summary_start);
  u64(footer_record, groups.empty() ? 0 : summary_offset_start);
  const std::uint32_t crc = mcap_crc32(footer_record, mcap_crc32(summary));
  u32(footer_record, crc);
  emit(summary);
  emit(footer_record);
  emit(magic);
}

}  // namespace slp
