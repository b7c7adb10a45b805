#include "language/program_check.hpp"

#include <algorithm>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "grammar/parse.hpp"
#include "language/cell_builder.hpp"
#include "language/name_check.hpp"

namespace slp {

std::size_t count_statements(const Block& block) {
  std::size_t n = 0;
  for (const Statement& s : block) {
    ++n;
    std::visit(
        [&n](const auto& node) {
          using Node = std::decay_t<decltype(node)>;
          if constexpr (std::is_same_v<Node, IfStatement>) {
            for (const IfBranch& b : node.branches) n += count_statements(b.body);
            if (node.else_body) n += count_statements(*node.else_body);
          } else if constexpr (requires { node.body; }) {
            n += count_statements(node.body);
          }
        },
        s.node);
  }
  return n;
}

namespace {

// What the warning on untaught states needs from a program: the states it moves to, each with the
// motion statement, and the states it teaches (TEACH, DEFINE) anywhere.
struct Motions {
  struct Target {
    const Name* state;
    const SourceRange* motion;
    bool top_level;  // a statement of the program itself: every cycle reaches it unless it stops first
  };
  std::vector<Target> targets;   // in source order
  std::set<std::string> taught;  // keys
};

void collect_motions(const Block& block, Motions& motions, bool top_level) {
  for (const Statement& s : block) {
    std::visit(
        [&](const auto& node) {
          using Node = std::decay_t<decltype(node)>;
          if constexpr (std::is_same_v<Node, MoveStatement>) {
            if (node.target) motions.targets.push_back({&*node.target, &s.range, top_level});
          } else if constexpr (std::is_same_v<Node, TeachStatement> ||
                               std::is_same_v<Node, DefineStatement>) {
            motions.taught.insert(node.state.key);
          } else if constexpr (std::is_same_v<Node, IfStatement>) {
            for (const IfBranch& b : node.branches) collect_motions(b.body, motions, false);
            if (node.else_body) collect_motions(*node.else_body, motions, false);
          } else if constexpr (requires { node.body; }) {
            collect_motions(node.body, motions, false);
          }
        },
        s.node);
  }
}

}  // namespace

// language.md, MOVE: a state moved to that has no taught position and that the program never
// teaches would stop the run at its first motion; warned about once, at that motion.
std::vector<UntaughtMotion> untaught_motions(const Program& program, const CellDefinitions& cell) {
  std::vector<UntaughtMotion> untaught;
  if (!cell.states || cell.positions_unusable)
    return untaught;  // a positions file with errors: reported there
  Motions motions;
  collect_motions(program.statements, motions, true);
  std::set<std::string> seen;
  for (const Motions::Target& target : motions.targets) {
    const State* state = cell.states->find(target.state->key);
    if (!state || state->has_position() || motions.taught.count(target.state->key)) continue;
    if (!seen.insert(target.state->key).second) continue;
    // A motion of the program itself to it, before or after the first (every run reaches that one).
    UntaughtMotion u{state, target.state, target.motion};
    for (const Motions::Target& any : motions.targets) {
      if (any.top_level && any.state->key == target.state->key) {
        u.every_run_motion = any.motion;
        break;
      }
    }
    untaught.push_back(u);
  }
  return untaught;
}

namespace {

// A motion of the program itself (not in a block that may not run) is reached by every run unless
// an error stops it first: `slp run` stops before anything moves (CheckedProgram::certain_stops).
void warn_untaught_states(const Program& program, const CellDefinitions& cell,
                          std::vector<Diagnostic>& diagnostics, std::vector<CertainStop>& certain_stops) {
  for (const UntaughtMotion& u : untaught_motions(program, cell)) {
    diagnostics.push_back(make_warning(
        *u.first_motion,
        fmt::format("state `{}` has no taught position: {}, and the program never teaches it (TEACH "
                    "or DEFINE), so this motion would stop the run",
                    u.state->name(), missing_position_reason(cell))));
    if (u.every_run_motion) {
      certain_stops.push_back(
          {u.first_use->key, diagnostics.back(),
           make_error(*u.every_run_motion,
                      fmt::format("state `{}` has no taught position: {}, and the program never teaches it "
                                  "(TEACH or DEFINE); every run reaches this motion and would stop there, so "
                                  "the run does not start (nothing has moved)",
                                  u.state->name(), missing_position_reason(cell)))});
    }
  }
}

}  // namespace

CheckedProgram check_program_file(const SourceFile& source, const std::filesystem::path& folder,
                                  const DefinitionPaths& command_line, SourceMap& sources, bool list_names) {
  CheckedProgram checked;
  ParseResult parsed = parse(source);
  checked.program = std::move(parsed.program);
  checked.diagnostics = std::move(parsed.diagnostics);
  checked.statement_count = count_statements(checked.program.statements);

  DefinitionLoad load = load_definition_files(checked.program, folder, command_line, sources);
  checked.unreadable_definition_file = load.unreadable_file;
  checked.records = std::move(load.records);
  for (Diagnostic& d : load.diagnostics) checked.diagnostics.push_back(std::move(d));
  if (checked.records.any()) {
    checked.cell = build_cell(checked.records, checked.diagnostics);
    checked.definitions_checked = true;
  }
  CheckContext context;
  context.sources = &sources;
  context.list_names = list_names;
  CheckResult names = check_names(checked.program, checked.cell, checked.diagnostics, std::move(context));
  checked.bindings = std::move(names.bindings);
  checked.bound_names = std::move(names.bound_names);
  checked.variable_slots = std::move(names.variable_slots);
  checked.task_slots = std::move(names.task_slots);
  warn_untaught_states(checked.program, checked.cell, checked.diagnostics, checked.certain_stops);
  // The slots the checks bound the states the program teaches to (CheckResult::reserved_states).
  if (checked.cell.states) {
    for (const std::string& name : names.reserved_states) checked.cell.states->reserve(name);
  }
  // The program's own diagnostics in source order; those in other files (command-line definition
  // files) first, as they were found.
  const std::string& program_name = *source.name();
  std::stable_sort(checked.diagnostics.begin(), checked.diagnostics.end(),
                   [&program_name](const Diagnostic& a, const Diagnostic& b) {
                     const bool a_here = a.range.file && *a.range.file == program_name;
                     const bool b_here = b.range.file && *b.range.file == program_name;
                     if (a_here != b_here) return b_here;
                     if (!a_here) return false;
                     return std::pair(a.range.begin.line, a.range.begin.column) <
                            std::pair(b.range.begin.line, b.range.begin.column);
                   });
  return checked;
}
namespace {

// The first `attribute OF object` of `e` (a sensor reading or a state's component), or null.
const Name* of_object(const Expression& e) {
  return std::visit(
      [](const auto& node) -> const Name* {
        using Node = std::decay_t<decltype(node)>;
        if constexpr (std::is_same_v<Node, OfExpression>) {
          return &*node.object;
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

CheckedProgram check_program(const SourceFile& source, const std::filesystem::path& folder,
                             const DefinitionPaths& command_line, SourceMap& sources, bool list_names) {
  CheckedProgram checked = check_program_file(source, folder, command_line, sources, list_names);
  if (auto warning = no_definitions_warning(checked)) {
    // In source order among the program's own diagnostics (those of other files come first).
    const auto later =
        std::find_if(checked.diagnostics.begin(), checked.diagnostics.end(), [&](const Diagnostic& d) {
          return d.range.file && *d.range.file == *source.name() &&
                 std::pair(d.range.begin.line, d.range.begin.column) >
                     std::pair(warning->range.begin.line, warning->range.begin.column);
        });
    checked.diagnostics.insert(later, std::move(*warning));
  }
  if (checked.statement_count == 0 && !has_errors(checked.diagnostics)) {
    // As `slp run` warns (issue 24): a program of comments and blank lines runs nothing.
    checked.diagnostics.push_back(
        make_warning(source.range(0, 0), "the program has no statements: nothing runs"));
  }
  return checked;
}

}  // namespace slp
