#include "language/cell_builder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <span>
#include <string_view>

#include "grammar/parse.hpp"
#include "language/compound_builder.hpp"
#include "language/diagnostic_output.hpp"
#include "language/evaluation_error.hpp"
#include "language/expression_eval.hpp"
#include "names/names.hpp"
#include "runtime/device.hpp"

namespace slp {

namespace {

Eigen::Vector3d vector3(const Vector3Record& r) { return {r.values[0], r.values[1], r.values[2]}; }

Vector6 vector6(const Vector6Record& r) {
  Vector6 v;
  for (int i = 0; i < 6; ++i) v[i] = r.values[static_cast<std::size_t>(i)];
  return v;
}

// docs/definitions.md, *Numbers*: reports each number of `values` beyond definition_value_limit, at
// `where`, as "<owner>: <what> in <component> is 1e+308, beyond the limit of 1e9 in magnitude".
// `components` names them (x, y, z, ...); empty for a single number.
void check_limit(std::span<const double> values, std::span<const std::string_view> components,
                 const SourceRange& where, std::string_view owner, std::string_view what,
                 std::vector<Diagnostic>& diagnostics) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (std::abs(values[i]) <= definition_value_limit) continue;
    const std::string which = i < components.size() ? fmt::format(" in {}", components[i]) : std::string();
    diagnostics.push_back(
        make_error(where, fmt::format("{}: {}{} is {}, beyond the limit of 1e{} in magnitude", owner, what,
                                      which, values[i], std::lround(std::log10(definition_value_limit)))));
  }
}

void check_limit(const Vector6Record& r, std::string_view owner, std::string_view what,
                 std::vector<Diagnostic>& diagnostics) {
  check_limit(r.values, component_names, r.range, owner, what, diagnostics);
}

void check_limit(const Vector3Record& r, std::string_view owner, std::string_view what,
                 std::vector<Diagnostic>& diagnostics) {
  check_limit(r.values, component_names, r.range, owner, what, diagnostics);
}

void check_limit(double value, const SourceRange& where, std::string_view owner, std::string_view what,
                 std::vector<Diagnostic>& diagnostics) {
  check_limit(std::span<const double>(&value, 1), {}, where, owner, what, diagnostics);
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
  const std::string owner = fmt::format("sensor `{}`", r.name.spelling);
  for (const AttributeRecord& a : r.attributes) {
    names.push_back(a.name.spelling);
    corrections.push_back({vector3(a.translation), vector3(a.rotation_axis)});
    const std::string what = fmt::format("the correction of attribute `{}`", a.name.spelling);
    check_limit(a.translation, owner, what, diagnostics);
    check_limit(a.rotation_axis, owner, what + "'s rotation axis", diagnostics);
  }
  check_limit(r.noise, owner, "the noise variance", diagnostics);
  for (const RangeRecord& range : r.ranges) {
    const std::string what = fmt::format("the range of `{}`", range.attribute.spelling);
    check_limit(range.low, range.range, owner, what, diagnostics);
    check_limit(range.high, range.range, owner, what, diagnostics);
  }
  for (const MetRecord& met : r.met_bands) {
    check_limit(met.band, met.range, owner, fmt::format("the met band of `{}`", met.attribute.spelling),
                diagnostics);
  }
  for (const FreeReadingRecord& free : r.free_readings) {
    check_limit(free.value, free.range, owner,
                fmt::format("the free-space reading of `{}`", free.attribute.spelling), diagnostics);
  }
  // files.md: a `.sen` file does not say; the installed task always does.
  const SensorMounting mounting =
      r.kind == SensorKind::static_sensor ? SensorMounting::static_sensor : SensorMounting::dynamic_sensor;
  try {
    Sensor sensor(r.name.spelling, mounting, r.address, r.activation,
                  static_cast<std::size_t>(r.attribute_count), names, corrections, vector6(r.noise));
    apply_extension_lines(sensor, r.size_functions, r.ranges, r.met_bands, r.free_readings, diagnostics);
    for (const GateRecord& gate : r.gates) {
      try {
        sensor.set_gate(gate.attribute.spelling, gate.probability);
      } catch (const DefinitionError& e) {
        diagnostics.push_back(make_error(gate.range, e.what()));
      }
    }
    apply_masks(sensor, r.masks, diagnostics);
    task.add_sensor(std::move(sensor));
  } catch (const DefinitionError& e) {
    diagnostics.push_back(definition_error(r, e));
  }
}

InstalledTask build_task(const InstalledTaskRecord& record, std::vector<Diagnostic>& diagnostics) {
  InstalledTask task;
  for (const SensorRecord& r : record.sensors) build_sensor(r, task, diagnostics);
  for (const ActuatorRecord& r : record.actuators) {
    const std::string owner = fmt::format("actuator `{}`", r.name.spelling);
    for (const auto& [accuracy, what] :
         {std::pair{&r.resolution, "the resolution"}, std::pair{&r.repeatability, "the repeatability"}}) {
      const double values[] = {accuracy->translational, accuracy->rotational};
      constexpr std::string_view parts[] = {"translation", "rotation"};
      check_limit(values, parts, accuracy->range, owner, what, diagnostics);
    }
    try {
      Actuator actuator(r.name.spelling, r.address, {r.resolution.translational, r.resolution.rotational},
                        {r.repeatability.translational, r.repeatability.rotational});
      for (const ReachRecord& reach : r.reach) {
        // docs/definitions.md, "Reach": no target beyond target_limit reaches a device anyway.
        const double ends[] = {reach.low, reach.high};
        const bool sane = std::abs(reach.low) <= target_limit && std::abs(reach.high) <= target_limit;
        if (!sane) {
          diagnostics.push_back(make_error(
              reach.range, fmt::format("{}: the reach in {} runs from {} to {}, beyond the limit of 1e6 mm "
                                       "in magnitude that every target keeps",
                                       owner, reach.axis.spelling, ends[0], ends[1])));
          continue;
        }
        actuator.set_reach(reach.axis.key[0] - 'x', reach.low, reach.high);
      }
      task.add_actuator(std::move(actuator));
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
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) {
        check_limit(M(i, j), r.matrix_range,
                    fmt::format("relationship `{} {}`", r.first.spelling, r.second.spelling),
                    fmt::format("row {}, column {} of the matrix", i + 1, j + 1), diagnostics);
      }
    }
    try {
      task.add_relationship(r.first.spelling, r.second.spelling, M);
    } catch (const DefinitionError& e) {
      diagnostics.push_back(make_error(r.header_range, e.what()));
    }
  }
  build_compounds(record.compounds, task, diagnostics);  // after the blocks they take their frames from
  for (const IoRecord& r : record.io_channels) {
    try {
      task.add_io_channel(IoChannel{r.channel.spelling, r.device.spelling,
                                    r.output ? IoDirection::output : IoDirection::input, r.address, r.bit});
    } catch (const DefinitionError& e) {
      diagnostics.push_back(make_error(r.range, e.what()));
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
    const std::string owner = fmt::format("state `{}`", r.name.spelling);
    check_limit(r.departure, owner, "the departure", diagnostics);
    check_limit(r.system_noise, owner, "the system noise", diagnostics);
    check_limit(r.tolerance, owner, "the tolerance", diagnostics);
    try {
      states.add(State(r.name.spelling, Correction(vector6(r.departure)), vector6(r.system_noise),
                       vector6(r.tolerance)));
    } catch (const DefinitionError& e) {
      diagnostics.push_back(definition_error(r, e));
    }
  }
  return states;
}

// One name is one thing in a cell (language.md, *Names*): a state named like a sensor, an actuator
// or an I/O device of the installed task would mean two things in `x OF name` and to `slp define
// states`. Reported at the state, with the device's place as a note.
void check_state_names(const InstalledTaskRecord& task, const StateFileRecord& states,
                       std::vector<Diagnostic>& diagnostics) {
  for (const StateRecord& state : states.states) {
    const auto report = [&](std::string_view what, const DefinitionName& device, std::string note) {
      Diagnostic d = make_error(
          state.name.range, fmt::format("state `{}` has the name of {} `{}`: one name is one thing in a cell",
                                        state.name.spelling, what, device.spelling));
      d.notes.push_back(make_note(device.range, std::move(note)));
      diagnostics.push_back(std::move(d));
    };
    const auto named = [&](const DefinitionName& n) { return n.key == state.name.key; };
    if (const auto s = std::find_if(task.sensors.begin(), task.sensors.end(),
                                    [&](const SensorRecord& r) { return named(r.name); });
        s != task.sensors.end()) {
      report("the sensor", s->name, "the sensor is described here");
    } else if (const auto c = std::find_if(task.compounds.begin(), task.compounds.end(),
                                           [&](const CompoundRecord& r) { return named(r.name); });
               c != task.compounds.end()) {
      report("the compound sensor", c->name, "the compound sensor is described here");
    } else if (const auto a = std::find_if(task.actuators.begin(), task.actuators.end(),
                                           [&](const ActuatorRecord& r) { return named(r.name); });
               a != task.actuators.end()) {
      report("the actuator", a->name, "the actuator is described here");
    } else if (const auto io = std::find_if(task.io_channels.begin(), task.io_channels.end(),
                                            [&](const IoRecord& r) { return named(r.device); });
               io != task.io_channels.end()) {
      report("the I/O device", io->device,
             fmt::format("the I/O device is named here, for its {} `{}`", io->output ? "output" : "input",
                         io->channel.spelling));
    }
  }
}

}  // namespace

Diagnostic placed_in_line(Diagnostic d, SourcePosition at) {
  // It is one line, so only the first line's columns shift.
  const auto place = [&at](SourceRange range) {
    for (SourcePosition* p : {&range.begin, &range.end}) {
      if (p->line == 1) p->column += at.column - 1;
      p->line += at.line - 1;
    }
    return range;
  };
  d.range = place(d.range);
  for (Diagnostic& note : d.notes) note.range = place(note.range);
  return d;
}

void apply_masks(Sensor& sensor, const std::vector<MaskRecord>& masks, std::vector<Diagnostic>& diagnostics) {
  for (const MaskRecord& mask : masks) {
    Vector6 keeps = Vector6::Zero();
    for (int i = 0; i < 6; ++i) keeps[i] = mask.keeps[static_cast<std::size_t>(i)] ? 1.0 : 0.0;
    try {
      sensor.set_mask(mask.attribute.spelling, keeps);
    } catch (const DefinitionError& e) {
      diagnostics.push_back(make_error(mask.range, e.what()));
    }
  }
}

void apply_extension_lines(Sensor& sensor, const std::vector<SizeFunctionRecord>& size_functions,
                           const std::vector<RangeRecord>& ranges, const std::vector<MetRecord>& met_bands,
                           const std::vector<FreeReadingRecord>& free_readings,
                           std::vector<Diagnostic>& diagnostics) {
  for (const SizeFunctionRecord& s : size_functions) {
    SizeFunction size = compile_size_function(s, diagnostics);
    if (!size) continue;
    if (s.attribute) {
      sensor.set_size_function(s.attribute->spelling, std::move(size), s.expression_text);
    } else {
      sensor.set_size_function(std::move(size), s.expression_text);
    }
  }
  for (const RangeRecord& range : ranges) {
    try {
      sensor.set_range(range.attribute.spelling, range.low, range.high);
    } catch (const DefinitionError& e) {
      diagnostics.push_back(make_error(range.range, e.what()));
    }
  }
  for (const MetRecord& met : met_bands) {
    try {
      sensor.set_met_band(met.attribute.spelling, met.band);
    } catch (const DefinitionError& e) {
      diagnostics.push_back(make_error(met.range, e.what()));
    }
  }
  for (const FreeReadingRecord& free : free_readings) {  // after the ranges it must lie in
    try {
      sensor.set_free_reading(free.attribute.spelling, free.value);
    } catch (const DefinitionError& e) {
      diagnostics.push_back(make_error(free.range, e.what()));
    }
  }
}

SizeFunction compile_size_function(const SizeFunctionRecord& record, std::vector<Diagnostic>& diagnostics) {
  // The expression is parsed on its own; its diagnostics are moved to where it stands in the file.
  const SourcePosition at = record.expression_range.begin;
  const auto report = [&](Diagnostic d) { diagnostics.push_back(placed_in_line(std::move(d), at)); };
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

std::string missing_position_reason(const CellDefinitions& cell) {
  if (!cell.positions_file) return "no positions file is in force (USE POSITIONS or --positions)";
  return fmt::format("the positions file `{}` gives none", *cell.positions_file);
}

CellDefinitions build_cell(const DefinitionRecords& records, std::vector<Diagnostic>& diagnostics) {
  CellDefinitions cell;
  if (records.task) cell.task = build_task(*records.task, diagnostics);
  if (records.states) cell.states = build_states(*records.states, diagnostics);
  if (records.task && records.states) check_state_names(*records.task, *records.states, diagnostics);
  cell.positions_file = records.positions_file;
  cell.positions_unusable = records.positions_unusable;
  if (records.positions && !records.states_unusable) {  // else the states are not known
    if (!cell.states) cell.states.emplace();
    for (const PositionRecord& p : records.positions->positions) {
      check_limit(p.pose, fmt::format("position of `{}`", p.name.spelling), "the pose", diagnostics);
      try {
        cell.states->teach(p.name.spelling, Pose(vector6(p.pose)));
      } catch (const DefinitionError& e) {
        diagnostics.push_back(make_error(p.name.range, e.what()));
        cell.positions_without_state.insert(fold_case(p.name.spelling));
      }
    }
  }
  return cell;
}

int load_command_line_cell(const DefinitionPaths& paths, SourceMap& sources, DefinitionLoad& load,
                           CellDefinitions& cell, std::ostream& err) {
  load = load_definition_files(Program{}, {}, paths, sources);
  if (!has_errors(load.diagnostics)) cell = build_cell(load.records, load.diagnostics);
  print_diagnostics(load.diagnostics, sources, err);
  if (load.unreadable_file) return 2;
  return has_errors(load.diagnostics) ? 1 : 0;
}

}  // namespace slp
