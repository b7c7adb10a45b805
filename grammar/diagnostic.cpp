#include "grammar/diagnostic.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace slp {

Diagnostic make_error(SourceRange range, std::string message) {
  return {Severity::error, std::move(range), std::move(message), {}};
}

Diagnostic make_warning(SourceRange range, std::string message) {
  return {Severity::warning, std::move(range), std::move(message), {}};
}

Diagnostic make_note(SourceRange range, std::string message) {
  return {Severity::note, std::move(range), std::move(message), {}};
}

bool has_errors(const std::vector<Diagnostic>& diagnostics) {
  return std::any_of(diagnostics.begin(), diagnostics.end(),
                     [](const Diagnostic& d) { return d.severity == Severity::error; });
}

std::string_view severity_name(Severity severity) {
  switch (severity) {
    case Severity::error:
      return "error";
    case Severity::warning:
      return "warning";
    case Severity::note:
      return "note";
  }
  return "error";
}

namespace {

// A character of text as it is shown: its bytes, and whether they are shown escaped.
struct Shown {
  std::size_t length = 1;  // bytes
  bool escaped = false;
};

bool hidden(char32_t c) {
  return c < 0x20 || c == 0x7F || (c >= 0x80 && c <= 0x9F) || (c >= 0x200B && c <= 0x200F) ||
         (c >= 0x2028 && c <= 0x202E) || (c >= 0x2060 && c <= 0x2069) || c == 0xFEFF;
}

Shown shown_at(std::string_view text, std::size_t at) {
  const Utf8Character c = utf8_character_at(text, at);
  if (c.length == 0) return {1, true};
  return {c.length, hidden(c.code_point)};
}

// In a quoted line a tab stays a tab, so that the caret line can line up under it.
Shown shown_in_line(std::string_view line, std::size_t at) {
  return line[at] == '\t' ? Shown{1, false} : shown_at(line, at);
}

std::size_t columns(Shown shown) { return shown.escaped ? 4 * shown.length : 1; }

void append_shown(std::string& out, std::string_view text, std::size_t at, Shown shown) {
  if (!shown.escaped) {
    out.append(text.substr(at, shown.length));
    return;
  }
  static constexpr char digits[] = "0123456789abcdef";
  for (std::size_t i = 0; i < shown.length; ++i) {
    const auto byte = static_cast<unsigned char>(text[at + i]);
    out += "\\x";
    out += digits[byte >> 4];
    out += digits[byte & 0xF];
  }
}

// The shown text of `line` from byte `first` (no more than `widest_shown_line` columns, with `...`
// at each end that is cut), then the caret line: blanks (tabs under tabs) up to the caret at byte
// `caret`, `^`, and `~` under the rest of the bytes before `end`.
void render_line(std::string_view line, std::size_t caret, std::size_t end, std::string& out) {
  constexpr std::size_t context = 40;  // columns before the caret in a cut line
  const std::size_t caret_in_line = std::min(caret, line.size());
  std::size_t first = 0;
  std::size_t width = 0;
  for (std::size_t at = 0; at < line.size() && width <= widest_shown_line;
       at += shown_in_line(line, at).length) {
    width += columns(shown_in_line(line, at));
  }
  if (width > widest_shown_line) {
    // At most 4 bytes make a column: start that far back, at the next character's first byte,
    // then drop characters until `context` columns are left before the caret.
    first = caret_in_line > 4 * context ? caret_in_line - 4 * context : 0;
    for (int i = 0; i < 3 && first > 0 && first < line.size() &&
                    (static_cast<unsigned char>(line[first]) & 0xC0) == 0x80;
         ++i) {
      ++first;
    }
    std::size_t before = 0;
    for (std::size_t at = first; at < caret_in_line; at += shown_in_line(line, at).length) {
      before += columns(shown_in_line(line, at));
    }
    while (before > context) {
      const Shown shown = shown_in_line(line, first);
      before -= columns(shown);
      first += shown.length;
    }
  }
  std::string caret_line = first > 0 ? "   " : "";
  if (first > 0) out += "...";
  std::size_t shown_width = 0;
  std::size_t at = first;
  std::size_t marked = 0;  // columns of the range from the caret on
  while (at < line.size()) {
    const Shown shown = shown_in_line(line, at);
    if (shown_width + columns(shown) > widest_shown_line) break;
    append_shown(out, line, at, shown);
    shown_width += columns(shown);
    if (at + shown.length <= caret) {
      caret_line.append(line[at] == '\t' ? std::string(1, '\t') : std::string(columns(shown), ' '));
    } else if (at < end) {
      marked += columns(shown);
    }
    at += shown.length;
  }
  if (at < line.size()) out += "...";
  out += '\n';
  if (caret > line.size()) caret_line.append(caret - line.size(), ' ');
  caret_line += '^';
  if (marked > 1) caret_line.append(marked - 1, '~');
  out += caret_line;
  out += '\n';
}

const SourceFile* file_of(const SourceRange& range, const SourceMap& sources) {
  const SourceFile* file = range.file ? sources.find(*range.file) : nullptr;
  if (!file || (range.begin.line >= 1 && !file->has_line(range.begin.line))) return nullptr;  // past the end
  return file;
}

void render_one(const Diagnostic& d, const SourceMap& sources, std::string& out) {
  out += fmt::format("{}:{}:{}: {}: {}\n", printable(d.range.file_name()), d.range.begin.line,
                     character_column(d.range, sources), severity_name(d.severity), message_text(d.message));
  const SourceFile* file = file_of(d.range, sources);
  if (!file) return;
  const std::string_view line = file->line(d.range.begin.line);
  const auto caret = static_cast<std::size_t>(std::max(d.range.begin.column, 1) - 1);
  const bool long_range =
      d.range.end.line == d.range.begin.line && d.range.end.column > d.range.begin.column + 1;
  const std::size_t end = long_range ? static_cast<std::size_t>(d.range.end.column - 1) : caret + 1;
  render_line(line, caret, end, out);
}

}  // namespace

int character_column(std::string_view line, int byte_column) {
  const std::size_t bytes = std::min(static_cast<std::size_t>(std::max(byte_column, 1) - 1), line.size());
  int column = 1;
  for (std::size_t at = 0; at < bytes; ++column) {
    const Utf8Character c = utf8_character_at(line, at);
    at += c.length == 0 ? 1 : c.length;
  }
  return column + std::max(byte_column - 1 - static_cast<int>(line.size()), 0);
}

int character_column(const SourceRange& range, const SourceMap& sources) {
  const SourceFile* file = file_of(range, sources);
  if (!file) return range.begin.column;
  return character_column(file->line(range.begin.line), range.begin.column);
}

std::string printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t at = 0; at < text.size();) {
    const Shown shown = shown_at(text, at);
    append_shown(out, text, at, shown);
    at += shown.length;
  }
  return out;
}

std::string message_text(std::string_view message) {
  std::string out;
  std::size_t at = 0;
  while (at < message.size()) {
    const std::size_t open = message.find('`', at);
    const std::size_t close = open == std::string_view::npos ? open : message.find('`', open + 1);
    if (close == std::string_view::npos) break;
    out += printable(message.substr(at, open + 1 - at));
    const std::string_view word = message.substr(open + 1, close - open - 1);
    std::size_t cut = 0;
    for (std::size_t characters = 0; cut < word.size() && characters < longest_quoted_word; ++characters) {
      cut += shown_at(word, cut).length;
    }
    out += printable(word.substr(0, cut));
    if (cut < word.size()) out += "...";
    out += '`';
    at = close + 1;
  }
  out += printable(message.substr(at));
  return out;
}

std::string render(const Diagnostic& diagnostic, const SourceMap& sources) {
  std::string out;
  render_one(diagnostic, sources, out);
  for (const Diagnostic& note : diagnostic.notes) render_one(note, sources, out);
  return out;
}

}  // namespace slp
