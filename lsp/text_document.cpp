#include "lsp/text_document.hpp"

#include <algorithm>

#include "grammar/source.hpp"

namespace slp::lsp {

namespace {

std::size_t units_of(const Utf8Character& c, PositionEncoding encoding) {
  if (c.length == 0) return 1;
  switch (encoding) {
    case PositionEncoding::utf8:
      return c.length;
    case PositionEncoding::utf32:
      return 1;
    case PositionEncoding::utf16:
      return c.code_point >= 0x10000 ? 2 : 1;
  }
  return 1;
}

// Where 0-based line `line` of `text` begins, or npos when the text has fewer lines.
std::size_t line_start(std::string_view text, std::size_t line) {
  std::size_t at = 0;
  for (std::size_t n = 0; n < line; ++n) {
    const std::size_t lf = text.find('\n', at);
    if (lf == std::string_view::npos) return std::string_view::npos;
    at = lf + 1;
  }
  return at;
}

std::string_view line_at(std::string_view text, std::size_t start) {
  std::size_t end = text.find('\n', start);
  if (end == std::string_view::npos) end = text.size();
  std::string_view line = text.substr(start, end - start);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

}  // namespace

std::string_view encoding_name(PositionEncoding encoding) {
  switch (encoding) {
    case PositionEncoding::utf8:
      return "utf-8";
    case PositionEncoding::utf32:
      return "utf-32";
    case PositionEncoding::utf16:
      return "utf-16";
  }
  return "utf-16";
}

std::size_t units_before(std::string_view line, std::size_t byte_column, PositionEncoding encoding) {
  std::size_t units = 0;
  std::size_t at = 0;
  while (at < byte_column && at < line.size()) {
    const Utf8Character c = utf8_character_at(line, at);
    units += units_of(c, encoding);
    at += c.length == 0 ? 1 : c.length;
  }
  if (byte_column > at) units += byte_column - at;
  return units;
}

std::size_t byte_offset(std::string_view line, std::size_t units, PositionEncoding encoding) {
  std::size_t at = 0;
  std::size_t counted = 0;
  while (at < line.size()) {
    const Utf8Character c = utf8_character_at(line, at);
    const std::size_t n = units_of(c, encoding);
    if (counted + n > units) return at;
    counted += n;
    at += c.length == 0 ? 1 : c.length;
  }
  return at;
}

TextDocument::TextDocument(std::string uri, std::string text, long long version)
    : uri_(std::move(uri)), text_(std::move(text)), version_(version) {}

std::string_view TextDocument::line(std::size_t line) const {
  const std::size_t start = line_start(text_, line);
  return start == std::string_view::npos ? std::string_view() : line_at(text_, start);
}

std::size_t TextDocument::offset(const Position& position, PositionEncoding encoding) const {
  const std::size_t start = line_start(text_, position.line);
  if (start == std::string_view::npos) return text_.size();
  return start + byte_offset(line_at(text_, start), position.character, encoding);
}

bool TextDocument::replace(const Range& range, std::string_view text, PositionEncoding encoding) {
  const std::size_t begin = offset(range.start, encoding);
  const std::size_t end = offset(range.end, encoding);
  if (end < begin) return false;
  text_.replace(begin, end - begin, text);
  return true;
}

}  // namespace slp::lsp
