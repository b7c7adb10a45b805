#include "interpreter/cell_builder.hpp"

#include <fmt/format.h>

#include <memory>

#include "grammar/parse.hpp"
#include "interpreter/evaluation_error.hpp"
#include "interpreter/expression_eval.hpp"

namespace slp {

namespace {

Eigen::Vector3d vector3(const Vector3Record& r) { return {r.values[0], r.values[1], r.values[2]}; }

Vector6 vector6(const Vector6Record& r) {
  Vector6 v;
  for (int i = 0; i < 6; ++i) v[i] = r.values[static_cast<std::size_t>(i)];
  return v;
}

// The size function's variable `error`; any other name is an error found when compiling.
class SizeContext final : public ExpressionContext {
 public:
  explicit SizeContext(double error) : error_(error) {}
  double variable(const Name& name) override {
    if (name.key == "error") return error_;
    throw EvaluationError(name.range,
                          fmt::format("a size function knows only `error`, not `{}`", name.spelling));
  }
  double of(const OfExpression&, const SourceRange& range) override {
    throw EvaluationError(range, "a size function cannot read a sensor or a state");
  }

 private:
  double error_;
};

// Which part of a record a DefinitionError points at.
template <class Record>
Diagnostic definition_error(const Record& record, const DefinitionError& e) {
  return make_error(record.name.range, e.what());
}

void build_sensor(const SensorRecord& r, InstalledTask& task, std::vector<Diagnostic>& diagnostics) {
  std::vector<std::string> names;
  std::vector<AttributeCorrection> corrections;
  for (const AttributeRecord& a : r.attributes) {
    names.push_back(a.name.spelling);
    corrections.push_back({vector3(a.translation), vector3(a.rotation_axis)});
  }
  // files.md: a `.sen` file does not say; the installed task always does.
  const SensorMounting mounting =
      r.kind == SensorKind::static_sensor ? SensorMounting::static_sensor : SensorMounting::dynamic_sensor;
  try {
    Sensor sensor(r.name.spelling, mounting, r.address, r.activation,
                  static_cast<std::size_t>(r.attribute_count), names, corrections, vector6(r.noise));
    for (const SizeFunctionRecord& s : r.size_functions) {
      SizeFunction size = compile_size_function(s, diagnostics);
      if (!size) continue;
      if (s.attribute) {
        sensor.set_size_function(s.attribute->spelling, std::move(size));
      } else {
        sensor.set_size_function(std::move(size));
      }
    }
    for (const RangeRecord& range : r.ranges) {
      try {
        sensor.set_range(range.attribute.spelling, range.low, range.high);
      } catch (const DefinitionError& e) {
        diagnostics.push_back(make_error(range.range, e.what()));
      }
    }
    for (const MetRecord& met : r.met_bands) {
      try {
        sensor.set_met_band(met.attribute.spelling, met.band);
      } catch (const DefinitionError& e) {
        diagnostics.push_back(make_error(met.range, e.what()));
      }
    }
    task.add_sensor(std::move(sensor));
  } catch (const DefinitionError& e) {
    diagnostics.push_back(definition_error(r, e));
  }
}

InstalledTask build_task(const InstalledTaskRecord& record, std::vector<Diagnostic>& diagnostics) {
  InstalledTask task;
  for (const SensorRecord& r : record.sensors) build_sensor(r, task, diagnostics);
  for (const ActuatorRecord& r : record.actuators) {
    try {
      task.add_actuator(Actuator(r.name.spelling, r.address,
                                 {r.resolution.translational, r.resolution.rotational},
                                 {r.repeatability.translational, r.repeatability.rotational}));
    } catch (const DefinitionError& e) {
      diagnostics.push_back(definition_error(r, e));
    }
  }
  for (const RelationshipRecord& r : record.relationships) {
    Eigen::Matrix4d M;
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j)
        M(i, j) = r.matrix[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
    }
    try {
      task.add_relationship(r.first.spelling, r.second.spelling, M);
    } catch (const DefinitionError& e) {
      diagnostics.push_back(make_error(r.header_range, e.what()));
    }
  }
  try {
    task.check_complete();
  } catch (const DefinitionError& e) {
    const auto sensor = std::find_if(record.sensors.begin(), record.sensors.end(),
                                     [&](const SensorRecord& s) { return s.name.spelling == e.name(); });
    diagnostics.push_back(
        make_error(sensor != record.sensors.end() ? sensor->name.range : SourceRange{}, e.what()));
  }
  return task;
}

StateTable build_states(const StateFileRecord& record, std::vector<Diagnostic>& diagnostics) {
  StateTable states;
  for (const StateRecord& r : record.states) {
    try {
      states.add(State(r.name.spelling, Correction(vector6(r.departure)), vector6(r.system_noise),
                       vector6(r.tolerance)));
    } catch (const DefinitionError& e) {
      diagnostics.push_back(definition_error(r, e));
    }
  }
  return states;
}

}  // namespace

SizeFunction compile_size_function(const SizeFunctionRecord& record, std::vector<Diagnostic>& diagnostics) {
  // The expression is parsed on its own; its diagnostics are moved to where it stands in the file
  // (it is one line, so only the first line's columns shift).
  const SourcePosition at = record.expression_range.begin;
  const auto place = [&at](SourceRange range) {
    for (SourcePosition* p : {&range.begin, &range.end}) {
      if (p->line == 1) p->column += at.column - 1;
      p->line += at.line - 1;
    }
    return range;
  };
  const auto report = [&](Diagnostic d) {
    d.range = place(d.range);
    for (Diagnostic& note : d.notes) note.range = place(note.range);
    diagnostics.push_back(std::move(d));
  };
  const SourceFile text(std::string(record.expression_range.file_name()), record.expression_text);
  ExpressionResult parsed = parse_expression(text);
  if (!parsed.expression) {
    for (Diagnostic& d : parsed.diagnostics) report(std::move(d));
    return {};
  }
  auto expression = std::make_shared<const Expression>(std::move(*parsed.expression));
  // Evaluate once now, so that unknown names are reported with the file rather than mid-servo.
  try {
    SizeContext probe(1.0);
    evaluate_number(*expression, probe);
  } catch (const EvaluationError& e) {
    report(make_error(e.range(), e.what()));
    return {};
  }
  // A failure mid-servo (`10 / error` at zero error) is reported at the size function in its file.
  return [expression, range = record.expression_range, text = record.expression_text](double error) {
    SizeContext context(error);
    try {
      return evaluate_number(*expression, context);
    } catch (const EvaluationError& e) {
      throw EvaluationError(
          range, fmt::format("the size function `{}` fails for the error {}: {}", text, error, e.what()));
    }
  };
}

CellDefinitions build_cell(const DefinitionRecords& records, std::vector<Diagnostic>& diagnostics) {
  CellDefinitions cell;
  if (records.task) cell.task = build_task(*records.task, diagnostics);
  if (records.states) cell.states = build_states(*records.states, diagnostics);
  if (records.positions) {
    if (!cell.states) cell.states.emplace();
    for (const PositionRecord& p : records.positions->positions) {
      try {
        cell.states->teach(p.name.spelling, Pose(vector6(p.pose)));
      } catch (const DefinitionError& e) {
        diagnostics.push_back(make_error(p.name.range, e.what()));
      }
    }
  }
  return cell;
}

}  // namespace slp
