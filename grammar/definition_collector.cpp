#include "grammar/definition_collector.hpp"

#include <fmt/format.h>

#include "names/names.hpp"

namespace slp {

namespace {

bool is_word_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.' ||
         c == '-' || c == '+';
}

struct Found {
  std::string description;  // "`text`", "the end of the line" or "the end of the file"
  std::size_t length = 0;   // bytes the diagnostic's range covers
};

// What stands at `offset`, for "expected ..., found ...": a whole word or number, else one
// character (a whole UTF-8 sequence).
Found found_at(std::string_view text, std::size_t offset) {
  if (offset >= text.size()) return {"the end of the file", 0};
  if (text[offset] == '\n' || text.substr(offset, 2) == "\r\n") return {"the end of the line", 0};
  constexpr std::size_t longest = 40;
  std::size_t end = offset + 1;
  if (is_word_char(text[offset])) {
    while (end < text.size() && end - offset < longest && is_word_char(text[end])) ++end;
  } else {
    while (end < text.size() && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) ++end;
  }
  return {fmt::format("`{}`", text.substr(offset, end - offset)), end - offset};
}

// Something missing at the end of the file is shown right after the last item, not on an empty
// line below it.
std::size_t after_last_item(std::string_view text) {
  std::size_t end = text.size();
  while (end > 0 &&
         (text[end - 1] == ' ' || text[end - 1] == '\t' || text[end - 1] == '\r' || text[end - 1] == '\n')) {
    --end;
  }
  return end;
}

}  // namespace

DefinitionName Collector::make_name(std::string_view spelling, const char* begin) const {
  return {std::string(spelling), fold_case(spelling), range(begin, begin + spelling.size())};
}

void Collector::syntax_error(const char* at, std::string message) {
  const std::string_view text = file.text();
  std::size_t where = offset(at);
  if (gave_up && where >= text.size()) return;
  const Found found = found_at(text, where);
  if (where >= text.size()) where = after_last_item(text);
  if (message.starts_with("expected")) message += ", found " + found.description;
  diagnostics.push_back(make_error(file.range(where, where + found.length), std::move(message)));
}

void Collector::number_out_of_range(std::string_view text, const SourceRange& where) {
  diagnostics.push_back(make_error(where, fmt::format("the number `{}` is out of range", text)));
}

}  // namespace slp
