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

namespace {

// The first `attribute OF object` of `e` (a sensor reading or a state's component), or null.
const Name* of_object(const Expression& e) {
  return std::visit(
      [](const auto& node) -> const Name* {
        using Node = std::decay_t<decltype(node)>;
        if constexpr (std::is_same_v<Node, OfExpression>) {
          return &node.object;
        } else if constexpr (std::is_same_v<Node, UnaryExpression>) {
          return of_object(*node.operand);
        } else if constexpr (std::is_same_v<Node, BinaryExpression>) {
          const Name* left = of_object(*node.left);
          return left ? left : of_object(*node.right);
        } else if constexpr (std::is_same_v<Node, CallExpression> || std::is_same_v<Node, VectorExpression>) {
          const auto& parts = [&node]() -> const std::vector<Expression>& {
            if constexpr (std::is_same_v<Node, CallExpression>) {
              return node.arguments;
            } else {
              return node.components;
            }
          }();
          for (const Expression& part : parts) {
            if (const Name* name = of_object(part)) return name;
          }
          return nullptr;
        } else {
          return nullptr;
        }
      },
      e.node);
}

}  // namespace

const Name* first_cell_name(const Block& block) {
  for (const Statement& s : block) {
    const Name* found = std::visit(
        [](const auto& node) -> const Name* {
          using Node = std::decay_t<decltype(node)>;
          if constexpr (requires { node.actuator; }) {
            return &node.actuator;  // MOVE, SET, INITIALIZE, HALT, EMERGENCY STOP, DEFINE's is second
          } else if constexpr (std::is_same_v<Node, FeedForwardStatement>) {
            return &node.components.front().sensor;
          } else if constexpr (requires { node.state; }) {
            return &node.state;  // TEACH, END INDEXING, SHIFT, INDEX, SIMULATE ... AT/OF state
          } else if constexpr (requires { node.sensor; }) {
            return &node.sensor;  // SIMULATE MEASUREMENT NOISE, FAILURE, RECOVERY
          } else if constexpr (requires { node.device; }) {
            return &node.device;  // SET ... OF device, WAIT FOR, SIMULATE INPUT
          } else if constexpr (std::is_same_v<Node, LetStatement>) {
            return of_object(node.value);
          } else if constexpr (std::is_same_v<Node, PrintStatement>) {
            for (const PrintItem& item : node.items) {
              if (const auto* e = std::get_if<Expression>(&item)) {
                if (const Name* name = of_object(*e)) return name;
              }
            }
            return nullptr;
          } else if constexpr (std::is_same_v<Node, IfStatement>) {
            for (const IfBranch& b : node.branches) {
              if (const Name* name = of_object(b.test)) return name;
              if (const Name* name = first_cell_name(b.body)) return name;
            }
            return node.else_body ? first_cell_name(*node.else_body) : nullptr;
          } else if constexpr (std::is_same_v<Node, RepeatStatement>) {
            const Name* name = of_object(node.count);
            return name ? name : first_cell_name(node.body);
          } else if constexpr (std::is_same_v<Node, WhileStatement>) {
            const Name* name = of_object(node.test);
            return name ? name : first_cell_name(node.body);
          } else if constexpr (std::is_same_v<Node, ForStatement>) {
            for (const Expression* e :
                 {&*node.from, &*node.to, static_cast<const Expression*>(node.step.get())}) {
              if (e) {
                if (const Name* name = of_object(*e)) return name;
              }
            }
            return first_cell_name(node.body);
          } else if constexpr (std::is_same_v<Node, TaskStatement>) {
            return first_cell_name(node.body);
          } else if constexpr (std::is_same_v<Node, SafetyStatement>) {
            const Name* name = of_object(node.test);
            return name ? name : first_cell_name(node.body);
          } else if constexpr (std::is_same_v<Node, TryStatement>) {
            if (const Name* name = first_cell_name(node.body)) return name;
            for (const FaultHandler& h : node.handlers) {
              if (const Name* name = first_cell_name(h.body)) return name;
            }
            return nullptr;
          } else if constexpr (std::is_same_v<Node, WaitStatement>) {
            return of_object(node.seconds);
          } else {
            return nullptr;  // USE, PERFORM, ABORT
          }
        },
        s.node);
    if (found) return found;
  }
  return nullptr;
}

std::optional<Diagnostic> no_definitions_warning(const CheckedProgram& checked) {
  if (checked.definitions_checked) return std::nullopt;
  const Name* name = first_cell_name(checked.program.statements);
  if (!name) return std::nullopt;
  return make_warning(
      name->range, fmt::format("`{}` and the program's other actuators, sensors and states are not checked: "
                               "it loads no definition files (no USE TASK, USE STATES or USE POSITIONS; "
                               "or give --task, --states, --positions)",
                               name->spelling));
}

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
    CheckedProgram checked = check_program_file(*source, folder, options.definitions, sources);
    if (auto warning = no_definitions_warning(checked)) {
      // In source order among the program's own diagnostics (those of other files come first).
      const auto later =
          std::find_if(checked.diagnostics.begin(), checked.diagnostics.end(), [&](const Diagnostic& d) {
            return d.range.file && *d.range.file == *source->name() &&
                   std::pair(d.range.begin.line, d.range.begin.column) >
                       std::pair(warning->range.begin.line, warning->range.begin.column);
          });
      checked.diagnostics.insert(later, std::move(*warning));
    }
    if (checked.statement_count == 0 && !has_errors(checked.diagnostics)) {
      // As `slp run` warns (issue 24): a program of comments and blank lines runs nothing.
      checked.diagnostics.push_back(
          make_warning(source->range(0, 0), "the program has no statements: nothing runs"));
    }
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
