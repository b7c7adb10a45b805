#pragma once
// Printing diagnostics for people (file:line:col, the line, a caret) or editors (a JSON array).

#include <iosfwd>
#include <vector>

#include "grammar/diagnostic.hpp"
#include "grammar/source.hpp"

namespace slp {

void print_diagnostics(const std::vector<Diagnostic>& diagnostics, const SourceMap& sources,
                       std::ostream& out);

// docs/commands.md: `[{"file", "line", "column", "severity", "message", "notes": [...]}]`, 1-based,
// the column in characters of the line in `sources` as in the text; a note is an object of the
// same shape without `notes`.
std::string diagnostics_json(const std::vector<Diagnostic>& diagnostics, const SourceMap& sources);

}  // namespace slp
