#include "language/name_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <unordered_map>
#include <utility>

#include "language/expression_eval.hpp"
#include "names/names.hpp"
#include "runtime/confidence.hpp"
#include "runtime/kalman_pair.hpp"
#include "runtime/named_table.hpp"
#include "runtime/noise.hpp"
#include "runtime/search_pattern.hpp"
#include "runtime/vector6.hpp"
#include "runtime/world_correction.hpp"

namespace slp {

namespace {

// `; did you mean `x`?` or nothing.
std::string suggestion(std::string_view name, const std::vector<std::string>& candidates,
                       SuggestionBudget& budget) {
  const auto nearest = nearest_name(name, candidates, budget);
  return nearest ? fmt::format("; did you mean `{}`?", *nearest) : std::string();
}

template <class Table>
std::vector<std::string> names_of(const Table& table) {
  std::vector<std::string> names;
  for (const auto& item : table) names.push_back(item.name());
  return names;
}

// The walk reads a tree of some 25 MB once, mostly from memory rather than cache: asking for the
// next pieces ahead (the statement after next, a vector's components, an operator's right operand)
// hides part of the wait.
template <class T>
void prefetch(const T* first, std::size_t count = 1) {
  const char* const bytes = reinterpret_cast<const char*>(first);
  for (std::size_t at = 0; at < count * sizeof(T); at += 64) __builtin_prefetch(bytes + at);
}

class Checker {
 public:
  Checker(const CellDefinitions& cell, std::vector<Diagnostic>& diagnostics, const CheckContext& context)
      : task_(cell.task ? &*cell.task : nullptr),
        states_(cell.states ? &*cell.states : nullptr),
        diagnostics_(diagnostics),
        variables_(context.variables.begin(), context.variables.end()),
        known_tasks_(context.tasks.begin(), context.tasks.end()),
        sources_(context.sources),
        unknown_states_(context.unknown_states),
        variable_slots_(context.variable_slots ? context.variable_slots : &own_variable_slots_),
        task_slots_(context.task_slots ? context.task_slots : &own_task_slots_),
        reserved_states_(context.reserved_states) {
    for (const std::string& key : cell.positions_without_state) {
      unknown_uses_.emplace("state/" + key, UnknownUses{static_cast<std::size_t>(-1), 0, {}});
    }
  }

  // One walk over the program. A name may be used before the statement that defines it (a LET
  // further down, a TASK at the end), so a use not yet defined leaves a place in the diagnostics,
  // filled or dropped once the walk has seen every definition: the diagnostics come out in the
  // order of a walk that had collected the definitions first.
  void run(const Program& program) {
    const std::size_t first = diagnostics_.size();
    variables_.insert(program.unparsed_assignments.begin(), program.unparsed_assignments.end());
    block(program.statements);
    note_unknown_uses();
    resolve_pending(first);
    check_arguments();
    if (reserved_states_) *reserved_states_ = std::move(new_reserved_);
  }

 private:
  // --- What the program itself defines -----------------------------------------------------------

  void define(const Statement& s) {
    if (const auto* let = std::get_if<LetStatement>(&s.node)) {
      variables_.insert(let->variable.key);
      bind_variable(let->variable);
    }
    if (const auto* loop = std::get_if<ForStatement>(&s.node)) {
      variables_.insert(loop->variable.key);
      bind_variable(loop->variable);
    }
    if (const auto* task = std::get_if<TaskStatement>(&s.node)) {
      for (const Name& p : task->parameters) {
        variables_.insert(p.key);  // each PERFORM gives them values
        bind_variable(p);
      }
      task->name.binding = Binding{Binding::Kind::task, task_slots_->slot(task->name.key), 0};
      task_nodes_.emplace(task->name.key, task);
      const auto [it, inserted] = tasks_.emplace(task->name.key, &task->name);
      if (!inserted) {
        Diagnostic d =
            make_error(task->name.range, fmt::format("task `{}` is defined twice", task->name.spelling));
        d.notes.push_back(make_note(it->second->range, "the first definition is here"));
        twice_defined_tasks_.push_back(std::move(d));
      }
    }
  }

  // A use of a variable or task not defined (yet) where the walk met it.
  struct Pending {
    std::size_t at;  // its place in diagnostics_
    const Name* name;
    bool task;  // PERFORM, else a variable
  };

  void leave_place(const Name& name, bool task) {
    pending_.push_back(Pending{diagnostics_.size(), &name, task});
    diagnostics_.emplace_back();
  }

  void resolve_pending(std::size_t first) {
    std::vector<bool> drop(diagnostics_.size() - first, false);
    for (const Pending& p : pending_) {
      std::optional<Diagnostic> d = p.task ? unknown_task(*p.name) : unassigned_variable(*p.name);
      if (d) {
        diagnostics_[p.at] = std::move(*d);
      } else {
        drop[p.at - first] = true;
      }
    }
    std::size_t kept = first;
    for (std::size_t i = first; i < diagnostics_.size(); ++i) {
      if (drop[i - first]) continue;
      if (kept != i) diagnostics_[kept] = std::move(diagnostics_[i]);
      ++kept;
    }
    diagnostics_.resize(kept);
    // The tasks defined twice come first, as found by a walk that collected the definitions first.
    diagnostics_.insert(diagnostics_.begin() + static_cast<std::ptrdiff_t>(first),
                        std::make_move_iterator(twice_defined_tasks_.begin()),
                        std::make_move_iterator(twice_defined_tasks_.end()));
  }

  // --- Names of the cell ---------------------------------------------------------------------------

  void error(const SourceRange& range, std::string message) {
    diagnostics_.push_back(make_error(range, std::move(message)));
  }

  // An unknown actuator, sensor or state is reported at its first use only, and a note there
  // counts the others (one mistake, one error); a state a position names that the state file
  // lacks was reported at the position. True for the use to report.
  struct UnknownUses {
    std::size_t at;      // its error in diagnostics_; none for a position's state
    std::size_t more;    // uses after the first
    SourceRange second;  // the second use
  };
  bool first_unknown_use(const Name& name, std::string_view kind) {
    const auto [it, first] = unknown_uses_.try_emplace(fmt::format("{}/{}", kind, name.key),
                                                       UnknownUses{diagnostics_.size(), 0, {}});
    if (!first && it->second.more++ == 0) it->second.second = name.range;
    return first;
  }
  void note_unknown_uses() {
    for (const auto& [key, uses] : unknown_uses_) {
      if (uses.more == 0 || uses.at >= diagnostics_.size()) continue;
      const std::string others =
          uses.more == 1 ? ""
                         : fmt::format(" and at {} more place{}", uses.more - 1, uses.more == 2 ? "" : "s");
      diagnostics_[uses.at].notes.push_back(
          make_note(uses.second, fmt::format("used again here{}, not reported again", others)));
    }
  }

  // What else a name is, for "`camera` is a sensor, not an actuator".
  std::string other_kind(const Name& name) const {
    if (task_ && task_->find_sensor(name.key)) return "a sensor";
    if (task_ && task_->find_actuator(name.key)) return "an actuator";
    if (states_ && states_->find(name.key)) return "a state";
    if (task_ && task_->io_channels().has_device(name.key)) return "an I/O device";
    return {};
  }

  const Actuator* actuator(const Name& name) {
    if (!task_) return nullptr;
    if (const auto index = task_->actuators().index_of(name.key)) {
      bind(name, Binding::Kind::actuator, *index);
      return &task_->actuators().at(*index);
    }
    const std::string other = other_kind(name);
    if (!other.empty()) {
      error(name.range, fmt::format("`{}` is {}, not an actuator", name.spelling, other));
    } else {
      if (first_unknown_use(name, "actuator")) {
        error(name.range, fmt::format("unknown actuator `{}`{}", name.spelling,
                                      suggestion(name.spelling, names_of(task_->actuators()), budget_)));
      }
    }
    return nullptr;
  }

  const Sensor* sensor(const Name& name) {
    if (!task_) return nullptr;
    if (const auto index = task_->sensors().index_of(name.key)) {
      bind(name, Binding::Kind::sensor, *index);
      return &task_->sensors().at(*index);
    }
    const std::string other = other_kind(name);
    if (!other.empty()) {
      error(name.range, fmt::format("`{}` is {}, not a sensor", name.spelling, other));
    } else {
      if (first_unknown_use(name, "sensor")) {
        error(name.range, fmt::format("unknown sensor `{}`{}", name.spelling,
                                      suggestion(name.spelling, names_of(task_->sensors()), budget_)));
      }
    }
    return nullptr;
  }

  const State* state(const Name& name) {
    if (!states_) return nullptr;
    if (const auto slot = states_->slot_of(name.key)) {
      if (const State* s = states_->at_slot(*slot)) {
        bind_state(name, *slot);
        return s;
      }
    }
    if (const auto taught = taught_.find(name.key); taught != taught_.end()) {
      bind_state(name, taught->second.slot);
      return nullptr;  // the program teaches it (language.md, TEACH)
    }
    const std::string other = other_kind(name);
    if (!other.empty()) {
      error(name.range, fmt::format("`{}` is {}, not a state", name.spelling, other));
      return nullptr;
    }
    if (unknown_states_) unknown_states_->push_back(&name);
    if (first_unknown_use(name, "state")) {
      error(name.range, fmt::format("unknown state `{}`{}", name.spelling,
                                    suggestion(name.spelling, state_names(), budget_)));
    }
    return nullptr;
  }

  // What the evaluator uses instead of looking the name up again (grammar/ast.hpp Binding).
  void bind(const Name& name, Binding::Kind kind, std::size_t index) const {
    name.binding = Binding{kind, static_cast<std::uint32_t>(index), task_->stamp()};
  }
  void bind_state(const Name& name, std::size_t slot) const {
    name.binding = Binding{Binding::Kind::state, static_cast<std::uint32_t>(slot), states_->stamp()};
  }
  // `x`, ..., `t` of a state's or an actuator's pose.
  static void bind_component(const Name& name) {
    if (const int i = component_index(name.key); i >= 0)
      name.binding = Binding{Binding::Kind::component, static_cast<std::uint32_t>(i), 0};
  }
  void bind_variable(const Name& name) const {
    if (name.key == "cycle") {
      name.binding = Binding{Binding::Kind::builtin, 0, 0};
    } else if (name.key == "on") {
      name.binding = Binding{Binding::Kind::builtin, 1, 0};
    } else if (name.key == "off") {
      name.binding = Binding{Binding::Kind::builtin, 2, 0};
    } else {
      name.binding = Binding{Binding::Kind::variable, variable_slots_->slot(name.key), 0};
    }
  }

  void attribute(const Sensor& s, const Name& name) {
    if (const auto index = attribute_index(s, name.key)) {
      bind(name, Binding::Kind::attribute, *index);
      return;
    }
    std::vector<std::string> own;
    for (const Attribute& a : s.attributes()) own.push_back(a.name);
    for (const Sensor& other : task_->sensors()) {
      if (&other != &s && attribute_index(other, name.key)) {
        error(name.range, fmt::format("`{}` is an attribute of `{}`, not of `{}` (whose attributes are {})",
                                      name.spelling, other.name(), s.name(), fmt::join(own, ", ")));
        return;
      }
    }
    error(name.range, fmt::format("sensor `{}` has no attribute `{}`{}", s.name(), name.spelling,
                                  suggestion(name.spelling, own, budget_)));
  }

  // A sensor servoing an actuator needs their relationship (files.md, *Installed task file*).
  void servo_pair(const Actuator& a, const Sensor& s, const Name& sensor_name) {
    if (task_->can_servo(a.name(), s.name())) return;
    if (s.is_static()) {
      error(sensor_name.range,
            fmt::format("static sensor `{}` has no `world {}` relationship, so it cannot servo `{}`",
                        s.name(), s.name(), a.name()));
    } else {
      error(sensor_name.range,
            fmt::format(
                "sensor `{}` cannot servo actuator `{}`: the installed task has no `{} {}` relationship "
                "(the pair is not applicable)",
                s.name(), a.name(), a.name(), s.name()));
    }
  }

  // --- Digital I/O (language.md, *Digital I/O*) ----------------------------------------------------

  // `channel OF device` in an expression, when `device` has channels: true when it is one of them
  // (or was reported as a wrong one); false to read it as a sensor's, a state's or an actuator's.
  bool io_of(const OfExpression& of) {
    if (!task_ || !task_->io_channels().has_device(of.object.key)) return false;
    if (const auto index = task_->io_channels().index_of(of.object.key, of.attribute.key)) {
      bind(of.attribute, Binding::Kind::io_channel, *index);
      return true;
    }
    // An actuator with tool I/O: `x OF gripper` is still where the arm is.
    if (task_->find_actuator(of.object.key) && component_index(of.attribute.key) >= 0) return false;
    unknown_channel(of.attribute, of.object);
    return true;
  }

  void unknown_channel(const Name& channel, const Name& device) {
    std::vector<std::string> own;
    for (const IoChannel* c : task_->io_channels().of_device(device.key)) own.push_back(c->name);
    error(channel.range, fmt::format("`{}` has no input or output `{}`{}", device.spelling, channel.spelling,
                                     suggestion(channel.spelling, own, budget_)));
  }

  // The channel of SET (an output), WAIT FOR and SIMULATE INPUT (an input); `statement` names the
  // statement for messages.
  const IoChannel* io_channel(const Name& channel, const Name& device, IoDirection direction,
                              std::string_view statement) {
    if (!task_) return nullptr;
    const IoChannels& channels = task_->io_channels();
    if (!channels.has_device(device.key)) {
      const std::string other = other_kind(device);
      if (!other.empty()) {
        error(device.range, fmt::format("`{}` is {} with no inputs or outputs (no I/O line of the installed "
                                        "task names it)",
                                        device.spelling, other));
      } else if (first_unknown_use(device, "I/O device")) {
        error(device.range, fmt::format("unknown I/O device `{}`{}", device.spelling,
                                        suggestion(device.spelling, channels.devices(), budget_)));
      }
      return nullptr;
    }
    const auto index = channels.index_of(device.key, channel.key);
    if (!index) {
      unknown_channel(channel, device);
      return nullptr;
    }
    bind(channel, Binding::Kind::io_channel, *index);
    const IoChannel* found = &channels.all()[*index];
    if (found->direction != direction) {
      const bool want_output = direction == IoDirection::output;
      error(channel.range,
            fmt::format("`{} OF {}` is an {}: `{}` {}", channel.spelling, device.spelling,
                        want_output ? "input" : "output", statement,
                        want_output
                            ? "sets outputs only"
                            : fmt::format("takes inputs only (an output's level reads as `{} OF {} = ON`)",
                                          channel.spelling, device.spelling)));
    }
    return found;
  }

  // SIMULATE INPUT's AFTER: a number, not negative when constant.
  void delay(const Expression& e) {
    expression(e, Want::number);
    if (const auto value = constant_number(e); value && *value < 0) {
      error(e.range, fmt::format("the delay cannot be negative ({} seconds)", as_written(e, *value)));
    }
  }

  void check(const SetOutputStatement& n) { io_channel(n.channel, n.device, IoDirection::output, "SET"); }
  void check(const WaitForInputStatement& n) {
    io_channel(n.channel, n.device, IoDirection::input, "WAIT FOR");
    expression(n.limit, Want::number);
    if (const auto value = constant_number(n.limit);
        value && (*value < 0 || *value > io_wait_limit_seconds)) {
      error(n.limit.range, fmt::format("the time limit of `WAIT FOR` is 0 to {} seconds, not {}",
                                       io_wait_limit_seconds, as_written(n.limit, *value)));
    }
  }
  void check(const SimulateInputStatement& n) {
    io_channel(n.channel, n.device, IoDirection::input, "SIMULATE INPUT");
    if (n.after) delay(*n.after);
  }
  // SIMULATE FAILURE and RECOVERY take a sensor or an I/O device (its slave fails as a whole).
  void failing_device(const Name& name) {
    if (task_ && !task_->find_sensor(name.key) && task_->io_channels().has_device(name.key)) {
      bind(name, Binding::Kind::io_device, 0);
      return;
    }
    sensor(name);
  }

  // --- Expressions ---------------------------------------------------------------------------------

  enum class Want { number, test, vector };

  // `cycle`, and the levels `ON` and `OFF` (1 and 0, language.md, *Digital I/O*).
  static bool builtin(const std::string& key) { return key == "cycle" || key == "on" || key == "off"; }
  bool assigned(const std::string& key) const { return builtin(key) || variables_.count(key) != 0; }

  void variable(const Name& name) {
    bind_variable(name);
    if (!assigned(name.key)) leave_place(name, false);
  }

  // Once every LET and FOR is known.
  std::optional<Diagnostic> unassigned_variable(const Name& name) const {
    if (assigned(name.key)) return std::nullopt;
    std::string message =
        fmt::format("variable `{}` is never assigned (no `LET` or `FOR` gives it a value)", name.spelling);
    Diagnostic d = make_error(name.range, "");
    // `a-b` is one name; if a and b are variables the user meant a subtraction.
    const auto dash = name.key.find('-');
    if (dash != std::string::npos) {
      const std::string left = name.key.substr(0, dash), right = name.key.substr(dash + 1);
      if ((variables_.count(left) || left == "cycle") && (variables_.count(right) || right == "cycle")) {
        d.notes.push_back(make_note(
            name.range,
            fmt::format("`{}` is one name; to subtract, write `{} - {}` with "
                        "spaces around `-`",
                        name.spelling, name.spelling.substr(0, dash), name.spelling.substr(dash + 1))));
      }
    }
    if (budget_.letter_pairs > 0) {  // else not even the candidates are gathered
      std::vector<std::string> candidates(variables_.begin(), variables_.end());
      candidates.push_back("cycle");
      message += suggestion(name.spelling, candidates, budget_);
    }
    d.message = std::move(message);
    return d;
  }

  void of(const OfExpression& of) {
    if (io_of(of)) return;
    const Sensor* s = task_ ? task_->find_sensor(of.object.key) : nullptr;
    const State* st = states_ ? states_->find(of.object.key) : nullptr;
    const Actuator* a =
        task_ && !s && !st && !taught_.count(of.object.key) ? task_->find_actuator(of.object.key) : nullptr;
    const bool component = component_index(of.attribute.key) >= 0;
    if (a) {
      // `x OF act`: where the actuator is (language.md, *Guarded motion*).
      actuator(of.object);  // found: binds it
      bind_component(of.attribute);
      if (!component) {
        error(of.attribute.range,
              fmt::format("an actuator's pose has the components x, y, z, o, a and t, not `{}`",
                          of.attribute.spelling));
      }
    } else if (s && st) {
      error(of.object.range, fmt::format("`{}` is both a sensor and a state, so `{} OF {}` is ambiguous",
                                         of.object.spelling, of.attribute.spelling, of.object.spelling));
    } else if (s) {
      sensor(of.object);  // found: binds it
      attribute(*s, of.attribute);
    } else if (st) {
      state(of.object);  // found: binds it
      bind_component(of.attribute);
      if (!component) {
        error(of.attribute.range,
              fmt::format("a state has the components x, y, z, o, a and t, not `{}`", of.attribute.spelling));
      }
    } else if (component && states_) {
      state(of.object);  // reports the unknown state, or binds one the program teaches
      bind_component(of.attribute);
    } else if (task_) {
      sensor(of.object);  // reports the unknown sensor
    } else if (states_) {
      state(of.object);
    }
  }

  void expression(const Expression& e, Want want) {
    const bool test = is_test(e);
    const bool vector = std::holds_alternative<VectorExpression>(e.node);
    const auto* read = std::get_if<OfExpression>(&e.node);
    if (want == Want::test && !test && read && task_ &&
        task_->io_channels().find(read->object.key, read->attribute.key)) {
      error(e.range,
            fmt::format("expected a test: `{0} OF {1}` reads 1 (ON) or 0 (OFF), so compare it: `{0} OF {1} = "
                        "ON`",
                        read->attribute.spelling, read->object.spelling));
    } else if (want == Want::test && !test) {
      error(e.range, "expected a test (a comparison such as `x > 0`, joined by `AND`, `OR`, `NOT`)");
    } else if (want == Want::number && test) {
      error(e.range, "a test is not a number; a number is wanted here");
    } else if (want == Want::number && vector) {
      error(e.range, "a vector is not a number; a number is wanted here");
    } else if (want == Want::vector && !vector) {
      error(e.range, "expected a vector of six numbers `(x, y, z, o, a, t)`");
    }
    sub_expression(e, want);
  }

  void sub_expression(const Expression& e, Want want) {
    std::visit(
        [&](const auto& node) {
          using Node = std::decay_t<decltype(node)>;
          if constexpr (std::is_same_v<Node, VariableExpression>) {
            variable(node.name);
          } else if constexpr (std::is_same_v<Node, UnaryExpression>) {
            sub_expression(*node.operand, node.op == UnaryOperator::logical_not ? Want::test : Want::number);
          } else if constexpr (std::is_same_v<Node, BinaryExpression>) {
            const bool logical =
                node.op == BinaryOperator::logical_and || node.op == BinaryOperator::logical_or;
            const Want operands = logical ? Want::test : Want::number;
            prefetch(node.right.get());
            expression(*node.left, operands);
            expression(*node.right, operands);
            if (node.op == BinaryOperator::divide) {
              if (const auto divisor = constant_number(*node.right); divisor && *divisor == 0.0) {
                error(node.operator_range, "division by zero");
              }
            }
          } else if constexpr (std::is_same_v<Node, CallExpression>) {
            const bool variadic = node.function == Function::min || node.function == Function::max;
            if (variadic ? node.arguments.size() < 2 : node.arguments.size() != 1) {
              error(node.name.range,
                    fmt::format("`{}` takes {} argument{}, not {}", node.name.spelling,
                                variadic ? "at least 2" : "1", variadic ? "s" : "", node.arguments.size()));
            }
            for (const Expression& a : node.arguments) expression(a, Want::number);
          } else if constexpr (std::is_same_v<Node, OfExpression>) {
            of(node);
          } else if constexpr (std::is_same_v<Node, VectorExpression>) {
            if (want == Want::vector && node.components.size() != 6) {
              error(e.range, fmt::format("a vector has six components (x, y, z, o, a, t); this one has {}",
                                         node.components.size()));
            }
            prefetch(node.components.data(), node.components.size());
            for (const Expression& c : node.components) expression(c, Want::number);
          }
        },
        e.node);
  }

  // A constant count must be a whole number from 0 (1 when `positive`) to `maximum` (language.md,
  // *Errors*).
  void whole_count(const Expression& e, std::string_view what, bool positive, double maximum) {
    expression(e, Want::number);
    const auto value = constant_number(e);
    if (!value) return;
    if (*value != std::floor(*value) || *value < (positive ? 1 : 0)) {
      error(e.range, fmt::format("{} must be a {} whole number, not {}", what,
                                 positive ? "positive" : "non-negative", as_written(e, *value)));
    } else if (*value > maximum) {
      error(e.range, fmt::format("{} must be at most {}, not {}", what, maximum, as_written(e, *value)));
    }
  }

  // A number literal as it stands in the source (`1e19`, cut after 40 characters); any other
  // constant as computed.
  std::string as_written(const Expression& e, double value) const {
    const bool literal = std::holds_alternative<NumberLiteral>(e.node);
    const SourceFile* file = literal && sources_ && e.range.file ? sources_->find(*e.range.file) : nullptr;
    if (file && e.range.begin.line == e.range.end.line && e.range.end.column > e.range.begin.column) {
      const std::string_view line = file->line(e.range.begin.line);
      const auto begin = static_cast<std::size_t>(e.range.begin.column - 1);
      const auto length = static_cast<std::size_t>(e.range.end.column - e.range.begin.column);
      if (begin + length <= line.size()) {
        const std::string_view text = line.substr(begin, length);
        return text.size() <= 40 ? std::string(text) : fmt::format("{}...", text.substr(0, 40));
      }
    }
    return fmt::format("{}", value);
  }

  void percent(const Expression& e, std::string_view what) {
    expression(e, Want::number);
    const auto value = constant_number(e);
    if (value && (*value < 0 || *value > 100)) {
      error(e.range, fmt::format("{} is a percentage from 0 to 100, not {}", what, *value));
    }
  }

  // --- Statements ----------------------------------------------------------------------------------

  void block(const Block& statements) {
    for (std::size_t i = 0; i < statements.size(); ++i) {
      if (i + 2 < statements.size()) prefetch(&statements[i + 2]);
      statement(statements[i]);
    }
  }

  void conditions(const Actuator* a, const State* target, const std::vector<Condition>& conditions) {
    prefetch(conditions.data(), conditions.size());
    for (auto c = conditions.begin(); c != conditions.end(); ++c) {
      expression(c->value, Want::number);
      const Sensor* s = sensor(c->sensor);
      if (s) {
        attribute(*s, c->attribute);
        if (a && can_servo(*a, *s)) {
          if (const auto index = attribute_index(*s, c->attribute.key); index && target) {
            pair_gain(*a, *target, *s, *index, c->sensor.range);
            promise(*a, *target, *s, *index, c->sensor.range, true);
          }
        } else if (a) {
          servo_pair(*a, *s, c->sensor);
        }
      }
      // An `ACHIEVING` has a few conditions: a scan of those before finds the first on the same
      // attribute of the same sensor.
      const auto first = std::find_if(conditions.begin(), c, [&c](const Condition& before) {
        return before.attribute.key == c->attribute.key && before.sensor.key == c->sensor.key;
      });
      if (first != c) {
        Diagnostic d = make_error(c->range, fmt::format("`{} OF {}` is a condition twice in one `ACHIEVING`",
                                                        c->attribute.spelling, c->sensor.spelling));
        d.notes.push_back(make_note(first->range, "the first condition on it is here"));
        diagnostics_.push_back(std::move(d));
      }
    }
  }

  // Sensor::attribute_index, asked once per sensor and attribute (it lowers every attribute's name).
  std::optional<std::size_t> attribute_index(const Sensor& s, const std::string& key) {
    auto& of_sensor = attribute_indices_[&s];
    if (const auto found = of_sensor.find(key); found != of_sensor.end()) return found->second;
    return of_sensor.emplace(key, s.attribute_index(key)).first->second;
  }

  // InstalledTask::can_servo, asked once per pair: the cell does not change during a check.
  bool can_servo(const Actuator& a, const Sensor& s) {
    const auto [it, inserted] = can_servo_.try_emplace({&a, &s}, false);
    if (inserted) it->second = task_->can_servo(a.name(), s.name());
    return it->second;
  }

  void statement(const Statement& s) {
    define(s);
    const Statement* outer = current_;
    current_ = &s;
    std::visit([&](const auto& node) { check(node); }, s.node);
    current_ = outer;
  }

  void check(const UseStatement&) {}
  void check(const TeachStatement& n) {
    teach(n.state);
    expression(n.coordinates, Want::vector);
  }
  void check(const DefineStatement& n) {
    teach(n.state);
    actuator(n.actuator);
  }
  // TEACH and DEFINE define a state the state file lacks (language.md: "define or overwrite"):
  // the program may name it from there on.
  // Its slot is reserved before the run (CheckContext::reserved_states), so that its uses are
  // bound to it like those of the file's states.
  void teach(const Name& name) {
    if (!states_) return;
    const std::optional<std::size_t> slot = states_->slot_of(name.key);
    if ((slot && states_->at_slot(*slot)) || taught_.count(name.key)) {
      state(name);  // binds it
      return;
    }
    if (!other_kind(name).empty()) {
      state(name);  // `TEACH puma AS …`: says what `puma` is
      return;
    }
    // A slot an earlier check reserved for the name (a REPL line), else the next one.
    std::size_t taught_slot = states_->slot_count() + new_reserved_.size();
    if (slot) {
      taught_slot = *slot;
    } else {
      new_reserved_.push_back(name.spelling);
    }
    taught_.emplace(name.key, Taught{name.spelling, taught_slot});
    bind_state(name, taught_slot);
  }
  std::vector<std::string> state_names() const {
    std::vector<std::string> names = names_of(*states_);
    for (const auto& [key, taught] : taught_) names.push_back(taught.spelling);
    return names;
  }
  void check(const MoveStatement& n) {
    const Actuator* a = actuator(n.actuator);
    const State* target = n.target ? state(*n.target) : nullptr;
    if (n.indexed_by) state(*n.indexed_by);
    if (n.steps) whole_count(*n.steps, "the number of steps", true, max_straight_steps);
    if (n.by) expression(*n.by, Want::vector);
    if (n.until) expression(*n.until, Want::test);
    conditions(a, target, n.conditions);
    if (n.target && !target && taught_.count(n.target->key) && !n.conditions.empty() &&
        warned_taught_.insert(n.target->key).second) {
      diagnostics_.push_back(make_warning(
          n.target->range,
          fmt::format("state `{}` is taught by the program and is not in the state file, so it has no "
                      "system noise and no tolerance: a servo there starts with gain 0 and would ignore "
                      "the sensor; give it an entry in the state file",
                      n.target->spelling)));
    }
  }
  void check(const EndIndexingStatement& n) { state(n.state); }
  void check(const FeedForwardStatement& n) {
    // language.md, *FEED-FORWARD*: the attributes are of one sensor (one reading, one cycle of
    // one pair), each once.
    const FeedForwardComponent& first = n.components.front();
    const Sensor* s = sensor(first.sensor);
    for (auto c = n.components.begin(); c != n.components.end(); ++c) {
      if (c == n.components.begin() || c->sensor.key == first.sensor.key) {
        if (s) attribute(*s, c->attribute);
      } else if (s && task_->find_sensor(c->sensor.key)) {
        Diagnostic d = make_error(
            c->sensor.range,
            fmt::format("a `FEED-FORWARD` reads one sensor: `{}` is not `{}`, the sensor of its first "
                        "attribute; write one `FEED-FORWARD` for each sensor",
                        c->sensor.spelling, first.sensor.spelling));
        d.notes.push_back(make_note(first.sensor.range, "the first attribute's sensor is here"));
        diagnostics_.push_back(std::move(d));
      } else if (const Sensor* other = sensor(c->sensor)) {
        attribute(*other, c->attribute);  // the first sensor is unknown: this one may be meant
      }
      if (c == n.components.begin() && s && !s->is_static() && !carrier(*s)) {
        error(first.sensor.range, fmt::format("dynamic sensor `{}` rides on no actuator (no relationship "
                                              "block names it), so its reading cannot be placed in the world",
                                              s->name()));
      }
      expression(c->setpoint, Want::number);
      const auto twice = std::find_if(n.components.begin(), c, [&c](const FeedForwardComponent& before) {
        return before.attribute.key == c->attribute.key && before.sensor.key == c->sensor.key;
      });
      if (twice != c) {
        Diagnostic d = make_error(c->range, fmt::format("`{} OF {}` is twice in one `FEED-FORWARD`",
                                                        c->attribute.spelling, c->sensor.spelling));
        d.notes.push_back(make_note(twice->range, "the first time is here"));
        diagnostics_.push_back(std::move(d));
      }
    }
    if (s) independent_attributes(*s, n.components);
    const State* st = state(n.state);
    if (!s || !st || !carrier(*s)) return;
    for (const FeedForwardComponent& c : n.components) {
      if (c.sensor.key != first.sensor.key) continue;
      if (const auto index = attribute_index(*s, c.attribute.key)) {
        pair_gain(*carrier(*s), *st, *s, *index, c.sensor.range);
        promise(*carrier(*s), *st, *s, *index, c.sensor.range, false);
      }
    }
  }
  // Two translating attributes (no turn) of one FEED-FORWARD correct along their directions `p`
  // wherever the sensor is: when those are not orthogonal the cycle cannot tell the two errors
  // apart (language.md, *FEED-FORWARD*). Turning attributes depend on the pose: the runtime checks.
  void independent_attributes(const Sensor& s, const std::vector<FeedForwardComponent>& components) {
    const auto translating = [&](const FeedForwardComponent& c) -> const Attribute* {
      if (c.sensor.key != components.front().sensor.key) return nullptr;
      const auto index = attribute_index(s, c.attribute.key);
      if (!index) return nullptr;
      const Attribute& a = s.attribute(*index);
      return a.correction.q.isZero(0.0) && !a.correction.p.isZero(0.0) ? &a : nullptr;
    };
    for (auto c = components.begin(); c != components.end(); ++c) {
      const Attribute* later = translating(*c);
      if (!later) continue;
      for (auto before = components.begin(); before != c; ++before) {
        const Attribute* earlier = translating(*before);
        if (!earlier || earlier == later) continue;
        const Eigen::Vector3d& p = earlier->correction.p;
        const Eigen::Vector3d& q = later->correction.p;
        if (std::abs(p.dot(q)) <= 1e-9 * p.norm() * q.norm()) continue;
        Diagnostic d = make_error(
            c->range, fmt::format("`{}` and `{}` of sensor `{}` correct along directions that are not "
                                  "independent, so one cycle cannot tell their errors apart; feed them "
                                  "forward in two statements",
                                  earlier->name, later->name, s.name()));
        d.notes.push_back(make_note(before->range, "the other attribute is here"));
        diagnostics_.push_back(std::move(d));
        break;
      }
    }
  }
  void check(const ShiftStatement& n) {
    state(n.state);
    expression(n.by, Want::vector);
  }
  void check(const IndexStatement& n) {
    state(n.state);
    state(n.index);
  }
  void check(const SetSpeedStatement& n) {
    actuator(n.actuator);
    percent(n.value, "a speed");
  }
  void check(const SetAccelerationStatement& n) {
    actuator(n.actuator);
    percent(n.value, "an acceleration");
  }
  void check(const InitializeStatement& n) { actuator(n.actuator); }
  void check(const HaltStatement& n) { actuator(n.actuator); }
  void check(const EmergencyStopStatement& n) { actuator(n.actuator); }
  void check(const LetStatement& n) {
    builtin_not_assigned(n.variable);
    if (n.local && task_bodies_ == 0) {
      error(n.variable.range,
            fmt::format("`LOCAL {}` makes `{}` a task's own variable, and stands in the body "
                        "of a `TASK`; outside one, write `LET {} = ...`",
                        n.variable.spelling, n.variable.spelling, n.variable.spelling));
    }
    expression(n.value, Want::number);
  }
  void builtin_not_assigned(const Name& variable) {
    if (variable.key == "cycle") {
      error(variable.range,
            "`cycle` is the built-in cycle number and cannot be assigned; choose another name");
    } else if (variable.key == "on" || variable.key == "off") {
      error(variable.range, fmt::format("`{}` is the built-in level {} of an input or output and cannot be "
                                        "assigned; choose another name",
                                        variable.spelling, variable.key == "on" ? "1" : "0"));
    }
  }
  void check(const PrintStatement& n) {
    for (const PrintItem& item : n.items) {
      if (const auto* e = std::get_if<Expression>(&item)) expression(*e, Want::number);
      if (const auto* number = std::get_if<FormattedNumber>(&item)) {
        expression(number->value, Want::number);
        if (number->decimals)
          whole_count(*number->decimals, "the number of decimals", false, max_print_decimals);
        if (number->width) whole_count(*number->width, "a width", false, max_print_width);
      }
      if (const auto* fault = std::get_if<FaultPrintItem>(&item); fault && handlers_ == 0) {
        error(fault->range,
              fmt::format("`FAULT {}` stands only in an `ON` handler, which has a fault to print",
                          fault->item == FaultItem::message ? "MESSAGE" : "KIND"));
      }
    }
  }
  void check(const IfStatement& n) {
    for (const IfBranch& b : n.branches) {
      expression(b.test, Want::test);
      block(b.body);
    }
    if (n.else_body) block(*n.else_body);
  }
  void check(const RepeatStatement& n) {
    whole_count(n.count, "a loop count", false, max_loop_count);
    block(n.body);
  }
  void check(const ForStatement& n) {
    builtin_not_assigned(n.variable);
    expression(n.from, Want::number);
    expression(n.to, Want::number);
    if (n.step) {
      expression(*n.step, Want::number);
      if (const auto step = constant_number(*n.step); step && *step == 0.0) {
        error(n.step->range, "`STEP 0` never reaches the end of the loop");
      }
    }
    // A constant loop that would go round more than the limit.
    const auto from = constant_number(n.from), to = constant_number(n.to);
    const auto step = n.step ? constant_number(*n.step) : std::optional<double>(1.0);
    if (from && to && step && *step != 0.0) {
      if (const double rounds = for_rounds(*from, *to, *step); !(rounds <= max_loop_count)) {
        error(span_of(n.from, n.step ? *n.step : *n.to),
              fmt::format("a `FOR` loop goes round at most {} times; this one would go round {} times (from "
                          "{} to {} in steps of {})",
                          max_loop_count, rounds_text(rounds), as_written(n.from, *from),
                          as_written(n.to, *to), n.step ? as_written(*n.step, *step) : std::string("1")));
      }
    }
    block(n.body);
  }
  void check(const WhileStatement& n) {
    expression(n.test, Want::test);
    block(n.body);
  }
  void check(const TaskStatement& n) {
    for (auto p = n.parameters.begin(); p != n.parameters.end(); ++p) {
      builtin_not_assigned(*p);
      const auto first =
          std::find_if(n.parameters.begin(), p, [&](const Name& q) { return q.key == p->key; });
      if (first != p) {
        Diagnostic d = make_error(
            p->range, fmt::format("task `{}` has two parameters named `{}`", n.name.spelling, p->spelling));
        d.notes.push_back(make_note(first->range, "the first is here"));
        diagnostics_.push_back(std::move(d));
      }
    }
    ++task_bodies_;
    block(n.body);
    --task_bodies_;
  }
  bool known_task(const std::string& key) const { return tasks_.count(key) || known_tasks_.count(key); }
  void check(const PerformStatement& n) {
    for (const Expression& a : n.arguments) expression(a, Want::number);
    n.task.binding = Binding{Binding::Kind::task, task_slots_->slot(n.task.key), 0};
    if (!known_task(n.task.key)) leave_place(n.task, true);
    performs_.push_back(&n);
  }
  // Once every TASK is known: each PERFORM gives its task as many arguments as it has parameters.
  void check_arguments() {
    for (const PerformStatement* perform : performs_) {
      const auto found = task_nodes_.find(perform->task.key);
      if (found == task_nodes_.end()) continue;
      const TaskStatement& task = *found->second;
      if (perform->arguments.size() == task.parameters.size()) continue;
      std::vector<std::string> names;
      for (const Name& p : task.parameters) names.push_back(p.spelling);
      Diagnostic d =
          make_error(perform->task.range,
                     task.parameters.empty()
                         ? fmt::format("task `{}` takes no arguments, not {}", task.name.spelling,
                                       perform->arguments.size())
                         : fmt::format("task `{}` takes {} argument{} ({}), not {}", task.name.spelling,
                                       task.parameters.size(), task.parameters.size() == 1 ? "" : "s",
                                       fmt::join(names, ", "), perform->arguments.size()));
      d.notes.push_back(make_note(task.name.range, "the task is defined here"));
      diagnostics_.push_back(std::move(d));
    }
  }
  // Once every TASK is known.
  std::optional<Diagnostic> unknown_task(const Name& task) const {
    if (known_task(task.key)) return std::nullopt;
    std::vector<std::string> names;
    for (const auto& [key, name] : tasks_) names.push_back(name->spelling);
    return make_error(task.range, fmt::format("unknown task `{}`{}", task.spelling,
                                              suggestion(task.spelling, names, budget_)));
  }
  void check(const AbortStatement&) {}
  void check(const WaitStatement& n) {
    expression(n.seconds, Want::number);
    if (const auto seconds = constant_number(n.seconds); seconds && *seconds < 0) {
      error(n.seconds.range, fmt::format("cannot wait a negative time ({} seconds)", *seconds));
    }
  }
  void check(const SimulateMeasurementNoiseStatement& n) {
    sensor(n.sensor);
    variance(n.variance);
  }
  void check(const SimulateSystemNoiseStatement& n) {
    state(n.state);
    variance(n.variance);
    if (n.mean) expression(*n.mean, Want::vector);
  }
  void check(const SimulateActuatorNoiseStatement& n) {
    actuator(n.actuator);
    variance(n.variance);
  }
  void check(const SimulateOffsetStatement& n) {
    state(n.state);
    expression(n.offset, Want::vector);
  }
  void check(const SimulateFailureStatement& n) { failing_device(n.sensor); }
  void check(const SimulateContactStatement& n) {
    if (const Sensor* s = sensor(n.sensor)) attribute(*s, n.attribute);
    state(n.state);
  }

  // language.md, *TRY*: each kind handled once, nothing after `ON ANY`; RETRY, RAISE and the
  // fault's message only in a handler (in its text, not in a task it performs).
  void check(const TryStatement& n) {
    block(n.body);
    std::map<FaultKind, const SourceRange*> handled;
    std::set<FaultKind> reported;
    const SourceRange* any = nullptr;
    bool after_any_reported = false;
    for (const FaultHandler& h : n.handlers) {
      if (any && !after_any_reported) {  // the first handler after it: the others follow from it
        after_any_reported = true;
        Diagnostic d = make_error(h.range, "this handler never runs: `ON ANY` before it handles every fault");
        d.notes.push_back(make_note(*any, "`ON ANY` is here"));
        diagnostics_.push_back(std::move(d));
      }
      for (std::size_t i = 0; i < h.kinds.size(); ++i) {
        const auto [it, first] = handled.emplace(h.kinds[i], &h.kind_ranges[i]);
        if (!first && reported.insert(h.kinds[i]).second) {  // once per kind, however often
          Diagnostic d = make_error(h.kind_ranges[i], fmt::format("`{}` is handled twice in one `TRY`",
                                                                  fault_kind_spelling(h.kinds[i])));
          d.notes.push_back(make_note(*it->second, "the first handler of it is here"));
          diagnostics_.push_back(std::move(d));
        }
        if (h.kinds[i] == FaultKind::any && !any) any = &h.kind_ranges[i];
      }
      ++handlers_;
      block(h.body);
      --handlers_;
    }
  }
  void check(const RetryStatement& n) {
    whole_count(n.limit, "a number of retries", false, max_loop_count);
    if (handlers_ == 0) error(current_->range, "`RETRY` stands only in an `ON` handler of a `TRY`");
  }
  void check(const RaiseStatement&) {
    if (handlers_ == 0) error(current_->range, "`RAISE` stands only in an `ON` handler of a `TRY`");
  }
  void check(const SafetyStatement& n) {
    expression(n.test, Want::test);
    block(n.body);
  }
  void check(const SimulateRecoveryStatement& n) { failing_device(n.sensor); }
  void check(const SearchStatement& n) { search(n); }

  // language.md, *SEARCH*: the names; constant bounds that search_bounds_problem accepts; each
  // attribute once, with a permitted range, of a sensor that sees the actuator's motion.
  void search(const SearchStatement& n) {
    const Actuator* a = actuator(n.actuator);
    state(n.state);
    expression(n.bound, Want::number);
    expression(n.step, Want::number);
    const auto bound = constant_number(n.bound);
    const auto step = constant_number(n.step);
    if (bound && !(*bound > 0.0 && std::isfinite(*bound))) {
      error(n.bound->range, *search_bounds_problem(*bound, 1.0));
    } else if (step && !(*step > 0.0 && std::isfinite(*step))) {
      error(n.step->range, *search_bounds_problem(1.0, *step));
    } else if (bound && step) {
      if (const auto problem = search_bounds_problem(*bound, *step)) error(n.step->range, *problem);
    }
    for (auto it = n.attributes.begin(); it != n.attributes.end(); ++it) {
      const Sensor* s = sensor(it->sensor);
      if (!s) continue;
      const auto index = attribute_index(*s, it->attribute.key);
      if (!index) {
        attribute(*s, it->attribute);
        continue;
      }
      if (!s->attribute(*index).range) {
        error(it->attribute.range,
              fmt::format("attribute `{}` of `{}` has no permitted range, so no reading of it says the part "
                          "is lost or found; a search needs attributes with a range (a `range` line of the "
                          "sensor's definition, definitions.md)",
                          s->attribute(*index).name, s->name()));
      } else if (a && !can_servo(*a, *s)) {
        error(it->sensor.range,
              fmt::format("sensor `{}` does not see where `{}` is (the installed task has no `{}` "
                          "relationship), so searching with it cannot find anything",
                          s->name(), a->name(),
                          s->is_static() ? "world " + s->name() : a->name() + " " + s->name()));
      }
      const auto first = std::find_if(n.attributes.begin(), it, [&it](const SearchedAttribute& before) {
        return before.attribute.key == it->attribute.key && before.sensor.key == it->sensor.key;
      });
      if (first != it) {
        Diagnostic d = make_error(it->range, fmt::format("`{} OF {}` is searched for twice in one `SEARCH`",
                                                         it->attribute.spelling, it->sensor.spelling));
        d.notes.push_back(make_note(first->range, "it is first here"));
        diagnostics_.push_back(std::move(d));
      }
    }
    if (n.until) expression(*n.until, Want::test);
  }

  // A variance vector: six numbers, none of them (when constant) negative.
  void variance(const Expression& e) {
    expression(e, Want::vector);
    const auto* v = std::get_if<VectorExpression>(&e.node);
    if (!v) return;
    for (std::size_t i = 0; i < v->components.size() && i < 6; ++i) {
      const auto value = constant_number(v->components[i]);
      if (value && *value < 0) {
        error(v->components[i].range,
              fmt::format("a variance cannot be negative: component {} is {}", component_names[i], *value));
      }
    }
  }

  // The actuator a sensor is placed in the world through: the first it can servo.
  const Actuator* carrier(const Sensor& s) {
    for (const Actuator& a : task_->actuators()) {
      if (can_servo(a, s)) return &a;
    }
    return nullptr;
  }

  // model.md §8, the check: a new (state, sensor) pair whose first gain is below 0.01 in a component
  // the sensor measures would ignore the sensor there. The frames are taken at the state's taught
  // pose, where the servo will read. Once per pair and component.
  void pair_gain(const Actuator& a, const State& st, const Sensor& s, std::size_t attribute,
                 const SourceRange& where) {
    // The gains depend on the four alone: a pair checked before has given all its warnings.
    if (!gain_checked_.emplace(&a, &st, &s, attribute).second) return;
    const auto X_world_sensor = task_->sensor_to_world(a.name(), s.name(), st.taught().transform());
    if (!X_world_sensor) return;
    const std::size_t attributes[] = {attribute};
    const Vector6 H = measurement_matrix(s, attributes, *X_world_sensor, st.taught().translation());
    const Vector6 v = initial_measurement_noise(X_world_sensor->rotation(), s.noise(),
                                                s.is_static() ? Vector6::Zero() : a.initial_noise());
    for (const int i : ignored_components(st.system_noise(), v, H)) {
      const std::string key = fmt::format("{}/{}/{}", name_key(st.name()), name_key(s.name()), i);
      if (!warned_pairs_.insert(key).second) continue;
      const Vector6 K = initial_gain(st.system_noise(), v, H);
      diagnostics_.push_back(make_warning(
          where,
          fmt::format("the pair ({}, {}) starts with gain {:.3g} in component {} ({}), so the servo would "
                      "ignore the sensor there: the state's system noise in {} is {:.3g}; give it a "
                      "non-zero system noise",
                      st.name(), s.name(), K[i], component_names[static_cast<std::size_t>(i)],
                      correction_component_words[static_cast<std::size_t>(i)],
                      component_names[static_cast<std::size_t>(i)], st.system_noise()[i])));
    }
  }

  // docs/model.md, "Stopping by confidence": a condition whose tolerance the sensor's noise cannot
  // confirm within the iteration limit at the confidence asked (the fixed-sample rule's readings,
  // (z σ / A)²), or, for a servo that moves the actuator, that the actuator's own landing leaves
  // short of it. Once per pair and attribute.
  void promise(const Actuator& a, const State& st, const Sensor& s, std::size_t attribute,
               const SourceRange& where, bool moves) {
    if (!promise_checked_.emplace(&a, &st, &s, attribute * 2 + (moves ? 1 : 0)).second) return;
    const auto X_world_sensor = task_->sensor_to_world(a.name(), s.name(), st.taught().transform());
    if (!X_world_sensor) return;
    const ConditionPromise p =
        condition_promise(s, attribute, a, *X_world_sensor, st.taught().translation(), st.tolerance());
    if (!(p.tolerance > 0.0) || std::isinf(p.tolerance)) return;
    const double confidence = default_confidence;
    const double readings = fixed_sample_readings(p.reading_variance, p.tolerance, confidence);
    const int limit = iteration_limit_;
    const std::string pair = fmt::format("({}, {})", st.name(), s.name());
    const std::string attribute_name = s.attribute(attribute).name;
    if (readings > limit + 1) {
      diagnostics_.push_back(make_warning(
          where, fmt::format("the pair {} cannot confirm `{}` within {}'s tolerance {:.3g} with {:g} % "
                             "confidence in the {} readings the iteration limit allows: one reading's "
                             "noise is {:.3g} (standard deviation), so it would take about {:.0f} "
                             "(the servo will stop at the limit with a confidence alarm)",
                             pair, attribute_name, st.name(), p.tolerance, 100 * confidence, limit + 1,
                             std::sqrt(p.reading_variance), std::ceil(readings))));
    }
    const double landed = within_probability(0.0, std::sqrt(p.landing_variance), p.tolerance);
    if (moves && landed < confidence) {
      diagnostics_.push_back(make_warning(
          where, fmt::format("the pair {} cannot hold `{}` within {}'s tolerance {:.3g} with {:g} % "
                             "confidence: actuator `{}` lands with a standard deviation of {:.3g} along it "
                             "(its repeatability and resolution), so at best {:.0f} % of its moves end "
                             "within; the servo confirms by reading and moves again where it must, and "
                             "may stop at the limit with a confidence alarm",
                             pair, attribute_name, st.name(), p.tolerance, 100 * confidence, a.name(),
                             std::sqrt(p.landing_variance), std::floor(100 * landed))));
    }
  }

  static constexpr std::string_view correction_component_words[] = {
      "along x", "along y", "along z", "the turn about x", "the turn about y", "the turn about z"};

  const InstalledTask* task_;
  const StateTable* states_;
  const Statement* current_ = nullptr;                                // the statement being checked
  std::unordered_map<std::string, const TaskStatement*> task_nodes_;  // the first of each name
  int task_bodies_ = 0;  // inside a TASK's body (a LOCAL may stand there only)
  std::vector<const PerformStatement*> performs_;
  int handlers_ = 0;  // ON handlers around it, in the text
  std::vector<Diagnostic>& diagnostics_;
  std::set<std::string> variables_;
  std::unordered_map<std::string, const Name*> tasks_;
  std::set<std::string> known_tasks_;
  const SourceMap* sources_;
  std::vector<const Name*>* unknown_states_;
  std::set<std::string> warned_pairs_;
  // The states the program's TEACH or DEFINE creates, by key: the name as spelled, the slot.
  struct Taught {
    std::string spelling;
    std::size_t slot;
  };
  std::map<std::string, Taught> taught_;
  std::set<std::string> warned_taught_;  // of those, the ones warned about
  std::vector<Pending> pending_;
  std::map<std::string, UnknownUses> unknown_uses_;  // "state/start" and so on
  mutable SuggestionBudget budget_;                  // for every did-you-mean of the walk
  std::vector<Diagnostic> twice_defined_tasks_;
  std::map<std::pair<const Actuator*, const Sensor*>, bool> can_servo_;
  std::map<const Sensor*, std::map<std::string, std::optional<std::size_t>, std::less<>>> attribute_indices_;
  std::set<std::tuple<const Actuator*, const State*, const Sensor*, std::size_t>> gain_checked_;
  std::set<std::tuple<const Actuator*, const State*, const Sensor*, std::size_t>> promise_checked_;
  int iteration_limit_ = 100;  // slp check knows only the default
  NameSlots own_variable_slots_, own_task_slots_;
  NameSlots* variable_slots_;
  NameSlots* task_slots_;
  std::vector<std::string>* reserved_states_;
  std::vector<std::string> new_reserved_;  // see CheckContext::reserved_states
};

}  // namespace

std::uint32_t NameSlots::slot(const std::string& key) {
  ++lookups_;
  const auto [it, added] = slots_.try_emplace(key, static_cast<std::uint32_t>(keys_.size()));
  if (added) keys_.push_back(key);
  return it->second;
}

void check_names(const Program& program, const CellDefinitions& cell, std::vector<Diagnostic>& diagnostics,
                 const CheckContext& context) {
  Checker(cell, diagnostics, context).run(program);
}

}  // namespace slp
