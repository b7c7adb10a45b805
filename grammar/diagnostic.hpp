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
// Lines of files that are not in `sources` are left out.
std::string render(const Diagnostic& diagnostic, const SourceMap& sources);

std::string_view severity_name(Severity severity);

}  // namespace slp
