#include "grammar/definition_parse.hpp"

#include <algorithm>
#include <tuple>

#include "grammar/definition_actions.hpp"
#include "grammar/definition_build.hpp"
#include "grammar/definition_collector.hpp"
#include "grammar/definition_rules.hpp"

namespace slp {

namespace {

namespace pegtl = tao::pegtl;

// Runs `Grammar` over the whole file; the control has recorded every syntax error.
template <class Grammar>
Collector collect(const SourceFile& source) {
  Collector collector(source);
  pegtl::memory_input<pegtl::tracking_mode::lazy> in(source.text().data(), source.text().size(),
                                                     *source.name());
  try {
    if (!pegtl::parse<Grammar, definition_grammar::action, definition_grammar::control>(in, collector) &&
        collector.diagnostics.empty()) {
      // Every file rule ends in a must<> point or at the end of the file, so this is a bug.
      collector.diagnostics.push_back(make_error(source.range(0, 0), "the file could not be read"));
    }
  } catch (const pegtl::parse_error&) {
    // Recorded by the control where it was raised; nothing after it can be read.
  }
  return collector;
}

template <class Record>
DefinitionResult<Record> finish(Record record, std::vector<Diagnostic> diagnostics) {
  std::stable_sort(diagnostics.begin(), diagnostics.end(), [](const Diagnostic& a, const Diagnostic& b) {
    return std::tie(a.range.begin.line, a.range.begin.column) <
           std::tie(b.range.begin.line, b.range.begin.column);
  });
  DefinitionResult<Record> result;
  if (!has_errors(diagnostics)) result.record = std::move(record);
  result.diagnostics = std::move(diagnostics);
  return result;
}

}  // namespace

DefinitionResult<SensorRecord> parse_sensor_file(const SourceFile& source) {
  Collector c = collect<definition_grammar::sensor_file>(source);
  SensorRecord sensor;
  if (!c.raw.sensors.empty() && c.raw.sensors.front().complete) {
    sensor = build_sensor(c.raw.sensors.front(), false, c.diagnostics);
  }
  return finish(std::move(sensor), std::move(c.diagnostics));
}

DefinitionResult<ActuatorRecord> parse_actuator_file(const SourceFile& source) {
  Collector c = collect<definition_grammar::actuator_file>(source);
  ActuatorRecord actuator;
  if (!c.raw.actuators.empty() && c.raw.actuators.front().complete) {
    actuator = build_actuator(c.raw.actuators.front(), c.diagnostics);
  }
  return finish(std::move(actuator), std::move(c.diagnostics));
}

DefinitionResult<InstalledTaskRecord> parse_installed_task(const SourceFile& source) {
  Collector c = collect<definition_grammar::installed_task_file>(source);
  InstalledTaskRecord task = build_installed_task(c.raw, c.diagnostics);
  return finish(std::move(task), std::move(c.diagnostics));
}

DefinitionResult<StateFileRecord> parse_state_file(const SourceFile& source) {
  Collector c = collect<definition_grammar::state_file>(source);
  StateFileRecord states = build_state_file(c.raw, c.diagnostics);
  return finish(std::move(states), std::move(c.diagnostics));
}

DefinitionResult<PositionsFileRecord> parse_positions_file(const SourceFile& source) {
  Collector c = collect<definition_grammar::positions_file>(source);
  PositionsFileRecord positions = build_positions_file(c.raw, c.diagnostics);
  return finish(std::move(positions), std::move(c.diagnostics));
}

}  // namespace slp
