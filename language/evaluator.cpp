// The evaluator (language/evaluator.hpp): the values of a statement's expressions (variables and
// `attribute OF` readings), the checks of the values statements take, LET and PRINT, and one
// execution with its runtime error reported. The statements of the other families are in
// evaluator_motion.cpp, evaluator_control.cpp and evaluator_io.cpp (language/evaluator_impl.hpp).
#include "language/evaluator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <ostream>

#include "language/device_tap.hpp"
#include "language/diagnostic_output.hpp"
#include "language/evaluator_impl.hpp"
#include "runtime/compound_sensor.hpp"
#include "runtime/confidence.hpp"

namespace slp {

namespace evaluation {

double Evaluator::variable(const Name& name) {
  const Binding& binding = names_.binding(name);
  if (binding.kind == Binding::Kind::builtin) {
    // `cycle`, and the levels of an input or output (language.md, *Digital I/O*)
    return binding.index == 0 ? static_cast<double>(cycle_) : binding.index == 1 ? 1.0 : 0.0;
  }
  if (in_.variables.assigned[binding.index]) return in_.variables.values[binding.index];
  throw EvaluationError(name.range, fmt::format("variable `{}` has no value yet", name.spelling));
}

double Evaluator::of(const OfExpression& of, const SourceRange& range) {
  switch (names_.binding(of.object).kind) {
    case Binding::Kind::sensor:
      if (const Sensor* s = names_.bound_sensor(of.object)) return read_attribute(*s, of.attribute, range);
      break;
    case Binding::Kind::state:
      if (names_.bound_state(of.object)) return state_component(names_.state(of.object), of.attribute, range);
      break;
    case Binding::Kind::actuator:
      if (names_.bound(of.object, Binding::Kind::actuator)) {
        return actuator_component(names_.actuator(of.object), of.attribute, range);
      }
      break;
    default:
      if (names_.bound(of.attribute, Binding::Kind::io_channel))
        return channel_level(names_.io_channel(of.attribute), range);
      break;
  }
  // Not bound (no task or state file when checked, or a REPL task checked against an earlier
  // cell): looked up by name.
  if (const IoChannel* channel = task().io_channels().find(of.object->key, of.attribute->key)) {
    return channel_level(*channel, range);
  }
  if (const Sensor* s = task().find_sensor(of.object->key)) return read_attribute(*s, of.attribute, range);
  if (!states().find(of.object->key)) {
    if (const Actuator* a = task().find_actuator(of.object->key))
      return actuator_component(*a, of.attribute, range);
  }
  return state_component(names_.state(of.object), of.attribute, range);
}

// `component OF act`: where the actuator is (language.md, *Guarded motion*).
double Evaluator::actuator_component(const Actuator& a, const Name& component, const SourceRange& range) {
  const int i = names_.component_of(component);
  if (i < 0) {
    throw EvaluationError(range, fmt::format("an actuator's pose has the components x, y, z, o, a and t, "
                                             "not `{}`",
                                             component.spelling));
  }
  try {
    return engine().current_pose(a).vector()[i];
  } catch (const StopError&) {
    throw;
  } catch (const std::exception&) {
    failed_reading_ = range;
    throw;
  }
}

double Evaluator::state_component(const State& st, const Name& component, const SourceRange& range) {
  const int i = names_.component_of(component);
  if (i < 0) {
    throw EvaluationError(
        range, fmt::format("a state has the components x, y, z, o, a and t, not `{}`", component.spelling));
  }
  return st.current().vector()[i];
}

double Evaluator::channel_level(const IoChannel& channel, const SourceRange& range) {
  try {
    return io_level(channel) ? 1.0 : 0.0;
  } catch (const DeviceError&) {
    failed_reading_ = range;  // reported at the read, as a sensor's
    throw;
  }
}

// The statement's reading of `s`: a compound's from the scope's readings of its parts, so that a
// part read by the statement feeds the compound too (docs/model.md, "Compound sensors").
const SensorReply& Evaluator::scoped_reading(const Sensor& s) {
  if (!s.is_compound()) return readings_.reading(s, [&](SensorReply& fresh) { engine().read(s, fresh); });
  for (const std::size_t part : s.parts()) scoped_reading(task().sensors().at(part));
  return readings_.reading(s, [&](SensorReply& fresh) {
    combine_reading(
        s, task().sensors(),
        [&](std::size_t part) -> const SensorReply& { return scoped_reading(task().sensors().at(part)); },
        fresh);
  });
}

// `attribute OF s`: the statement's reading of the sensor (language.md, *Expressions*).
double Evaluator::read_attribute(const Sensor& s, const Name& attribute_name, const SourceRange& range) {
  const std::size_t attribute = names_.attribute_of(s, attribute_name);
  try {
    // language.md, *Expressions*: one reading of the sensor for the whole statement.
    const SensorReply& reply = scoped_reading(s);
    // A safety level compares the value as reported, in range or not (language.md, *SAFETY WHEN*).
    return safety_test_ ? engine().reported_value(s, reply, attribute)
                        : engine().attribute_value(s, reply, attribute);
  } catch (const StopError&) {
    throw;  // a signal: reported at the statement it stopped
  } catch (const std::exception&) {
    failed_reading_ = range;  // a fault of the sensor: reported at the reading, not the statement
    throw;
  }
}

double Evaluator::percent(const Expression& e, std::string_view what) {
  const double value = number(e);
  if (value < 0 || value > 100) {
    throw EvaluationError(e.range, fmt::format("{} is a percentage from 0 to 100, not {}", what, value));
  }
  return value;
}

// A count: a whole number from `minimum` (0 or 1) to `maximum` (language.md's limits).
long long Evaluator::whole(const Expression& e, std::string_view what, int minimum, double maximum) {
  const double value = number(e);
  if (value != std::floor(value) || value < minimum) {
    throw EvaluationError(e.range, fmt::format("{} must be a {} whole number, not {}", what,
                                               minimum > 0 ? "positive" : "non-negative", value));
  }
  if (value > maximum) {
    throw EvaluationError(e.range, fmt::format("{} must be at most {}, not {}", what, maximum, value));
  }
  return static_cast<long long>(value);
}

// `WITH c % CONFIDENCE`: more than 0 and less than 100 percent, as `--confidence` (no servo can
// be certain); the engine's fraction.
double Evaluator::asked_confidence(const Expression& e) {
  const double value = number(e);
  if (!askable_confidence_percent(value)) {
    throw EvaluationError(
        e.range, fmt::format("a confidence is a percentage more than 0 and less than 100, not {}", value));
  }
  return value / 100.0;
}

void Evaluator::run(const UseStatement&, const Statement&) {}  // read before anything runs

// The source text of an expression, for messages (`zerror OF ircc > 5`).
std::string Evaluator::source_text(const Expression& e) const {
  const SourceFile* file = e.range.file ? in_.sources.find(*e.range.file) : nullptr;
  if (file && e.range.begin.line == e.range.end.line && e.range.end.column > e.range.begin.column) {
    const std::string_view line = file->line(e.range.begin.line);
    const auto begin = static_cast<std::size_t>(e.range.begin.column - 1);
    const auto length = static_cast<std::size_t>(e.range.end.column - e.range.begin.column);
    if (begin + length <= line.size()) return std::string(line.substr(begin, length));
  }
  return dump(e);
}

void Evaluator::run(const LetStatement& n, const Statement&) {
  const double value = number(n.value);  // `LOCAL x = x + 1` reads the x it is about to hide
  // language.md, *TASK*: a LOCAL's variable is the running PERFORM's own; what it held before
  // comes back when the PERFORM ends (saved once per PERFORM, however often the LOCAL runs).
  if (n.local && frame_ != nullptr && names_.binding(n.variable).kind == Binding::Kind::variable) {
    const std::uint32_t slot = names_.binding(n.variable).index;
    const bool saved =
        std::any_of(frame_->begin(), frame_->end(), [&](const SavedVariable& v) { return v.slot == slot; });
    if (!saved) frame_->push_back({slot, in_.variables.values[slot], in_.variables.assigned[slot]});
  }
  assign(n.variable, value);
}

void Evaluator::run(const PrintStatement& n, const Statement&) {
  std::string line;
  for (const PrintItem& item : n.items) {
    if (const auto* text = std::get_if<StringLiteral>(&item)) {
      line += text->value;
    } else if (const auto* formatted = std::get_if<FormattedNumber>(&item)) {
      const double value = number(formatted->value);
      const long long width = formatted->width ? whole(*formatted->width, "a width", 0, max_print_width) : 0;
      std::optional<long long> decimals;
      if (formatted->decimals)
        decimals = whole(*formatted->decimals, "the number of decimals", 0, max_print_decimals);
      line += print_formatted(value, decimals, width, in_.options.print_digits);
    } else if (const auto* fault = std::get_if<FaultPrintItem>(&item)) {
      if (handling_.empty()) throw EvaluationError(fault->range, "no fault is being handled here");
      line += fault->item == FaultItem::message ? handling_.back().message
                                                : std::string(fault_kind_spelling(handling_.back().kind));
    } else {
      line += print_number(number(std::get<Expression>(item)), in_.options.print_digits);
    }
  }
  in_.out << line << '\n';
}

}  // namespace evaluation

using evaluation::CellUnreachable;
using evaluation::Evaluator;

// ---------------------------------------------------------------------------------------------
// One execution

ExecutionOutcome execute_block(const Block& block, int cycle, EvaluatorContext& context) {
  ExecutionOutcome outcome;
  Evaluator evaluator(context, cycle);
  const auto where = [&evaluator]() { return evaluator.current() ? *evaluator.current() : SourceRange{}; };
  const auto halt = [&context] {
    if (context.cell) context.cell->engine().halt_all(false);
  };
  // The fault that ends the execution, as an event (no handler caught it).
  const auto told_fault = [&](const SourceRange& site, std::string_view kind, std::string_view message) {
    EventTeller tell(context.events, cycle);
    if (context.cell) tell.use_engine(&context.cell->engine());
    tell.fault(site, kind, message, false);
  };
  try {
    evaluator.block(block);
    return outcome;
  } catch (const CellUnreachable&) {
    // Reported by start_cell.
  } catch (const StopError& e) {
    // A signal, or `q` at the --step prompt: every actuator is halted already (by the engine, or
    // by check_stop between statements). Reported at the statement it stopped.
    outcome.stop_status = e.request() != 0 ? 128 + e.request() : 1;
    outcome.stop_emergency = e.emergency();
    told_fault(where(), "stop", e.what());
    print_diagnostics({stop_diagnostic(where(), e)}, context.sources, context.err);
  } catch (const EvaluationError& e) {
    // An error of the program itself: the range is the expression's; halt, then report. One that
    // points into a definition file (a size function) also names the statement being executed.
    const SourceRange statement = where();
    halt();
    Diagnostic d = make_error(e.range(), e.what());
    told_fault(e.range(), "error", e.what());
    if (statement.file && e.range().file && *statement.file != *e.range().file) {
      d.notes.push_back(make_note(statement, "while executing this statement"));
    }
    print_diagnostics({d}, context.sources, context.err);
  } catch (const std::exception& e) {
    // A fault of the cell (DeviceError, ServoError, LearnedModelError): the engine has halted every
    // actuator already; point at the reading that failed in an expression (`PRINT angle OF force`),
    // else at the statement being executed.
    Diagnostic d = make_error(evaluator.fault_site()       ? *evaluator.fault_site()
                              : evaluator.failed_reading() ? *evaluator.failed_reading()
                                                           : where(),
                              e.what());
    add_emergency_stop_hint(e, d);
    const std::optional<FaultKind> kind = catchable_kind(std::current_exception());
    told_fault(d.range, kind ? fault_kind_spelling(*kind) : "error", e.what());
    halt();
    print_diagnostics({d}, context.sources, context.err);
  }
  outcome.ok = false;
  return outcome;
}

}  // namespace slp
