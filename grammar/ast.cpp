#include "grammar/ast.hpp"

#include <array>
#include <utility>

#include <fmt/format.h>

namespace slp {

namespace {

constexpr std::array<std::pair<Function, std::string_view>, 6> function_names = {{
    {Function::abs, "abs"},
    {Function::sqrt, "sqrt"},
    {Function::min, "min"},
    {Function::max, "max"},
    {Function::floor, "floor"},
    {Function::round, "round"},
}};

template <class... Ts>
struct overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
overloaded(Ts...) -> overloaded<Ts...>;

void dump_to(const Expression& expression, std::string& out);
void dump_to(const Statement& statement, std::string& out);

constexpr std::array<std::pair<FaultKind, std::string_view>, 9> fault_kinds = {{
    {FaultKind::servo, "SERVO"},
    {FaultKind::reading, "READING"},
    {FaultKind::conflict, "CONFLICT"},
    {FaultKind::device, "DEVICE"},
    {FaultKind::guard, "GUARD"},
    {FaultKind::safety, "SAFETY"},
    {FaultKind::search, "SEARCH"},
    {FaultKind::timeout, "TIMEOUT"},
    {FaultKind::any, "ANY"},
}};

std::string_view fault_kind_key(FaultKind kind) {
  static constexpr std::array<std::string_view, 9> keys = {"servo",  "reading", "conflict", "device", "guard",
                                                           "safety", "search",  "timeout",  "any"};
  return keys[static_cast<std::size_t>(kind)];
}

void dump_quoted(std::string_view text, std::string& out) {
  out += '"';
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  out += '"';
}

void dump_block(const Block& block, std::string& out) {
  out += '(';
  for (std::size_t i = 0; i < block.size(); ++i) {
    if (i > 0) out += ' ';
    dump_to(block[i], out);
  }
  out += ')';
}

void dump_to(const Expression& expression, std::string& out) {
  std::visit(
      overloaded{
          [&](const NumberLiteral& n) { out += fmt::format("{}", n.value); },
          [&](const VariableExpression& v) { out += v.name.key; },
          [&](const UnaryExpression& u) {
            out += u.op == UnaryOperator::negate ? "(neg " : u.op == UnaryOperator::plus ? "(pos " : "(not ";
            dump_to(*u.operand, out);
            out += ')';
          },
          [&](const BinaryExpression& b) {
            out += '(';
            out += b.op == BinaryOperator::logical_and  ? "and"
                   : b.op == BinaryOperator::logical_or ? "or"
                                                        : operator_spelling(b.op);
            out += ' ';
            dump_to(*b.left, out);
            out += ' ';
            dump_to(*b.right, out);
            out += ')';
          },
          [&](const CallExpression& c) {
            out += '(';
            out += function_name(c.function);
            for (const Expression& argument : c.arguments) {
              out += ' ';
              dump_to(argument, out);
            }
            out += ')';
          },
          [&](const OfExpression& o) { out += fmt::format("(of {} {})", o.attribute->key, o.object->key); },
          [&](const VectorExpression& v) {
            out += "(vector";
            for (const Expression& component : v.components) {
              out += ' ';
              dump_to(component, out);
            }
            out += ')';
          },
      },
      expression.node);
}

// `(head a b ...)` for the simple statements: names as keys, expressions dumped.
struct Writer {
  std::string& out;
  void open(std::string_view head) {
    out += '(';
    out += head;
  }
  void name(const Name& n) {
    out += ' ';
    out += n.key;
  }
  void expression(const Expression& e) {
    out += ' ';
    dump_to(e, out);
  }
  void word(std::string_view w) {
    out += ' ';
    out += w;
  }
  void block(const Block& b) {
    out += ' ';
    dump_block(b, out);
  }
  void close() { out += ')'; }
};

// One statement as `(head ...)`: a step for each kind of statement.
struct StatementWriter : Writer {
  void operator()(const UseStatement& s) {
    open("use");
    word(s.kind == UseKind::task ? "task" : s.kind == UseKind::states ? "states" : "positions");
    out += ' ';
    dump_quoted(s.path.value, out);
  }
  void operator()(const TeachStatement& s) {
    open("teach");
    name(s.state);
    expression(s.coordinates);
  }
  void operator()(const DefineStatement& s) {
    open("define");
    name(s.state);
    name(s.actuator);
  }
  void operator()(const MoveStatement& s) {
    open("move");
    name(s.actuator);
    if (s.straight) word(":straight");
    if (s.target) {
      word(":to");
      name(*s.target);
    }
    if (s.steps) {
      word(":steps");
      expression(*s.steps);
    }
    if (s.indexed_by) {
      word(":indexed-by");
      name(*s.indexed_by);
    }
    if (s.by) {
      word(":by");
      expression(*s.by);
    }
    if (s.until) {
      word(":until");
      expression(*s.until);
    }
    if (!s.conditions.empty()) {
      word(":achieving");
      for (const Condition& c : s.conditions) {
        out += " (in";
        expression(c.value);
        name(c.attribute);
        name(c.sensor);
        out += ')';
      }
    }
    if (s.confidence) {
      word(":confidence");
      expression(*s.confidence);
    }
  }
  void operator()(const EndIndexingStatement& s) {
    open("end-indexing");
    name(s.state);
  }
  void operator()(const FeedForwardStatement& s) {
    open("feed-forward");
    for (const FeedForwardComponent& c : s.components) {
      name(c.attribute);
      name(c.sensor);
      expression(c.setpoint);
    }
    name(s.state);
    if (s.confidence) {
      word(":confidence");
      expression(*s.confidence);
    }
  }
  void operator()(const ShiftStatement& s) {
    open("shift");
    name(s.state);
    expression(s.by);
  }
  void operator()(const IndexStatement& s) {
    open("index");
    name(s.state);
    name(s.index);
  }
  void operator()(const SetSpeedStatement& s) {
    open("set-speed");
    name(s.actuator);
    expression(s.value);
  }
  void operator()(const SetAccelerationStatement& s) {
    open("set-acceleration");
    name(s.actuator);
    expression(s.value);
  }
  void operator()(const InitializeStatement& s) {
    open("initialize");
    name(s.actuator);
  }
  void operator()(const HaltStatement& s) {
    open("halt");
    name(s.actuator);
  }
  void operator()(const EmergencyStopStatement& s) {
    open("emergency-stop");
    name(s.actuator);
  }
  void operator()(const LetStatement& s) {
    open(s.local ? "local" : "let");
    name(s.variable);
    expression(s.value);
  }
  void operator()(const PrintStatement& s) {
    open("print");
    for (const PrintItem& item : s.items) {
      if (const auto* text = std::get_if<StringLiteral>(&item)) {
        out += ' ';
        dump_quoted(text->value, out);
      } else if (const auto* fault = std::get_if<FaultPrintItem>(&item)) {
        word(fault->item == FaultItem::message ? "fault-message" : "fault-kind");
      } else if (const auto* number = std::get_if<FormattedNumber>(&item)) {
        word("(format");
        expression(*number->value);
        if (number->decimals) {
          word(":decimals");
          expression(*number->decimals);
        }
        if (number->width) {
          word(":width");
          expression(*number->width);
        }
        out += ')';
      } else {
        expression(std::get<Expression>(item));
      }
    }
  }
  void operator()(const IfStatement& s) {
    open("if");
    for (std::size_t i = 0; i < s.branches.size(); ++i) {
      if (i > 0) word(":elseif");
      expression(s.branches[i].test);
      block(s.branches[i].body);
    }
    if (s.else_body) {
      word(":else");
      block(*s.else_body);
    }
  }
  void operator()(const RepeatStatement& s) {
    open("repeat");
    expression(s.count);
    block(s.body);
  }
  void operator()(const ForStatement& s) {
    open("for");
    name(s.variable);
    expression(s.from);
    expression(s.to);
    if (s.step) {
      word(":step");
      expression(*s.step);
    }
    block(s.body);
  }
  void operator()(const WhileStatement& s) {
    open("while");
    expression(s.test);
    block(s.body);
  }
  void operator()(const TaskStatement& s) {
    open("task");
    name(s.name);
    if (!s.parameters.empty()) {
      word(":parameters");
      for (const Name& p : s.parameters) name(p);
    }
    block(s.body);
  }
  void operator()(const PerformStatement& s) {
    open("perform");
    name(s.task);
    for (const Expression& a : s.arguments) expression(a);
  }
  void operator()(const AbortStatement& s) {
    open("abort");
    out += ' ';
    dump_quoted(s.message.value, out);
  }
  void operator()(const WaitStatement& s) {
    open("wait");
    expression(s.seconds);
  }
  void operator()(const SimulateMeasurementNoiseStatement& s) {
    open("simulate-measurement-noise");
    name(s.sensor);
    expression(s.variance);
  }
  void operator()(const SimulateSystemNoiseStatement& s) {
    open("simulate-system-noise");
    name(s.state);
    expression(s.variance);
    if (s.mean) {
      word(":mean");
      expression(*s.mean);
    }
  }
  void operator()(const SimulateActuatorNoiseStatement& s) {
    open("simulate-actuator-noise");
    name(s.actuator);
    expression(s.variance);
  }
  void operator()(const SimulateOffsetStatement& s) {
    open("simulate-offset");
    name(s.state);
    expression(s.offset);
  }
  void operator()(const SimulateFailureStatement& s) {
    open("simulate-failure");
    name(s.sensor);
  }
  void operator()(const SimulateRecoveryStatement& s) {
    open("simulate-recovery");
    name(s.sensor);
  }
  void operator()(const SimulateContactStatement& s) {
    open("simulate-contact");
    name(s.attribute);
    name(s.sensor);
    name(s.state);
  }
  void operator()(const SetOutputStatement& s) {
    open("set-output");
    name(s.channel);
    name(s.device);
    word(s.on ? "on" : "off");
  }
  void operator()(const SensorSwitchStatement& s) {
    open("sensor-switch");
    name(s.sensor);
    word(s.on ? "on" : "off");
  }
  void operator()(const WaitForInputStatement& s) {
    open("wait-for");
    name(s.channel);
    name(s.device);
    word(s.on ? "on" : "off");
    expression(s.limit);
  }
  void operator()(const SimulateInputStatement& s) {
    open("simulate-input");
    name(s.channel);
    name(s.device);
    word(s.on ? "on" : "off");
    if (s.after) {
      word(":after");
      expression(*s.after);
    }
  }
  void operator()(const TryStatement& s) {
    open("try");
    block(s.body);
    for (const FaultHandler& h : s.handlers) {
      word(":on");
      for (const FaultKind kind : h.kinds) word(fault_kind_key(kind));
      block(h.body);
    }
  }
  void operator()(const RetryStatement& s) {
    open("retry");
    expression(s.limit);
  }
  void operator()(const RaiseStatement&) { open("raise"); }
  void operator()(const SafetyStatement& s) {
    open("safety");
    expression(s.test);
    block(s.body);
  }
  void operator()(const SearchStatement& s) {
    open("search");
    name(s.actuator);
    word(":around");
    name(s.state);
    word(s.pattern == SearchPatternName::raster ? ":raster" : ":spiral");
    if (s.remembering) word(":remembering");
    expression(s.bound);
    expression(s.step);
    word(":for");
    for (const SearchedAttribute& a : s.attributes) {
      name(a.attribute);
      name(a.sensor);
    }
    if (s.until) {
      word(":until");
      expression(*s.until);
    }
  }
};

void dump_to(const Statement& statement, std::string& out) {
  StatementWriter w{{out}};
  std::visit(w, statement.node);
  w.close();
}

}  // namespace

std::string_view function_name(Function function) {
  for (const auto& [f, name] : function_names) {
    if (f == function) return name;
  }
  return "abs";
}

std::optional<Function> function_from_key(std::string_view key) {
  for (const auto& [f, name] : function_names) {
    if (name == key) return f;
  }
  return std::nullopt;
}

std::string_view operator_spelling(BinaryOperator op) {
  switch (op) {
    case BinaryOperator::add:
      return "+";
    case BinaryOperator::subtract:
      return "-";
    case BinaryOperator::multiply:
      return "*";
    case BinaryOperator::divide:
      return "/";
    case BinaryOperator::equal:
      return "=";
    case BinaryOperator::not_equal:
      return "<>";
    case BinaryOperator::less:
      return "<";
    case BinaryOperator::less_equal:
      return "<=";
    case BinaryOperator::greater:
      return ">";
    case BinaryOperator::greater_equal:
      return ">=";
    case BinaryOperator::logical_and:
      return "AND";
    case BinaryOperator::logical_or:
      return "OR";
  }
  return "?";
}

int depth(const Expression& e) {
  return std::visit(
      [](const auto& node) {
        if constexpr (requires { node.depth; }) {
          return node.depth;
        } else {
          return 0;
        }
      },
      e.node);
}

std::string dump(const Expression& expression) {
  std::string out;
  dump_to(expression, out);
  return out;
}

std::string dump(const Statement& statement) {
  std::string out;
  dump_to(statement, out);
  return out;
}

std::string dump(const Block& block) {
  std::string out;
  for (std::size_t i = 0; i < block.size(); ++i) {
    if (i > 0) out += '\n';
    dump_to(block[i], out);
  }
  return out;
}

std::string_view fault_kind_spelling(FaultKind kind) {
  for (const auto& [k, spelling] : fault_kinds) {
    if (k == kind) return spelling;
  }
  return {};
}

}  // namespace slp
