#include "lsp/message_reader.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <string_view>

#include <fmt/format.h>

namespace slp::lsp {

namespace {

char lower(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

bool starts_with_ignoring_case(std::string_view s, std::string_view prefix) {
  if (s.size() < prefix.size()) return false;
  for (std::size_t i = 0; i < prefix.size(); ++i) {
    if (lower(s[i]) != lower(prefix[i])) return false;
  }
  return true;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

constexpr std::string_view length_field = "content-length:";

}  // namespace

MessageReader::Line MessageReader::read_line(std::string& line) {
  line.clear();
  bool too_long = false;
  while (true) {
    const int c = in_.get();
    if (c == std::char_traits<char>::eof()) {
      if (too_long) return Line::too_long;
      return line.empty() ? Line::end : Line::ok;
    }
    if (c == '\n') break;
    if (line.size() < max_header_line_bytes + 1) {
      line.push_back(static_cast<char>(c));
    } else {
      too_long = true;  // the rest of the line is dropped as it is read: memory stays bounded
    }
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return too_long || line.size() > max_header_line_bytes ? Line::too_long : Line::ok;
}

void MessageReader::skip_to_next_header() {
  std::string line;
  while (true) {
    const Line read = read_line(line);
    if (read == Line::end) return;
    if (read != Line::ok) continue;
    // A body has no line break after it: the next header may begin in the middle of a line.
    for (std::size_t at = 0; at + length_field.size() <= line.size(); ++at) {
      if (starts_with_ignoring_case(std::string_view(line).substr(at), length_field)) {
        pending_line_ = line.substr(at);
        has_pending_line_ = true;
        return;
      }
    }
  }
}

void MessageReader::drop(std::size_t bytes) {
  std::array<char, 65536> chunk;
  while (bytes > 0 && in_) {
    in_.read(chunk.data(), static_cast<std::streamsize>(std::min(bytes, chunk.size())));
    bytes -= static_cast<std::size_t>(in_.gcount());
  }
}

ReadMessage MessageReader::next() {
  ReadMessage result;
  std::string line;
  bool have_length = false;
  bool bad_length = false;
  std::size_t length = 0;
  std::string error;
  bool any_line = false;
  while (true) {
    Line read;
    if (has_pending_line_) {
      line = std::move(pending_line_);
      has_pending_line_ = false;
      read = Line::ok;
    } else {
      read = read_line(line);
    }
    if (read == Line::end) {
      if (!any_line) return result;  // a clean end between messages
      result.kind = ReadMessage::Kind::malformed;
      result.error = error.empty() ? "the stream ended inside a message header" : error;
      return result;
    }
    if (read == Line::too_long) {
      if (error.empty()) error = fmt::format("a header line is longer than {} bytes", max_header_line_bytes);
      any_line = true;
      continue;
    }
    if (line.empty()) {
      if (!any_line) continue;  // blank lines between messages are tolerated
      break;
    }
    any_line = true;
    if (starts_with_ignoring_case(line, length_field)) {
      const std::string_view value = trim(std::string_view(line).substr(length_field.size()));
      std::size_t n = 0;
      const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), n);
      if (value.empty() || ec != std::errc() || end != value.data() + value.size()) {
        bad_length = true;
        if (error.empty())
          error = fmt::format("the Content-Length `{}` is no byte count", value.substr(0, 40));
      } else if (have_length && n != length) {
        bad_length = true;
        if (error.empty()) error = "the header gives two different Content-Lengths";
      } else {
        have_length = true;
        length = n;
      }
    } else if (line.find(':') == std::string::npos) {
      if (error.empty()) error = fmt::format("a header line `{}` has no `Name: value`", line.substr(0, 40));
    }
    // Other fields (Content-Type) are allowed and ignored: the body is UTF-8 JSON either way.
  }
  if (error.empty() && !have_length && !bad_length) error = "the message header has no Content-Length";
  if (!error.empty()) {
    result.kind = ReadMessage::Kind::malformed;
    result.error = error;
    if (have_length && !bad_length) {
      drop(length);  // the length is known: the body is stepped over
    } else {
      // Without a length the body cannot be told from the next header: skip to where one begins.
      skip_to_next_header();
    }
    return result;
  }
  if (length > max_body_bytes_) {
    drop(length);
    result.kind = ReadMessage::Kind::too_large;
    result.body_length = length;
    result.error =
        fmt::format("a message of {} bytes is over the limit of {} bytes", length, max_body_bytes_);
    return result;
  }
  result.body.resize(length);
  in_.read(result.body.data(), static_cast<std::streamsize>(length));
  if (static_cast<std::size_t>(in_.gcount()) != length) {
    result.kind = ReadMessage::Kind::malformed;
    result.error = fmt::format("the stream ended after {} of the body's {} bytes", in_.gcount(), length);
    result.body.clear();
    return result;
  }
  result.kind = ReadMessage::Kind::message;
  return result;
}

std::string frame(const std::string& body) {
  return fmt::format("Content-Length: {}\r\n\r\n{}", body.size(), body);
}

}  // namespace slp::lsp
