#include "language/diagnostic_output.hpp"

#include <ostream>

#include "language/json.hpp"

namespace slp {

void print_diagnostics(const std::vector<Diagnostic>& diagnostics, const SourceMap& sources,
                       std::ostream& out) {
  for (const Diagnostic& d : diagnostics) out << render(d, sources);
}

namespace {

// The column counts characters, as the text's `file:line:col` does (character_column): `LET länge`
// has its `=` at column 11 in both.
void write_fields(JsonWriter& w, const Diagnostic& d, const SourceMap& sources) {
  w.key("file").value(d.range.file_name());
  w.key("line").value(d.range.begin.line);
  w.key("column").value(character_column(d.range, sources));
  w.key("severity").value(severity_name(d.severity));
  w.key("message").value(message_text(d.message));
}

}  // namespace

std::string diagnostics_json(const std::vector<Diagnostic>& diagnostics, const SourceMap& sources) {
  JsonWriter w;
  w.begin_array();
  for (const Diagnostic& d : diagnostics) {
    w.begin_object();
    write_fields(w, d, sources);
    w.key("notes").begin_array();
    for (const Diagnostic& note : d.notes) {
      w.begin_object();
      write_fields(w, note, sources);
      w.end_object();
    }
    w.end_array();
    w.end_object();
  }
  w.end_array();
  return w.text();
}

}  // namespace slp
