#include "interpreter/check_command.hpp"

#include <fmt/format.h>

#include <optional>
#include <ostream>
#include <utility>

#include "grammar/parse.hpp"
#include "interpreter/diagnostic_output.hpp"
#include "interpreter/file_io.hpp"
#include "interpreter/program_check.hpp"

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
      err << fmt::format("{}: error: cannot read: {}\n", display_name, file.error);
      unreadable = true;
      continue;
    }
    const SourceFile* source = &sources.add(display_name, std::move(*file.text));
    const std::filesystem::path folder =
        name == "-" ? std::filesystem::current_path() : std::filesystem::path(name).parent_path();
    CheckedProgram checked = check_program_file(*source, folder, options.definitions, sources);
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
  if (options.format == DiagnosticFormat::json) out << diagnostics_json(all) << '\n';
  if (unreadable) return 2;
  return errors ? 1 : 0;
}

}  // namespace slp
