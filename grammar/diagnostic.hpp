#pragma once
// Errors, warnings and notes about a source, and the one place they are turned into text.

#include <string>
#include <vector>

#include "grammar/source.hpp"

namespace slp {

enum class Severity { error, warning, note };

struct Diagnostic {
  Severity severity = Severity::error;
  SourceRange range;
  std::string message;            // in words; never a grammar-rule or C++ type name
  std::vector<Diagnostic> notes;  // follow-ups, printed as `note:` after the diagnostic
};

Diagnostic make_error(SourceRange range, std::string message);
Diagnostic make_warning(SourceRange range, std::string message);
Diagnostic make_note(SourceRange range, std::string message);

bool has_errors(const std::vector<Diagnostic>& diagnostics);

// `file:line:col: error: message`, then the source line and a caret under the column
// (a caret plus tildes to the end of the range when it stays on the line), then the notes.
// Lines of files that are not in `sources` are left out. The message is shown as message_text()
// makes it; a line wider than `widest_shown_line` columns is cut to that width around the caret,
// `...` marking each cut end; bytes are escaped as in printable() (a tab is kept).
std::string render(const Diagnostic& diagnostic, const SourceMap& sources);

// The column a message prints for the byte column `byte_column` of `line` (SourcePosition counts
// bytes): characters, so that `LET länge` reports the `=` at column 11, not 12. A UTF-8 sequence
// counts one, as does each byte of none; past the end of the line each byte counts one.
int character_column(std::string_view line, int byte_column);
// The same for the beginning of `range`, its line looked up in `sources` (the byte column when the
// file is not there).
int character_column(const SourceRange& range, const SourceMap& sources);

// Text from a source as a message shows it (commands.md, *Diagnostics*): each byte of a control
// character (tab and line break included), DEL, a C1 control, an invisible or direction-changing
// format character (U+200B-U+200F, U+2028-U+202E, U+2060-U+2069, U+FEFF), and each byte that
// is no part of a well-formed UTF-8 sequence, as `\xHH` (NUL is `\x00`); all else as it is.
std::string printable(std::string_view text);

// A message as it is printed, in text and in JSON: printable(), and each word quoted in
// backticks that is longer than `longest_quoted_word` characters cut to its first ones and `...`.
std::string message_text(std::string_view message);

inline constexpr std::size_t longest_quoted_word = 40;  // characters
inline constexpr std::size_t widest_shown_line = 120;   // columns

std::string_view severity_name(Severity severity);

}  // namespace slp
