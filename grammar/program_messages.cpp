#include "grammar/program_messages.hpp"

#include <algorithm>
#include <array>
#include <vector>

#include <fmt/format.h>

#include "grammar/source.hpp"
#include "names/names.hpp"

namespace slp::program_messages {

namespace {

bool is_blank(char c) { return c == ' ' || c == '\t'; }
bool is_name_char(char c) { return program_rules::detail::is_name_char(c); }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_alpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }

// Where a comment starts on the line [line_begin, line_end), or line_end; `#` inside a string is text.
std::size_t comment_start(std::string_view text, std::size_t line_begin, std::size_t line_end) {
  bool in_string = false;
  for (std::size_t i = line_begin; i < line_end; ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '#') {
      return i;
    }
  }
  return line_end;
}

void replace_all(std::string& text, std::string_view placeholder, std::string_view value) {
  for (std::size_t at = text.find(placeholder); at != std::string::npos;
       at = text.find(placeholder, at + value.size())) {
    text.replace(at, placeholder.size(), value);
  }
}

}  // namespace

TokenSpan token_at(std::string_view text, std::size_t offset) {
  std::size_t p = std::min(offset, text.size());
  while (p < text.size() && is_blank(text[p])) ++p;
  const std::size_t begin = p;
  if (p == text.size()) return {begin, begin};
  const char c = text[p];
  if (c == '\n' || c == '\r' || c == '#') return {begin, begin};
  if (is_alpha(c)) {
    ++p;
    while (p < text.size() && (is_name_char(text[p]) || ((text[p] == '-' || text[p] == '.') &&
                                                         p + 1 < text.size() && is_name_char(text[p + 1])))) {
      ++p;
    }
  } else if (is_digit(c) || (c == '.' && p + 1 < text.size() && is_digit(text[p + 1]))) {
    while (p < text.size() && (is_digit(text[p]) || text[p] == '.')) ++p;
    if (p < text.size() && (text[p] == 'e' || text[p] == 'E')) {
      std::size_t q = p + 1;
      if (q < text.size() && (text[q] == '+' || text[q] == '-')) ++q;
      if (q < text.size() && is_digit(text[q])) {
        p = q;
        while (p < text.size() && is_digit(text[p])) ++p;
      }
    }
  } else if (c == '"') {
    ++p;
    while (p < text.size() && text[p] != '"' && text[p] != '\n') p += text[p] == '\\' ? 2 : 1;
    p = std::min(p + 1, text.size());
  } else if ((c == '<' || c == '>') && p + 1 < text.size() &&
             (text[p + 1] == '=' || (c == '<' && text[p + 1] == '>'))) {
    p += 2;
  } else {
    ++p;  // one character, or one UTF-8 sequence
    while (p < text.size() && (static_cast<unsigned char>(text[p]) & 0xC0) == 0x80) ++p;
  }
  return {begin, p};
}

std::string describe_found(std::string_view text, std::size_t offset) {
  const TokenSpan span = token_at(text, offset);
  if (span.begin == span.end)
    return span.begin == text.size() ? "the end of the file" : "the end of the line";
  if (text[span.begin] == '"') return "a string";
  std::string quoted = "`";
  quoted.append(text.substr(span.begin, span.end - span.begin));
  quoted += '`';
  return quoted;
}

std::string_view previous_token(std::string_view text, std::size_t offset) {
  std::size_t p = std::min(offset, text.size());
  while (true) {
    while (p > 0 && (is_blank(text[p - 1]) || text[p - 1] == '\n' || text[p - 1] == '\r')) --p;
    if (p == 0) return {};
    const std::size_t line_begin =
        text.rfind('\n', p - 1) == std::string_view::npos ? 0 : text.rfind('\n', p - 1) + 1;
    const std::size_t comment = comment_start(text, line_begin, p);
    if (comment == p) break;
    p = comment;
  }
  const std::size_t end = p;
  const char c = text[p - 1];
  std::size_t begin = p - 1;
  if (is_name_char(c)) {
    while (begin > 0 && (is_name_char(text[begin - 1]) || text[begin - 1] == '-' || text[begin - 1] == '.'))
      --begin;
    while (begin < end && (text[begin] == '-')) ++begin;
  } else if (c == '"' && begin > 0) {
    --begin;
    while (begin > 0 && text[begin] != '\n' && !(text[begin] == '"' && text[begin - 1] != '\\')) --begin;
  } else if ((c == '=' || c == '>') && begin > 0 &&
             (text[begin - 1] == '<' || (c == '=' && text[begin - 1] == '>'))) {
    --begin;
  }
  return text.substr(begin, end - begin);
}

std::string fill(std::string_view message, std::string_view keyword, std::string_view text,
                 std::size_t offset) {
  std::string out;
  if (message.empty()) {
    out = "expected `";
    out.append(keyword);
    out += "` after `{prev}`, found {found}";
  } else {
    out = message;
  }
  const std::string_view prev = previous_token(text, offset);
  replace_all(out, "{prev}", prev.empty() ? std::string_view("the start") : prev);
  replace_all(out, "{found}", describe_found(text, offset));
  return out;
}

namespace {

// The characters typed for an ASCII one, by word processors and keyboard layouts.
struct LookAlike {
  char32_t code_point;
  std::string_view what;   // "an en dash"
  std::string_view ascii;  // "-"
};
constexpr std::array<LookAlike, 19> look_alikes = {{
    {0x2010, "a hyphen", "-"},
    {0x2011, "a non-breaking hyphen", "-"},
    {0x2012, "a figure dash", "-"},
    {0x2013, "an en dash", "-"},
    {0x2014, "an em dash", "-"},
    {0x2015, "a horizontal bar", "-"},
    {0x2212, "the Unicode minus sign", "-"},
    {0xFE63, "a small hyphen-minus", "-"},
    {0xFF0D, "a full-width hyphen-minus", "-"},
    {0x201C, "a typographic quote", "\""},
    {0x201D, "a typographic quote", "\""},
    {0x201E, "a typographic quote", "\""},
    {0x00AB, "a guillemet", "\""},
    {0x00BB, "a guillemet", "\""},
    {0x00D7, "the multiplication sign", "*"},
    {0x00F7, "the division sign", "/"},
    {0x2264, "the sign less-than or equal", "<="},
    {0x2265, "the sign greater-than or equal", ">="},
    {0x2260, "the sign not equal", "<>"},
}};

const LookAlike* look_alike(char32_t c) {
  for (const LookAlike& l : look_alikes) {
    if (l.code_point == c) return &l;
  }
  return nullptr;
}

// Shown escaped by messages (diagnostic.cpp): left to the parser's own message.
bool shown_escaped(char32_t c) {
  return c <= 0x9F || (c >= 0x200B && c <= 0x200F) || (c >= 0x2028 && c <= 0x202E) ||
         (c >= 0x2060 && c <= 0x2069) || c == 0xFEFF;
}

// A character that may be meant as a letter of a name: not punctuation, a symbol or a space of
// the Latin-1 supplement or of the General Punctuation to Miscellaneous Symbols blocks.
bool letter_like(char32_t c) {
  if (c >= 0xA0 && c <= 0xBF) return false;
  if (c >= 0x2000 && c <= 0x2BFF) return false;
  if (c >= 0x3000 && c <= 0x303F) return false;
  return !look_alike(c) && !shown_escaped(c);
}

// The character at `at` when it is a letter-like one outside ASCII, else none.
Utf8Character non_ascii_letter(std::string_view text, std::size_t at) {
  const Utf8Character c = utf8_character_at(text, at);
  if (c.length == 0 || c.code_point < 0x80 || !letter_like(c.code_point)) return {};
  return c;
}

}  // namespace

NotAscii describe_not_ascii(std::string_view text, std::size_t at) {
  NotAscii out;
  const Utf8Character c = utf8_character_at(text, at);
  if (c.length == 0 || c.code_point < 0x80 || shown_escaped(c.code_point)) return out;
  const std::string_view written = text.substr(at, c.length);
  out.begin = at;
  out.end = at + c.length;
  if (const LookAlike* l = look_alike(c.code_point)) {
    out.message = fmt::format("`{}` is {}, not `{}`; write `{}`", written, l->what, l->ascii, l->ascii);
    return out;
  }
  if (c.code_point == 0xA0 || c.code_point == 0x202F || (c.code_point >= 0x2000 && c.code_point <= 0x200A)) {
    out.message = "a no-break or other Unicode space stands here; write an ordinary space";
    return out;
  }
  if (!letter_like(c.code_point)) {
    out.message = fmt::format(
        "`{}` is not allowed here: outside strings and comments a program is written in "
        "ASCII",
        written);
    return out;
  }
  // A letter: the word it stands in is a name (or meant as one).
  std::size_t begin = at;
  while (begin > 0) {
    if (is_name_char(text[begin - 1])) {
      --begin;
      continue;
    }
    std::size_t back = begin - 1;  // the first byte of the character before, if it is a letter
    while (back > 0 && begin - back < 4 && (static_cast<unsigned char>(text[back]) & 0xC0) == 0x80) --back;
    const Utf8Character before = non_ascii_letter(text, back);
    if (before.length == 0 || back + before.length != begin) break;
    begin = back;
  }
  std::size_t end = at;
  while (end < text.size()) {
    if (is_name_char(text[end]) ||
        ((text[end] == '-' || text[end] == '.') && end + 1 < text.size() && is_name_char(text[end + 1]))) {
      ++end;
      continue;
    }
    const Utf8Character next = non_ascii_letter(text, end);
    if (next.length == 0) break;
    end += next.length;
  }
  const std::string_view word = text.substr(begin, end - begin);
  out.end = end;
  out.message =
      word == written
          ? fmt::format("names are ASCII letters, digits, underscores, `-` and `.`; `{}` is not allowed",
                        written)
          : fmt::format(
                "names are ASCII letters, digits, underscores, `-` and `.`; `{}` in `{}` is not allowed",
                written, word);
  return out;
}

std::string_view nearest_statement_keyword(std::string_view word) {
  // Closers as other languages write them, without the space (`ENDIF` is `END IF`, not `END`), first.
  static constexpr std::array<std::string_view, 32> keywords = {
      "END IF",       "END REPEAT", "END FOR",    "END WHILE", "END TASK",  "END INDEXING", "ELSE IF",
      "MOVE",         "LET",        "PRINT",      "IF",        "FOR",       "REPEAT",       "WHILE",
      "FEED-FORWARD", "WAIT",       "PERFORM",    "TASK",      "TEACH",     "DEFINE",       "SHIFT",
      "INDEX",        "SET",        "INITIALIZE", "HALT",      "EMERGENCY", "ABORT",        "SIMULATE",
      "USE",          "END",        "SEARCH",     "SENSOR"};
  return nearest_keyword(word, keywords);
}

std::string_view nearest_expected_keyword(std::string_view message, std::string_view word) {
  message = message.substr(0, message.find(" after "));
  std::vector<std::string_view> keywords;
  for (std::size_t open = message.find('`'); open != std::string_view::npos;) {
    const std::size_t close = message.find('`', open + 1);
    if (close == std::string_view::npos) break;
    const std::string_view quoted = message.substr(open + 1, close - open - 1);
    const bool is_keyword = quoted.size() >= 2 && std::all_of(quoted.begin(), quoted.end(), [](char c) {
                              return (c >= 'A' && c <= 'Z') || c == ' ' || c == '-';
                            });
    if (is_keyword) keywords.push_back(quoted);
    open = message.find('`', close + 1);
  }
  const std::string_view nearest = nearest_keyword(word, keywords);
  return nearest.empty() || same_name(nearest, word) ? std::string_view() : nearest;
}

}  // namespace slp::program_messages
