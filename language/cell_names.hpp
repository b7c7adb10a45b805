#pragma once
// The names of a checked program's statements, found in the cell in force: by the checks'
// bindings (language/resolution.hpp) when they were resolved in this task and state table, else
// looked up by name (no task or state file when checked, or a REPL task checked against the cell
// before a later USE). A name the checks could not bind fails here only if it slipped past them:
// an EvaluationError at the name.

#include <cstddef>
#include <string>

#include "grammar/ast.hpp"
#include "language/cell_builder.hpp"
#include "language/resolution.hpp"
#include "runtime/installed_task.hpp"
#include "runtime/state.hpp"

namespace slp {

class CellNames {
 public:
  CellNames(const CellDefinitions& definitions, const InstalledTask& task, StateTable& states,
            const Bindings& bindings)
      : definitions_(definitions), task_(task), states_(states), bindings_(bindings) {}

  const InstalledTask& task() const { return task_; }
  StateTable& states() const { return states_; }
  // What the checks bound `name` to.
  const Binding& binding(const Name& name) const { return bindings_[name]; }

  // Whether the checks bound `name` to a `kind` of the task that runs.
  bool bound(const Name& name, Binding::Kind kind) const {
    const Binding& b = bindings_[name];
    return b.kind == kind && b.table == task_.stamp();
  }
  // The sensor the checks bound `name` to in the task that runs; null when they did not.
  const Sensor* bound_sensor(const Name& name) const {
    return bound(name, Binding::Kind::sensor) ? &task_.sensors().at(bindings_[name].index) : nullptr;
  }
  // Whether the checks bound the name to a slot of the state table in force; not when the table
  // is not the one checked against (a REPL line before a USE).
  bool bound_state(const Name& name) const {
    const Binding& b = bindings_[name];
    return b.kind == Binding::Kind::state && b.table == states_.stamp() && b.index < states_.slot_count();
  }

  const Actuator& actuator(const Name& name) const;
  const Sensor& sensor(const Name& name) const;
  State& state(const Name& name) const;
  // The target of a motion must have a position (language.md, MOVE): a state the positions file
  // does not give, never taught by the program before, would be moved to the origin. The error is
  // at `motion`.
  State& positioned(State& target, const SourceRange& motion) const;
  // TEACH and DEFINE: a state the state file lacks is created by the first one that runs, with
  // no departure, no system noise and no tolerance (docs/language.md), named as spelled there.
  State& state_to_teach(const Name& name) const;
  // `name` is bound when the sensor's name beside it is (the checks bind both, in one task).
  std::size_t attribute_of(const Sensor& s, const Name& name) const;
  // x, y, z, o, a, t (0 to 5) of `component OF state`; -1 for another name.
  int component_of(const Name& component) const;
  // A channel the checks bound.
  const IoChannel& io_channel(const Name& channel) const {
    return task_.io_channels().all()[bindings_[channel].index];
  }
  // A channel the checks bound, else looked up by name.
  const IoChannel& io_channel(const Name& channel, const Name& device) const;
  // A sensor, or an I/O device whose slave fails as a whole (language.md, *Digital I/O*): its name.
  std::string failing_device(const Name& name) const;

 private:
  const CellDefinitions& definitions_;
  const InstalledTask& task_;
  StateTable& states_;
  const Bindings& bindings_;
};

}  // namespace slp
