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

void render_one(const Diagnostic& d, const SourceMap& sources, std::string& out) {
  out += fmt::format("{}:{}:{}: {}: {}\n", d.range.file_name(), d.range.begin.line, d.range.begin.column,
                     severity_name(d.severity), d.message);
  const SourceFile* file = d.range.file ? sources.find(*d.range.file) : nullptr;
  if (!file || (d.range.begin.line >= 1 && !file->has_line(d.range.begin.line))) return;  // past the end
  const std::string_view line = file->line(d.range.begin.line);
  out += fmt::format("{}\n", line);
  // Keep tabs in the padding so the caret lines up under tab-indented source.
  std::string caret;
  const auto column = static_cast<std::size_t>(std::max(d.range.begin.column, 1));
  for (std::size_t i = 0; i + 1 < column; ++i) caret += i < line.size() && line[i] == '\t' ? '\t' : ' ';
  caret += '^';
  if (d.range.end.line == d.range.begin.line && d.range.end.column > d.range.begin.column + 1) {
    const auto end =
        std::min(static_cast<std::size_t>(d.range.end.column - 1), std::max(line.size(), column));
    caret.append(end > column ? end - column : 0, '~');
  }
  out += caret;
  out += '\n';
}

}  // namespace

std::string render(const Diagnostic& diagnostic, const SourceMap& sources) {
  std::string out;
  render_one(diagnostic, sources, out);
  for (const Diagnostic& note : diagnostic.notes) render_one(note, sources, out);
  return out;
}

}  // namespace slp
