// An MCAP reader of its own for the test of `slp run --mcap` (tests/outputs/mcap_test.sh), written
// from the public specification and sharing nothing with language/mcap_writer.cpp: it checks the
// file's structure (the magic at both ends, the header first, the footer's summary and summary
// offsets, every CRC, each chunk index against its chunk, each message index entry against the
// message it points at, the statistics' counts) and prints each message as a CSV line:
// `topic,log_time_ns,` then the message's fields in the order of its schema's properties (empty
// where a message leaves one out; a string as JSON quotes it). Exit status 1 with the reason on standard
// error.
//   mcap_dump FILE.mcap

#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

[[noreturn]] void bad(const std::string& why) { throw std::runtime_error(why); }

std::uint32_t crc32(const std::string& bytes, std::size_t from, std::size_t to) {
  std::uint32_t crc = 0xffffffffu;
  for (std::size_t i = from; i < to; ++i) {
    crc ^= static_cast<unsigned char>(bytes[i]);
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

struct Cursor {
  const std::string& b;
  std::size_t at;
  std::size_t end;
  std::uint64_t le(int n) {
    if (at + n > end) bad("a field runs past its record");
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i)
      v |= static_cast<std::uint64_t>(static_cast<unsigned char>(b[at + i])) << (8 * i);
    at += n;
    return v;
  }
  std::string bytes(std::size_t n) {
    if (at + n > end) bad("a string runs past its record");
    std::string s = b.substr(at, n);
    at += n;
    return s;
  }
  std::string str() { return bytes(le(4)); }
};

struct Record {
  int op;
  std::size_t start, content, end;  // the opcode's offset, the content's, one past
};

Record record_at(const std::string& b, std::size_t at, std::size_t limit) {
  if (at + 9 > limit) bad("a record's opcode and length run past the end");
  Cursor c{b, at + 1, limit};
  const std::uint64_t length = c.le(8);
  if (length > limit - at - 9) bad("a record runs past the end");
  return {static_cast<unsigned char>(b[at]), at, at + 9, at + 9 + static_cast<std::size_t>(length)};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: mcap_dump FILE.mcap\n";
    return 2;
  }
  try {
    std::ifstream in(argv[1], std::ios::binary);
    const std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string magic("\x89MCAP0\r\n", 8);
    if (b.size() < 8 + 8 + 29 || b.compare(0, 8, magic) != 0 || b.compare(b.size() - 8, 8, magic) != 0) {
      bad("no MCAP magic at both ends");
    }
    // The footer: the last record, 20 bytes of content.
    const std::size_t footer_at = b.size() - 8 - 29;
    const Record footer = record_at(b, footer_at, b.size() - 8);
    if (footer.op != 0x02 || footer.end != b.size() - 8) bad("the footer is not the last record");
    Cursor f{b, footer.content, footer.end};
    const std::uint64_t summary_start = f.le(8), summary_offset_start = f.le(8);
    const std::uint32_t summary_crc = static_cast<std::uint32_t>(f.le(4));
    if (summary_start == 0) bad("no summary");
    if (summary_crc != crc32(b, summary_start, footer.content + 16)) bad("the summary's CRC is wrong");

    // The data section, record by record from the header to the data end.
    const Record header = record_at(b, 8, b.size());
    if (header.op != 0x01) bad("the first record is not the header");
    std::map<int, std::string> schema_of, topic_of;  // by schema id, by channel id
    std::map<int, int> channel_schema;
    struct Message {
      int channel;
      std::uint64_t time;
      std::string data;
    };
    std::vector<Message> messages;
    std::map<std::size_t, std::map<int, std::uint64_t>> chunk_messages;  // per chunk start: per channel
    std::map<std::size_t, std::size_t> chunk_length;
    std::size_t at = header.end;
    bool data_end = false;
    while (!data_end) {
      const Record r = record_at(b, at, summary_start);
      Cursor c{b, r.content, r.end};
      if (r.op == 0x03) {
        const int id = static_cast<int>(c.le(2));
        c.str();
        if (c.str() != "jsonschema") bad("a schema not in jsonschema");
        schema_of[id] = c.str();
      } else if (r.op == 0x04) {
        const int id = static_cast<int>(c.le(2));
        channel_schema[id] = static_cast<int>(c.le(2));
        topic_of[id] = c.str();
        if (c.str() != "json") bad("a channel not in json");
      } else if (r.op == 0x06) {
        c.le(8);
        c.le(8);
        const std::uint64_t size = c.le(8);
        const std::uint32_t crc = static_cast<std::uint32_t>(c.le(4));
        if (!c.str().empty()) bad("a compressed chunk");
        const std::uint64_t records = c.le(8);
        if (records != size || c.at + records != r.end) bad("a chunk's sizes disagree");
        if (crc != 0 && crc != crc32(b, c.at, r.end)) bad("a chunk's CRC is wrong");
        chunk_length[r.start] = r.end - r.start;
        for (std::size_t m = c.at; m < r.end;) {
          const Record mr = record_at(b, m, r.end);
          if (mr.op != 0x05) bad("a chunk holds a record that is no message");
          Cursor mc{b, mr.content, mr.end};
          const int channel = static_cast<int>(mc.le(2));
          mc.le(4);
          const std::uint64_t time = mc.le(8);
          mc.le(8);
          if (!topic_of.count(channel)) bad("a message before its channel");
          messages.push_back({channel, time, b.substr(mc.at, mr.end - mc.at)});
          chunk_messages[r.start][channel]++;
          m = mr.end;
        }
        // Its message indexes follow: each entry a message of that channel at that time.
        std::size_t i = r.end;
        std::map<int, std::uint64_t> indexed;
        while (true) {
          const Record ir = record_at(b, i, summary_start);
          if (ir.op != 0x07) break;
          Cursor ic{b, ir.content, ir.end};
          const int channel = static_cast<int>(ic.le(2));
          const std::uint64_t bytes = ic.le(4);
          for (std::uint64_t k = 0; k < bytes / 16; ++k) {
            const std::uint64_t time = ic.le(8), offset = ic.le(8);
            const Record mr = record_at(b, c.at + offset, r.end);
            Cursor mc{b, mr.content, mr.end};
            if (mr.op != 0x05 || static_cast<int>(mc.le(2)) != channel)
              bad("a message index points at no message");
            mc.le(4);
            if (mc.le(8) != time) bad("a message index's time is not its message's");
            indexed[channel]++;
          }
          i = ir.end;
        }
        if (indexed != chunk_messages[r.start]) bad("a chunk's messages are not all indexed");
        at = i;
        continue;
      } else if (r.op == 0x0f) {
        const std::uint32_t crc = static_cast<std::uint32_t>(c.le(4));
        if (crc != 0 && crc != crc32(b, 0, r.start)) bad("the data section's CRC is wrong");
        data_end = true;
      } else if (r.op != 0x07) {
        bad("an unexpected record in the data section: opcode " + std::to_string(r.op));
      }
      at = r.end;
    }
    if (at != summary_start) bad("the summary does not begin where the data end does");

    // The summary: schemas, channels, statistics, chunk indexes; then the summary offsets.
    std::uint64_t counted = 0, chunks = 0;
    for (at = summary_start; at < summary_offset_start;) {
      const Record r = record_at(b, at, summary_offset_start);
      Cursor c{b, r.content, r.end};
      if (r.op == 0x0b) {
        counted = c.le(8);
        c.le(2);
        if (c.le(4) != topic_of.size()) bad("the statistics' channel count is wrong");
        c.le(4);
        c.le(4);
        chunks = c.le(4);
      } else if (r.op == 0x08) {
        c.le(8);
        c.le(8);
        const std::uint64_t offset = c.le(8), length = c.le(8);
        if (!chunk_length.count(offset) || chunk_length[offset] != length)
          bad("a chunk index points at no chunk");
      } else if (r.op == 0x04) {
        if (!topic_of.count(static_cast<int>(c.le(2)))) bad("a channel in the summary only");
      }
      at = r.end;
    }
    if (counted != messages.size()) bad("the statistics count " + std::to_string(counted) + " messages");
    if (chunks != chunk_length.size()) bad("the statistics' chunk count is wrong");
    for (at = summary_offset_start; at < footer.start;) {
      const Record r = record_at(b, at, footer.start);
      if (r.op != 0x0e) bad("a record in the summary offsets that is none");
      Cursor c{b, r.content, r.end};
      const int op = static_cast<int>(c.le(1));
      const std::uint64_t start = c.le(8);
      if (record_at(b, start, summary_offset_start).op != op) bad("a summary offset points elsewhere");
      at = r.end;
    }

    // The messages, each in its schema's properties' order.
    for (const Message& m : messages) {
      const nlohmann::ordered_json schema =
          nlohmann::ordered_json::parse(schema_of.at(channel_schema.at(m.channel)));
      const nlohmann::json data = nlohmann::json::parse(m.data);
      std::ostringstream line;
      line << topic_of.at(m.channel) << ',' << m.time;
      for (const auto& [name, type] : schema.at("properties").items()) {
        line << ',';
        if (!data.contains(name)) continue;
        const nlohmann::json& v = data.at(name);
        if (v.is_number_integer()) {
          line << v.get<long long>();
        } else if (!v.is_number()) {
          line << v.dump();  // a string quoted (an event's), null as null
        } else {
          char buffer[32];
          std::snprintf(buffer, sizeof buffer, "%.17g", v.get<double>());
          line << buffer;
        }
      }
      std::cout << line.str() << '\n';
    }
  } catch (const std::exception& e) {
    std::cerr << "mcap_dump: " << argv[1] << ": " << e.what() << '\n';
    return 1;
  }
  return 0;
}
