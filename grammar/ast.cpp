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
          [&](const OfExpression& o) { out += fmt::format("(of {} {})", o.attribute.key, o.object.key); },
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

void dump_to(const Statement& statement, std::string& out) {
  Writer w{out};
  std::visit(
      overloaded{
          [&](const UseStatement& s) {
            w.open("use");
            w.word(s.kind == UseKind::task ? "task" : s.kind == UseKind::states ? "states" : "positions");
            out += ' ';
            dump_quoted(s.path.value, out);
          },
          [&](const TeachStatement& s) {
            w.open("teach");
            w.name(s.state);
            w.expression(s.coordinates);
          },
          [&](const DefineStatement& s) {
            w.open("define");
            w.name(s.state);
            w.name(s.actuator);
          },
          [&](const MoveStatement& s) {
            w.open("move");
            w.name(s.actuator);
            if (s.straight) w.word(":straight");
            if (s.target) {
              w.word(":to");
              w.name(*s.target);
            }
            if (s.steps) {
              w.word(":steps");
              w.expression(*s.steps);
            }
            if (s.indexed_by) {
              w.word(":indexed-by");
              w.name(*s.indexed_by);
            }
            if (s.by) {
              w.word(":by");
              w.expression(*s.by);
            }
            if (s.until) {
              w.word(":until");
              w.expression(*s.until);
            }
            if (!s.conditions.empty()) {
              w.word(":achieving");
              for (const Condition& c : s.conditions) {
                out += " (in";
                w.expression(c.value);
                w.name(c.attribute);
                w.name(c.sensor);
                out += ')';
              }
            }
          },
          [&](const EndIndexingStatement& s) {
            w.open("end-indexing");
            w.name(s.state);
          },
          [&](const FeedForwardStatement& s) {
            w.open("feed-forward");
            for (const FeedForwardComponent& c : s.components) {
              w.name(c.attribute);
              w.name(c.sensor);
              w.expression(c.setpoint);
            }
            w.name(s.state);
          },
          [&](const ShiftStatement& s) {
            w.open("shift");
            w.name(s.state);
            w.expression(s.by);
          },
          [&](const IndexStatement& s) {
            w.open("index");
            w.name(s.state);
            w.name(s.index);
          },
          [&](const SetSpeedStatement& s) {
            w.open("set-speed");
            w.name(s.actuator);
            w.expression(s.value);
          },
          [&](const SetAccelerationStatement& s) {
            w.open("set-acceleration");
            w.name(s.actuator);
            w.expression(s.value);
          },
          [&](const InitializeStatement& s) {
            w.open("initialize");
            w.name(s.actuator);
          },
          [&](const HaltStatement& s) {
            w.open("halt");
            w.name(s.actuator);
          },
          [&](const EmergencyStopStatement& s) {
            w.open("emergency-stop");
            w.name(s.actuator);
          },
          [&](const LetStatement& s) {
            w.open(s.local ? "local" : "let");
            w.name(s.variable);
            w.expression(s.value);
          },
          [&](const PrintStatement& s) {
            w.open("print");
            for (const PrintItem& item : s.items) {
              if (const auto* text = std::get_if<StringLiteral>(&item)) {
                out += ' ';
                dump_quoted(text->value, out);
              } else if (const auto* fault = std::get_if<FaultPrintItem>(&item)) {
                w.word(fault->item == FaultItem::message ? "fault-message" : "fault-kind");
              } else if (const auto* number = std::get_if<FormattedNumber>(&item)) {
                w.word("(format");
                w.expression(*number->value);
                if (number->decimals) {
                  w.word(":decimals");
                  w.expression(*number->decimals);
                }
                if (number->width) {
                  w.word(":width");
                  w.expression(*number->width);
                }
                out += ')';
              } else {
                w.expression(std::get<Expression>(item));
              }
            }
          },
          [&](const IfStatement& s) {
            w.open("if");
            for (std::size_t i = 0; i < s.branches.size(); ++i) {
              if (i > 0) w.word(":elseif");
              w.expression(s.branches[i].test);
              w.block(s.branches[i].body);
            }
            if (s.else_body) {
              w.word(":else");
              w.block(*s.else_body);
            }
          },
          [&](const RepeatStatement& s) {
            w.open("repeat");
            w.expression(s.count);
            w.block(s.body);
          },
          [&](const ForStatement& s) {
            w.open("for");
            w.name(s.variable);
            w.expression(s.from);
            w.expression(s.to);
            if (s.step) {
              w.word(":step");
              w.expression(*s.step);
            }
            w.block(s.body);
          },
          [&](const WhileStatement& s) {
            w.open("while");
            w.expression(s.test);
            w.block(s.body);
          },
          [&](const TaskStatement& s) {
            w.open("task");
            w.name(s.name);
            if (!s.parameters.empty()) {
              w.word(":parameters");
              for (const Name& p : s.parameters) w.name(p);
            }
            w.block(s.body);
          },
          [&](const PerformStatement& s) {
            w.open("perform");
            w.name(s.task);
            for (const Expression& a : s.arguments) w.expression(a);
          },
          [&](const AbortStatement& s) {
            w.open("abort");
            out += ' ';
            dump_quoted(s.message.value, out);
          },
          [&](const WaitStatement& s) {
            w.open("wait");
            w.expression(s.seconds);
          },
          [&](const SimulateMeasurementNoiseStatement& s) {
            w.open("simulate-measurement-noise");
            w.name(s.sensor);
            w.expression(s.variance);
          },
          [&](const SimulateSystemNoiseStatement& s) {
            w.open("simulate-system-noise");
            w.name(s.state);
            w.expression(s.variance);
            if (s.mean) {
              w.word(":mean");
              w.expression(*s.mean);
            }
          },
          [&](const SimulateActuatorNoiseStatement& s) {
            w.open("simulate-actuator-noise");
            w.name(s.actuator);
            w.expression(s.variance);
          },
          [&](const SimulateOffsetStatement& s) {
            w.open("simulate-offset");
            w.name(s.state);
            w.expression(s.offset);
          },
          [&](const SimulateFailureStatement& s) {
            w.open("simulate-failure");
            w.name(s.sensor);
          },
          [&](const SimulateRecoveryStatement& s) {
            w.open("simulate-recovery");
            w.name(s.sensor);
          },
          [&](const SimulateContactStatement& s) {
            w.open("simulate-contact");
            w.name(s.attribute);
            w.name(s.sensor);
            w.name(s.state);
          },
          [&](const SetOutputStatement& s) {
            w.open("set-output");
            w.name(s.channel);
            w.name(s.device);
            w.word(s.on ? "on" : "off");
          },
          [&](const WaitForInputStatement& s) {
            w.open("wait-for");
            w.name(s.channel);
            w.name(s.device);
            w.word(s.on ? "on" : "off");
            w.expression(s.limit);
          },
          [&](const SimulateInputStatement& s) {
            w.open("simulate-input");
            w.name(s.channel);
            w.name(s.device);
            w.word(s.on ? "on" : "off");
            if (s.after) {
              w.word(":after");
              w.expression(*s.after);
            }
          },
          [&](const TryStatement& s) {
            w.open("try");
            w.block(s.body);
            for (const FaultHandler& h : s.handlers) {
              w.word(":on");
              for (const FaultKind kind : h.kinds) w.word(fault_kind_key(kind));
              w.block(h.body);
            }
          },
          [&](const RetryStatement& s) {
            w.open("retry");
            w.expression(s.limit);
          },
          [&](const RaiseStatement&) { w.open("raise"); },
          [&](const SafetyStatement& s) {
            w.open("safety");
            w.expression(s.test);
            w.block(s.body);
          },
          [&](const SearchStatement& s) {
            w.open("search");
            w.name(s.actuator);
            w.word(":around");
            w.name(s.state);
            w.word(s.pattern == SearchPatternName::raster ? ":raster" : ":spiral");
            w.expression(s.bound);
            w.expression(s.step);
            w.word(":for");
            for (const SearchedAttribute& a : s.attributes) {
              w.name(a.attribute);
              w.name(a.sensor);
            }
            if (s.until) {
              w.word(":until");
              w.expression(*s.until);
            }
          },
      },
      statement.node);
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
