#pragma once
// An open document's text and the positions in it as a client counts them (LSP 3.17, *Position*):
// a 0-based line and a 0-based character offset in the client's position encoding, UTF-16 code
// units unless the client offered UTF-8 or UTF-32 at initialize (`positionEncodings`). The
// language's positions (grammar/source.hpp) are 1-based lines and 1-based byte columns.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace slp::lsp {

enum class PositionEncoding { utf16, utf8, utf32 };

std::string_view encoding_name(PositionEncoding encoding);  // "utf-16", "utf-8", "utf-32"

// How many code units of `encoding` the first `byte_column` bytes of `line` are. A byte that is no
// part of a well-formed UTF-8 sequence counts one; a column past the end counts each byte one.
std::size_t units_before(std::string_view line, std::size_t byte_column, PositionEncoding encoding);

// The byte offset in `line` of the character offset `units`; the end of the line when it is past it,
// and the start of a character when it falls inside one (a UTF-16 offset between two surrogates).
std::size_t byte_offset(std::string_view line, std::size_t units, PositionEncoding encoding);

struct Position {
  std::size_t line = 0;       // 0-based
  std::size_t character = 0;  // 0-based, in the encoding's code units
};

struct Range {
  Position start;
  Position end;
};

class TextDocument {
 public:
  TextDocument(std::string uri, std::string text, long long version);

  const std::string& uri() const { return uri_; }
  const std::string& text() const { return text_; }
  long long version() const { return version_; }
  void set_version(long long version) { version_ = version; }

  void replace_all(std::string text) { text_ = std::move(text); }
  // Replaces `range` by `text` (an incremental change); a range past the end is clamped to it, one
  // whose end is before its start is an error (false, the text unchanged).
  bool replace(const Range& range, std::string_view text, PositionEncoding encoding);

  // The byte offset of a position (clamped to the text's end and to its line's end).
  std::size_t offset(const Position& position, PositionEncoding encoding) const;
  // The text of 0-based line `line` without its line break; empty past the end.
  std::string_view line(std::size_t line) const;

 private:
  std::string uri_;
  std::string text_;
  long long version_ = 0;
};

}  // namespace slp::lsp
