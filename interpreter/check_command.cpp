#include "interpreter/check_command.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <ostream>
#include <utility>

#include "grammar/parse.hpp"
#include "language/diagnostic_output.hpp"
#include "language/file_io.hpp"
#include "language/program_check.hpp"

namespace slp {

int run_check(const CheckOptions& options, std::ostream& out, std::ostream& err) {
  CheckResults results;
  return run_check(options, out, err, results);
}

int run_check(const CheckOptions& options, std::ostream& out, std::ostream& err, CheckResults& results) {
  SourceMap& sources = results.sources;
  std::vector<Diagnostic> all;
  bool unreadable = false;
  bool errors = false;
  for (const std::string& name : options.files) {
    const std::string display_name = name == "-" ? "<stdin>" : name;
    // Read, not mapped: a mapped file that is truncated meanwhile ends the process with SIGBUS.
    FileText file = read_file_text(name);
    if (!file.text) {
      // Text: `f.slp: error: cannot read: ...`; JSON: the same error in the array (line 1, column 1),
      // so that the array never says "no problems" of a file it could not read.
      if (options.format == DiagnosticFormat::json) {
        all.push_back(make_error(SourceRange{FileName(display_name), {}, {}},
                                 fmt::format("cannot read: {}", file.error)));
      } else {
        err << fmt::format("{}: error: cannot read: {}\n", display_name, file.error);
      }
      unreadable = true;
      continue;
    }
    const SourceFile* source = &sources.add(display_name, std::move(*file.text));
    const std::filesystem::path folder =
        name == "-" ? std::filesystem::current_path() : std::filesystem::path(name).parent_path();
    CheckedProgram checked = check_program(*source, folder, options.definitions, sources);
    unreadable = unreadable || checked.unreadable_definition_file;
    const bool file_errors = has_errors(checked.diagnostics);
    errors = errors || file_errors;
    if (options.format == DiagnosticFormat::text) print_diagnostics(checked.diagnostics, sources, err);
    if (options.verbose && options.format == DiagnosticFormat::text) {
      std::size_t error_count = 0, warning_count = 0;
      for (const Diagnostic& d : checked.diagnostics) {
        (d.severity == Severity::error ? error_count : warning_count) += 1;
      }
      out << fmt::format("{}: {} statements, {} errors, {} warnings{}\n", display_name,
                         checked.statement_count, error_count, warning_count,
                         checked.definitions_checked ? "" : " (no definitions: syntax only)");
    }
    for (Diagnostic& d : checked.diagnostics) all.push_back(std::move(d));
    results.programs.push_back(std::move(checked));
  }
  if (options.format == DiagnosticFormat::json) out << diagnostics_json(all, sources) << '\n';
  if (unreadable) return 2;
  return errors ? 1 : 0;
}

}  // namespace slp
