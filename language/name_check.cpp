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

#include "language/cell_checks.hpp"
#include "language/expression_eval.hpp"
#include "language/name_resolver.hpp"
#include "runtime/confidence.hpp"
#include "runtime/search_pattern.hpp"
#include "runtime/vector6.hpp"

namespace slp {

namespace {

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
  Checker(const CellDefinitions& cell, std::vector<Diagnostic>& diagnostics, CheckContext& context)
      : names_(cell, diagnostics, context),
        cell_(names_.task(), diagnostics, names_),
        task_(names_.task()),
        states_(names_.states()),
        diagnostics_(diagnostics),
        sources_(context.sources) {}

  // One walk over the program. A name may be used before the statement that defines it (a LET
  // further down, a TASK at the end), so a use not yet defined leaves a place in the diagnostics,
  // filled or dropped once the walk has seen every definition: the diagnostics come out in the
  // order of a walk that had collected the definitions first.
  CheckResult run(const Program& program) {
    const std::size_t first = diagnostics_.size();
    names_.start(program);
    names_.assume_assigned(program.unparsed_assignments);
    block(program.statements);
    names_.finish(first);
    check_arguments();
    CheckResult result;
    result.bindings = names_.take_bindings();
    result.bound_names = names_.take_bound_names();
    result.variable_slots = names_.take_variable_slots();
    result.task_slots = names_.take_task_slots();
    result.reserved_states = names_.take_reserved_states();
    result.unknown_states = names_.take_unknown_states();
    return result;
  }

 private:
  void error(const SourceRange& range, std::string message) {
    diagnostics_.push_back(make_error(range, std::move(message)));
  }

  // --- Digital I/O (language.md, *Digital I/O*) ----------------------------------------------------

  // SIMULATE INPUT's AFTER: a number, not negative when constant.
  void delay(const Expression& e) {
    expression(e, Want::number);
    if (const auto value = constant_number(e); value && *value < 0) {
      error(e.range, fmt::format("the delay cannot be negative ({} seconds)", as_written(e, *value)));
    }
  }

  void check(const SensorSwitchStatement& n) {
    const Sensor* s = names_.sensor(n.sensor);
    if (!s) return;
    if (n.on) {
      off_.erase(n.sensor.key);
    } else {
      off_.insert_or_assign(n.sensor.key, current_->range);
    }
  }
  void check(const SetOutputStatement& n) {
    names_.io_channel(n.channel, n.device, IoDirection::output, "SET");
  }
  void check(const WaitForInputStatement& n) {
    names_.io_channel(n.channel, n.device, IoDirection::input, "WAIT FOR");
    expression(n.limit, Want::number);
    if (const auto value = constant_number(n.limit);
        value && (*value < 0 || *value > io_wait_limit_seconds)) {
      error(n.limit.range, fmt::format("the time limit of `WAIT FOR` is 0 to {} seconds, not {}",
                                       io_wait_limit_seconds, as_written(n.limit, *value)));
    }
  }
  void check(const SimulateInputStatement& n) {
    names_.io_channel(n.channel, n.device, IoDirection::input, "SIMULATE INPUT");
    if (n.after) delay(*n.after);
  }

  // --- Expressions ---------------------------------------------------------------------------------

  enum class Want { number, test, vector };

  void expression(const Expression& e, Want want) {
    const bool test = is_test(e);
    const bool vector = std::holds_alternative<VectorExpression>(e.node);
    const auto* read = std::get_if<OfExpression>(&e.node);
    if (want == Want::test && !test && read && task_ &&
        task_->io_channels().find(read->object->key, read->attribute->key)) {
      error(e.range,
            fmt::format("expected a test: `{0} OF {1}` reads 1 (ON) or 0 (OFF), so compare it: `{0} OF {1} = "
                        "ON`",
                        read->attribute->spelling, read->object->spelling));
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
            names_.variable(node.name);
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
              error(node.name->range,
                    fmt::format("`{}` takes {} argument{}, not {}", node.name->spelling,
                                variadic ? "at least 2" : "1", variadic ? "s" : "", node.arguments.size()));
            }
            for (const Expression& a : node.arguments) expression(a, Want::number);
          } else if constexpr (std::is_same_v<Node, OfExpression>) {
            names_.of(node);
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

  // `WITH c % CONFIDENCE`: a number more than 0 and less than 100 (an error where it is a constant
  // outside); the fraction the promise lint asks for (the default where it is not a constant).
  double statement_confidence(const Expression* e) {
    if (!e) return default_confidence;
    expression(*e, Want::number);
    const auto value = constant_number(*e);
    if (!value) return default_confidence;
    if (!askable_confidence_percent(*value)) {
      error(e->range, fmt::format("a confidence is a percentage more than 0 and less than 100, not {}",
                                  as_written(*e, *value)));
      return default_confidence;
    }
    return *value / 100.0;
  }

  void conditions(const Actuator* a, const State* target, const std::vector<Condition>& conditions,
                  double confidence) {
    prefetch(conditions.data(), conditions.size());
    // Several conditions may fuse (docs/model.md, "Several sensors on one state"): the promise
    // lint sees the statement's others.
    statement_conditions_.clear();
    if (conditions.size() > 1) {
      for (const Condition& c : conditions) {
        const Sensor* s = names_.sensor(c.sensor);
        const auto index = s ? names_.attribute_index(*s, c.attribute.key) : std::nullopt;
        if (index) statement_conditions_.push_back({s, *index});
      }
    }
    for (auto c = conditions.begin(); c != conditions.end(); ++c) {
      expression(c->value, Want::number);
      const Sensor* s = names_.sensor(c->sensor);
      if (const auto off = off_.find(c->sensor.key); s && off != off_.end()) {
        Diagnostic d = make_warning(
            c->sensor.range,
            fmt::format(
                "sensor `{}` is switched off here: the servo goes on without it where another "
                "sensor of the statement measures its direction, and is a DEVICE fault where none does",
                s->name()));
        d.notes.push_back(make_note(off->second, "it is switched off here"));
        diagnostics_.push_back(std::move(d));
      }
      if (s) {
        names_.attribute(*s, c->attribute);
        if (a && cell_.can_servo(*a, *s)) {
          if (const auto index = names_.attribute_index(*s, c->attribute.key); index && target) {
            cell_.masked_away(*a, *target, *s, *index, c->range);
            cell_.pair_gain(*a, *target, *s, *index, c->sensor.range);
            cell_.promise(*a, *target, *s, *index, c->sensor.range, true, confidence, statement_conditions_);
            cell_.shared_direction(*a, *target, *s, *index, c->sensor.range, &conditions);
          }
        } else if (a) {
          cell_.servo_pair(*a, *s, c->sensor);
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

  void statement(const Statement& s) {
    names_.define(s);
    const Statement* outer = current_;
    current_ = &s;
    std::visit([&](const auto& node) { check(node); }, s.node);
    current_ = outer;
  }

  void check(const UseStatement&) {}
  void check(const TeachStatement& n) {
    names_.teach(n.state);
    expression(n.coordinates, Want::vector);
  }
  void check(const DefineStatement& n) {
    names_.teach(n.state);
    names_.actuator(n.actuator);
  }
  void check(const MoveStatement& n) {
    const Actuator* a = names_.actuator(n.actuator);
    const State* target = n.target ? names_.state(*n.target) : nullptr;
    if (n.indexed_by) names_.state(*n.indexed_by);
    if (n.steps) whole_count(*n.steps, "the number of steps", true, max_straight_steps);
    if (n.by) expression(*n.by, Want::vector);
    if (n.until) expression(*n.until, Want::test);
    conditions(a, target, n.conditions, statement_confidence(n.confidence.get()));
    if (n.target && !target && names_.taught(n.target->key) && !n.conditions.empty() &&
        warned_taught_.insert(n.target->key).second) {
      diagnostics_.push_back(make_warning(
          n.target->range,
          fmt::format("state `{}` is taught by the program and is not in the state file, so it has no "
                      "system noise and no tolerance: a servo there starts with gain 0 and would ignore "
                      "the sensor; give it an entry in the state file",
                      n.target->spelling)));
    }
  }
  void check(const EndIndexingStatement& n) { names_.state(n.state); }
  void check(const FeedForwardStatement& n) {
    // language.md, *FEED-FORWARD*: the attributes are of one sensor (one reading, one cycle of
    // one pair), each once.
    const FeedForwardComponent& first = n.components.front();
    const Sensor* s = names_.sensor(first.sensor);
    for (auto c = n.components.begin(); c != n.components.end(); ++c) {
      if (c == n.components.begin() || c->sensor.key == first.sensor.key) {
        if (s) names_.attribute(*s, c->attribute);
      } else if (s && task_->find_sensor(c->sensor.key)) {
        Diagnostic d = make_error(
            c->sensor.range,
            fmt::format("a `FEED-FORWARD` reads one sensor: `{}` is not `{}`, the sensor of its first "
                        "attribute; write one `FEED-FORWARD` for each sensor",
                        c->sensor.spelling, first.sensor.spelling));
        d.notes.push_back(make_note(first.sensor.range, "the first attribute's sensor is here"));
        diagnostics_.push_back(std::move(d));
      } else if (const Sensor* other = names_.sensor(c->sensor)) {
        names_.attribute(*other, c->attribute);  // the first sensor is unknown: this one may be meant
      }
      if (c == n.components.begin() && s && !s->is_static() && !cell_.carrier(*s)) {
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
    if (s) cell_.independent_attributes(*s, n.components);
    const double confidence = statement_confidence(n.confidence.get());
    const State* st = names_.state(n.state);
    if (!s || !st || !cell_.carrier(*s)) return;
    for (const FeedForwardComponent& c : n.components) {
      if (c.sensor.key != first.sensor.key) continue;
      if (const auto index = names_.attribute_index(*s, c.attribute.key)) {
        cell_.pair_gain(*cell_.carrier(*s), *st, *s, *index, c.sensor.range);
        cell_.promise(*cell_.carrier(*s), *st, *s, *index, c.sensor.range, false, confidence);
      }
    }
  }
  void check(const ShiftStatement& n) {
    names_.state(n.state);
    expression(n.by, Want::vector);
  }
  void check(const IndexStatement& n) {
    names_.state(n.state);
    names_.state(n.index);
  }
  void check(const SetSpeedStatement& n) {
    names_.actuator(n.actuator);
    percent(n.value, "a speed");
  }
  void check(const SetAccelerationStatement& n) {
    names_.actuator(n.actuator);
    percent(n.value, "an acceleration");
  }
  void check(const InitializeStatement& n) { names_.actuator(n.actuator); }
  void check(const HaltStatement& n) { names_.actuator(n.actuator); }
  void check(const EmergencyStopStatement& n) { names_.actuator(n.actuator); }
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
    const SwitchedOff before = off_;
    std::optional<SwitchedOff> after;
    const auto branch = [&](const Block& body) {
      off_ = before;
      block(body);
      after = after ? both(*after, off_) : off_;
    };
    for (const IfBranch& b : n.branches) {
      expression(b.test, Want::test);
      branch(b.body);
    }
    if (n.else_body) {
      branch(*n.else_body);
    } else {
      after = both(*after, before);
    }
    off_ = *after;
  }
  // A loop's body may run no time: what is surely off after it was off before and after its body.
  void loop_body(const Block& body) {
    const SwitchedOff before = off_;
    block(body);
    off_ = both(before, off_);
  }
  void check(const RepeatStatement& n) {
    whole_count(n.count, "a loop count", false, max_loop_count);
    loop_body(n.body);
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
    loop_body(n.body);
  }
  void check(const WhileStatement& n) {
    expression(n.test, Want::test);
    loop_body(n.body);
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
    const SwitchedOff outside = std::exchange(off_, {});  // performed from anywhere
    block(n.body);
    off_ = outside;
    --task_bodies_;
  }
  void check(const PerformStatement& n) {
    off_.clear();  // the task may switch any sensor on
    for (const Expression& a : n.arguments) expression(a, Want::number);
    names_.perform(n.task);
    performs_.push_back(&n);
  }
  // Once every TASK is known: each PERFORM gives its task as many arguments as it has parameters.
  void check_arguments() {
    for (const PerformStatement* perform : performs_) {
      const TaskStatement* const found = names_.task_node(perform->task.key);
      if (!found) continue;
      const TaskStatement& task = *found;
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
  void check(const AbortStatement&) {}
  void check(const WaitStatement& n) {
    expression(n.seconds, Want::number);
    if (const auto seconds = constant_number(n.seconds); seconds && *seconds < 0) {
      error(n.seconds.range, fmt::format("cannot wait a negative time ({} seconds)", *seconds));
    }
  }
  // docs/definitions.md, "Compound sensors": the simulated cell simulates a compound's parts.
  void not_compound(const Sensor* s, const Name& name) {
    if (s && s->is_compound()) {
      error(name.range,
            fmt::format("`{}` is a compound sensor, read from its parts: simulate its parts", name.spelling));
    }
  }
  void check(const SimulateMeasurementNoiseStatement& n) {
    not_compound(names_.sensor(n.sensor), n.sensor);
    variance(n.variance);
  }
  void check(const SimulateSystemNoiseStatement& n) {
    names_.state(n.state);
    variance(n.variance);
    if (n.mean) expression(*n.mean, Want::vector);
  }
  void check(const SimulateActuatorNoiseStatement& n) {
    names_.actuator(n.actuator);
    variance(n.variance);
  }
  void check(const SimulateOffsetStatement& n) {
    names_.state(n.state);
    expression(n.offset, Want::vector);
  }
  void check(const SimulateFailureStatement& n) {
    names_.failing_device(n.sensor);
    if (task_) not_compound(task_->find_sensor(n.sensor.key), n.sensor);
  }
  void check(const SimulateContactStatement& n) {
    const Sensor* s = names_.sensor(n.sensor);
    not_compound(s, n.sensor);
    if (s) names_.attribute(*s, n.attribute);
    names_.state(n.state);
  }

  // language.md, *TRY*: each kind handled once, nothing after `ON ANY`; RETRY, RAISE and the
  // fault's message only in a handler (in its text, not in a task it performs).
  void check(const TryStatement& n) {
    const SwitchedOff before = off_;
    block(n.body);
    // A handler starts wherever the body faulted; after the TRY, the body or a handler ended.
    const SwitchedOff in_handler = both(before, off_);
    SwitchedOff after = off_;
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
      off_ = in_handler;
      block(h.body);
      after = both(after, off_);
      --handlers_;
    }
    off_ = after;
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
  void check(const SimulateRecoveryStatement& n) {
    names_.failing_device(n.sensor);
    if (task_) not_compound(task_->find_sensor(n.sensor.key), n.sensor);
  }
  void check(const SearchStatement& n) { search(n); }

  // language.md, *SEARCH*: the names; constant bounds that search_bounds_problem accepts; each
  // attribute once, with a permitted range, of a sensor that sees the actuator's motion.
  void search(const SearchStatement& n) {
    const Actuator* a = names_.actuator(n.actuator);
    names_.state(n.state);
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
      const Sensor* s = names_.sensor(it->sensor);
      if (!s) continue;
      const auto index = names_.attribute_index(*s, it->attribute.key);
      if (!index) {
        names_.attribute(*s, it->attribute);
        continue;
      }
      if (!s->attribute(*index).range) {
        error(it->attribute.range,
              fmt::format("attribute `{}` of `{}` has no permitted range, so no reading of it says the part "
                          "is lost or found; a search needs attributes with a range (a `range` line of the "
                          "sensor's definition, definitions.md)",
                          s->attribute(*index).name, s->name()));
      } else if (a && !cell_.can_servo(*a, *s)) {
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

  NameResolver names_;
  CellChecks cell_;
  const InstalledTask* task_;
  const StateTable* states_;
  std::vector<Diagnostic>& diagnostics_;
  const SourceMap* sources_;
  const Statement* current_ = nullptr;  // the statement being checked
  int task_bodies_ = 0;                 // inside a TASK's body (a LOCAL may stand there only)
  std::vector<const PerformStatement*> performs_;
  int handlers_ = 0;                                                  // ON handlers around it, in the text
  std::set<std::string> warned_taught_;                               // the taught states warned about
  std::vector<CellChecks::StatementCondition> statement_conditions_;  // of the ACHIEVING being checked
  // language.md, *Switching a sensor off and on*: the sensors (keys) surely switched off where the
  // walk stands, each with the statement that switched it off (branches and loops: those off on
  // every way there; a PERFORM or a TASK's body: none known).
  using SwitchedOff = std::map<std::string, SourceRange>;
  SwitchedOff off_;
  static SwitchedOff both(const SwitchedOff& a, const SwitchedOff& b) {
    SwitchedOff out;
    for (const auto& [key, where] : a) {
      if (b.count(key)) out.emplace(key, where);
    }
    return out;
  }
};

}  // namespace

CheckResult check_names(const Program& program, const CellDefinitions& cell,
                        std::vector<Diagnostic>& diagnostics, CheckContext context) {
  return Checker(cell, diagnostics, context).run(program);
}

}  // namespace slp
