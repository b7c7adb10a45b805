#include "interpreter/diagnostic_output.hpp"

#include <ostream>

#include "interpreter/json.hpp"

namespace slp {

void print_diagnostics(const std::vector<Diagnostic>& diagnostics, const SourceMap& sources,
                       std::ostream& out) {
  for (const Diagnostic& d : diagnostics) out << render(d, sources);
}

namespace {

void write_fields(JsonWriter& w, const Diagnostic& d) {
  w.key("file").value(d.range.file_name());
  w.key("line").value(d.range.begin.line);
  w.key("column").value(d.range.begin.column);
  w.key("severity").value(severity_name(d.severity));
  w.key("message").value(message_text(d.message));
}

}  // namespace

std::string diagnostics_json(const std::vector<Diagnostic>& diagnostics) {
  JsonWriter w;
  w.begin_array();
  for (const Diagnostic& d : diagnostics) {
    w.begin_object();
    write_fields(w, d);
    w.key("notes").begin_array();
    for (const Diagnostic& note : d.notes) {
      w.begin_object();
      write_fields(w, note);
      w.end_object();
    }
    w.end_array();
    w.end_object();
  }
  w.end_array();
  return w.text();
}

}  // namespace slp
