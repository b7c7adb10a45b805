#pragma once
// The resolver of the checks (language/name_check.hpp; jlox's Resolver): every name of a program
// found for what it is, in the cell in force (actuators, sensors and their attributes, states,
// I/O devices and channels) or in the program (variables, tasks), bound in a table of its own for
// the evaluator and the language server (language/resolution.hpp, Bindings), and reported with a did-you-mean
// when it is none of them. It answers the walk of the checks, which meets each name where it stands; what the
// names are worth (a number, a test, a constant in range) is the walk's, what the cell's physics says of them
// language/cell_checks.hpp's.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "grammar/ast.hpp"
#include "grammar/diagnostic.hpp"
#include "language/cell_builder.hpp"
#include "language/resolution.hpp"
#include "names/names.hpp"
#include "runtime/digital_io.hpp"

namespace slp {

class NameResolver {
 public:
  // The names of `cell`, and those an earlier part of a session has defined (`context`: the
  // variables with a value, the tasks, the slots so far). Diagnostics are appended to
  // `diagnostics` in the order of the walk.
  NameResolver(const CellDefinitions& cell, std::vector<Diagnostic>& diagnostics, CheckContext& context);

  // The program about to be walked: its names' table of bindings, none bound yet.
  void start(const Program& program) { bindings_ = Bindings(program); }

  const InstalledTask* task() const { return task_; }
  const StateTable* states() const { return states_; }

  // --- What the program itself defines
  // The names an unparsed assignment gives a value (a LET the parser could not read).
  void assume_assigned(const std::vector<std::string>& keys) { variables_.insert(keys.begin(), keys.end()); }
  // The variables and the task a statement defines (LET, FOR, TASK), as the walk meets it.
  void define(const Statement& s);
  // A variable's use; reported once the walk has seen every LET and FOR when none assigns it.
  void variable(const Name& name);
  // PERFORM's task; reported once the walk has seen every TASK when none defines it.
  void perform(const Name& task);
  // The first TASK of that key, null when none.
  const TaskStatement* task_node(const std::string& key) const;
  // TEACH and DEFINE define a state the state file lacks (language.md: "define or overwrite"):
  // the program may name it from there on. Its slot is reserved before the run
  // (CheckResult::reserved_states), so that its uses are bound to it like those of the file's.
  void teach(const Name& name);
  // Whether the program teaches (TEACH, DEFINE) a state the state file lacks.
  bool taught(const std::string& key) const { return taught_.count(key) != 0; }

  // --- Names of the cell: the item, or null after reporting what the name is instead
  const Actuator* actuator(const Name& name);
  const Sensor* sensor(const Name& name);
  const State* state(const Name& name);
  void attribute(const Sensor& s, const Name& name);
  // Sensor::attribute_index, asked once per sensor and attribute (it lowers every attribute's name).
  std::optional<std::size_t> attribute_index(const Sensor& s, const std::string& key);
  // `x OF y`: a sensor's attribute, a state's or an actuator's component, or an input's level.
  void of(const OfExpression& of);
  // The channel of SET (an output), WAIT FOR and SIMULATE INPUT (an input); `statement` names the
  // statement for messages.
  const IoChannel* io_channel(const Name& channel, const Name& device, IoDirection direction,
                              std::string_view statement);
  // SIMULATE FAILURE and RECOVERY take a sensor or an I/O device (its slave fails as a whole).
  void failing_device(const Name& name);

  // At the end of the walk (the diagnostics from `first` on are this check's): the notes on
  // unknown names used again, and the uses of variables and tasks nothing defined.
  void finish(std::size_t first);
  // The states the program teaches that the state table has no slot for, in the order of the
  // slots the resolver bound them to (CheckResult::reserved_states).
  std::vector<std::string> take_reserved_states() { return std::move(new_reserved_); }
  NameSlots take_variable_slots() { return std::move(variable_slots_); }
  NameSlots take_task_slots() { return std::move(task_slots_); }
  std::vector<const Name*> take_unknown_states() { return std::move(unknown_states_); }
  Bindings take_bindings() { return std::move(bindings_); }
  std::vector<const Name*> take_bound_names() { return std::move(bound_names_); }

 private:
  // A use of a variable or task not defined (yet) where the walk met it.
  struct Pending {
    std::size_t at;  // its place in diagnostics_
    const Name* name;
    bool task;  // PERFORM, else a variable
  };
  // An unknown actuator, sensor or state is reported at its first use only, and a note there
  // counts the others (one mistake, one error); a state a position names that the state file
  // lacks was reported at the position.
  struct UnknownUses {
    std::size_t at;      // its error in diagnostics_; none for a position's state
    std::size_t more;    // uses after the first
    SourceRange second;  // the second use
  };
  // The states the program's TEACH or DEFINE creates, by key: the name as spelled, the slot.
  struct Taught {
    std::string spelling;
    std::size_t slot;
  };

  void error(const SourceRange& range, std::string message) {
    diagnostics_.push_back(make_error(range, std::move(message)));
  }
  void leave_place(const Name& name, bool task);
  void resolve_pending(std::size_t first);
  // True for the use to report.
  bool first_unknown_use(const Name& name, std::string_view kind);
  void note_unknown_uses();
  // What else a name is, for "`camera` is a sensor, not an actuator".
  std::string other_kind(const Name& name) const;
  // What the evaluator uses instead of looking the name up again (Bindings).
  void bind(const Name& name, Binding::Kind kind, std::size_t index) {
    record(name, Binding{kind, static_cast<std::uint32_t>(index), task_->stamp()});
  }
  void bind_state(const Name& name, std::size_t slot) {
    record(name, Binding{Binding::Kind::state, static_cast<std::uint32_t>(slot), states_->stamp()});
  }
  void bind_task(const Name& name) {
    record(name, Binding{Binding::Kind::task, task_slots_.slot(name.key), 0});
  }
  // Every binding is made here: into the table, and the name listed when asked for.
  void record(const Name& name, Binding binding) {
    bindings_.bind(name, binding);
    if (list_names_) bound_names_.push_back(&name);
  }
  // `x`, ..., `t` of a state's or an actuator's pose.
  void bind_component(const Name& name);
  void bind_variable(const Name& name);
  // `channel OF device` in an expression, when `device` has channels: true when it is one of them
  // (or was reported as a wrong one); false to read it as a sensor's, a state's or an actuator's.
  bool io_of(const OfExpression& of);
  void unknown_channel(const Name& channel, const Name& device);
  // `cycle`, and the levels `ON` and `OFF` (1 and 0, language.md, *Digital I/O*).
  static bool builtin(const std::string& key) { return key == "cycle" || key == "on" || key == "off"; }
  bool assigned(const std::string& key) const { return builtin(key) || variables_.count(key) != 0; }
  bool known_task(const std::string& key) const { return tasks_.count(key) || known_tasks_.count(key); }
  // Once every LET and FOR is known.
  std::optional<Diagnostic> unassigned_variable(const Name& name) const;
  // Once every TASK is known.
  std::optional<Diagnostic> unknown_task(const Name& task) const;
  std::vector<std::string> state_names() const;

  const InstalledTask* task_;
  const StateTable* states_;
  std::vector<Diagnostic>& diagnostics_;
  std::set<std::string> variables_;
  std::unordered_map<std::string, const Name*> tasks_;
  std::unordered_map<std::string, const TaskStatement*> task_nodes_;  // the first of each name
  std::set<std::string> known_tasks_;
  std::vector<Diagnostic> twice_defined_tasks_;
  std::vector<Pending> pending_;
  std::map<std::string, UnknownUses> unknown_uses_;  // "state/start" and so on
  bool list_unknown_states_;
  std::vector<const Name*> unknown_states_;
  std::map<std::string, Taught> taught_;
  std::vector<std::string> new_reserved_;  // see CheckResult::reserved_states
  mutable SuggestionBudget budget_;        // for every did-you-mean of the walk
  std::map<const Sensor*, std::map<std::string, std::optional<std::size_t>, std::less<>>> attribute_indices_;
  NameSlots variable_slots_;
  NameSlots task_slots_;
  Bindings bindings_;
  bool list_names_;
  std::vector<const Name*> bound_names_;  // with CheckContext::list_names
};

}  // namespace slp
