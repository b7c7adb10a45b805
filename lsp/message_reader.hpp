#pragma once
// The base protocol of the Language Server Protocol (LSP 3.17, *Base Protocol*): a message is a
// header of `Name: value` lines, each ended by CRLF, an empty line, and a body of exactly
// `Content-Length` bytes. The reader takes one message at a time from a stream and never trusts the
// header: a missing or unreadable length, an over-long header line or a body over the limit is
// reported as what it is, and the reader finds the next message after it (stepping over the body
// when the length is known, else at the next `Content-Length:`, which may follow a body directly).

#include <cstddef>
#include <istream>
#include <string>

namespace slp::lsp {

// docs/editors.md, *Limits*: a message body of more is refused (its bytes are read and dropped, so
// the stream stays in step); a header line of more is malformed.
inline constexpr std::size_t max_message_bytes = 8u << 20;  // 8 MiB
inline constexpr std::size_t max_header_line_bytes = 1024;

struct ReadMessage {
  enum class Kind {
    message,    // `body` holds a whole body
    malformed,  // the header was unreadable (`error` says how); skipped to the next header
    too_large,  // the body was over the limit; read and dropped
    end,        // the stream ended (a body cut short by the end is `malformed` first)
  };
  Kind kind = Kind::end;
  std::string body;
  std::string error;            // for malformed and too_large, in words
  std::size_t body_length = 0;  // for too_large: the Content-Length given
};

class MessageReader {
 public:
  explicit MessageReader(std::istream& in, std::size_t max_body_bytes = max_message_bytes)
      : in_(in), max_body_bytes_(max_body_bytes) {}

  ReadMessage next();

 private:
  enum class Line { ok, end, too_long };
  // One header line without its line break (a CR before the LF is dropped; a lone LF is taken too).
  Line read_line(std::string& line);
  // After a malformed header: drops lines until one that begins a header (`Content-Length:`), kept
  // for the next call.
  void skip_to_next_header();
  // Reads and drops `bytes` bytes (a body over the limit, or after a header with another error).
  void drop(std::size_t bytes);

  std::istream& in_;
  std::size_t max_body_bytes_;
  std::string pending_line_;  // a header line read while skipping, the first of the next message
  bool has_pending_line_ = false;
};

// The frame of one message body: `Content-Length: N\r\n\r\n` and the body.
std::string frame(const std::string& body);

}  // namespace slp::lsp
