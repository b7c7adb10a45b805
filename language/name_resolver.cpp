#include "language/name_resolver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <utility>

#include "runtime/named_table.hpp"
#include "runtime/vector6.hpp"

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

}  // namespace

NameResolver::NameResolver(const CellDefinitions& cell, std::vector<Diagnostic>& diagnostics,
                           CheckContext& context)
    : task_(cell.task ? &*cell.task : nullptr),
      states_(cell.states ? &*cell.states : nullptr),
      diagnostics_(diagnostics),
      variables_(context.variables.begin(), context.variables.end()),
      known_tasks_(context.tasks.begin(), context.tasks.end()),
      list_unknown_states_(context.list_unknown_states),
      variable_slots_(std::move(context.variable_slots)),
      task_slots_(std::move(context.task_slots)),
      list_names_(context.list_names) {
  for (const std::string& key : cell.positions_without_state) {
    unknown_uses_.emplace("state/" + key, UnknownUses{static_cast<std::size_t>(-1), 0, {}});
  }
}

void NameResolver::perform(const Name& task) {
  bind_task(task);
  if (!known_task(task.key)) leave_place(task, true);
}

const TaskStatement* NameResolver::task_node(const std::string& key) const {
  const auto found = task_nodes_.find(key);
  return found == task_nodes_.end() ? nullptr : found->second;
}

void NameResolver::finish(std::size_t first) {
  note_unknown_uses();
  resolve_pending(first);
}

void NameResolver::define(const Statement& s) {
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
    bind_task(task->name);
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

void NameResolver::leave_place(const Name& name, bool task) {
  pending_.push_back(Pending{diagnostics_.size(), &name, task});
  diagnostics_.emplace_back();
}

void NameResolver::resolve_pending(std::size_t first) {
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

bool NameResolver::first_unknown_use(const Name& name, std::string_view kind) {
  const auto [it, first] = unknown_uses_.try_emplace(fmt::format("{}/{}", kind, name.key),
                                                     UnknownUses{diagnostics_.size(), 0, {}});
  if (!first && it->second.more++ == 0) it->second.second = name.range;
  return first;
}

void NameResolver::note_unknown_uses() {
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
std::string NameResolver::other_kind(const Name& name) const {
  if (task_ && task_->find_sensor(name.key)) return "a sensor";
  if (task_ && task_->find_actuator(name.key)) return "an actuator";
  if (states_ && states_->find(name.key)) return "a state";
  if (task_ && task_->io_channels().has_device(name.key)) return "an I/O device";
  return {};
}

const Actuator* NameResolver::actuator(const Name& name) {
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

const Sensor* NameResolver::sensor(const Name& name) {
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

const State* NameResolver::state(const Name& name) {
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
  if (list_unknown_states_) unknown_states_.push_back(&name);
  if (first_unknown_use(name, "state")) {
    error(name.range, fmt::format("unknown state `{}`{}", name.spelling,
                                  suggestion(name.spelling, state_names(), budget_)));
  }
  return nullptr;
}

// `x`, ..., `t` of a state's or an actuator's pose.
void NameResolver::bind_component(const Name& name) {
  if (const int i = component_index(name.key); i >= 0)
    record(name, Binding{Binding::Kind::component, static_cast<std::uint32_t>(i), 0});
}

void NameResolver::bind_variable(const Name& name) {
  if (name.key == "cycle") {
    record(name, Binding{Binding::Kind::builtin, 0, 0});
  } else if (name.key == "on") {
    record(name, Binding{Binding::Kind::builtin, 1, 0});
  } else if (name.key == "off") {
    record(name, Binding{Binding::Kind::builtin, 2, 0});
  } else {
    record(name, Binding{Binding::Kind::variable, variable_slots_.slot(name.key), 0});
  }
}

void NameResolver::attribute(const Sensor& s, const Name& name) {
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

// `channel OF device` in an expression, when `device` has channels: true when it is one of them
// (or was reported as a wrong one); false to read it as a sensor's, a state's or an actuator's.
bool NameResolver::io_of(const OfExpression& of) {
  if (!task_ || !task_->io_channels().has_device(of.object->key)) return false;
  if (const auto index = task_->io_channels().index_of(of.object->key, of.attribute->key)) {
    bind(of.attribute, Binding::Kind::io_channel, *index);
    return true;
  }
  // An actuator with tool I/O: `x OF gripper` is still where the arm is.
  if (task_->find_actuator(of.object->key) && component_index(of.attribute->key) >= 0) return false;
  unknown_channel(of.attribute, of.object);
  return true;
}

void NameResolver::unknown_channel(const Name& channel, const Name& device) {
  std::vector<std::string> own;
  for (const IoChannel* c : task_->io_channels().of_device(device.key)) own.push_back(c->name);
  error(channel.range, fmt::format("`{}` has no input or output `{}`{}", device.spelling, channel.spelling,
                                   suggestion(channel.spelling, own, budget_)));
}

// The channel of SET (an output), WAIT FOR and SIMULATE INPUT (an input); `statement` names the
// statement for messages.
const IoChannel* NameResolver::io_channel(const Name& channel, const Name& device, IoDirection direction,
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

// SIMULATE FAILURE and RECOVERY take a sensor or an I/O device (its slave fails as a whole).
void NameResolver::failing_device(const Name& name) {
  if (task_ && !task_->find_sensor(name.key) && task_->io_channels().has_device(name.key)) {
    bind(name, Binding::Kind::io_device, 0);
    return;
  }
  sensor(name);
}

void NameResolver::variable(const Name& name) {
  bind_variable(name);
  if (!assigned(name.key)) leave_place(name, false);
}

// Once every LET and FOR is known.
std::optional<Diagnostic> NameResolver::unassigned_variable(const Name& name) const {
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

void NameResolver::of(const OfExpression& of) {
  if (io_of(of)) return;
  const Sensor* s = task_ ? task_->find_sensor(of.object->key) : nullptr;
  const State* st = states_ ? states_->find(of.object->key) : nullptr;
  const Actuator* a =
      task_ && !s && !st && !taught_.count(of.object->key) ? task_->find_actuator(of.object->key) : nullptr;
  const bool component = component_index(of.attribute->key) >= 0;
  if (a) {
    // `x OF act`: where the actuator is (language.md, *Guarded motion*).
    actuator(of.object);  // found: binds it
    bind_component(of.attribute);
    if (!component) {
      error(of.attribute->range,
            fmt::format("an actuator's pose has the components x, y, z, o, a and t, not `{}`",
                        of.attribute->spelling));
    }
  } else if (s && st) {
    error(of.object->range, fmt::format("`{}` is both a sensor and a state, so `{} OF {}` is ambiguous",
                                        of.object->spelling, of.attribute->spelling, of.object->spelling));
  } else if (s) {
    sensor(of.object);  // found: binds it
    attribute(*s, of.attribute);
  } else if (st) {
    state(of.object);  // found: binds it
    bind_component(of.attribute);
    if (!component) {
      error(of.attribute->range,
            fmt::format("a state has the components x, y, z, o, a and t, not `{}`", of.attribute->spelling));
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

// Sensor::attribute_index, asked once per sensor and attribute (it lowers every attribute's name).
std::optional<std::size_t> NameResolver::attribute_index(const Sensor& s, const std::string& key) {
  auto& of_sensor = attribute_indices_[&s];
  if (const auto found = of_sensor.find(key); found != of_sensor.end()) return found->second;
  return of_sensor.emplace(key, s.attribute_index(key)).first->second;
}

// TEACH and DEFINE define a state the state file lacks (language.md: "define or overwrite"):
// the program may name it from there on.
// Its slot is reserved before the run (CheckContext::reserved_states), so that its uses are
// bound to it like those of the file's states.
void NameResolver::teach(const Name& name) {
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

std::vector<std::string> NameResolver::state_names() const {
  std::vector<std::string> names = names_of(*states_);
  for (const auto& [key, taught] : taught_) names.push_back(taught.spelling);
  return names;
}

// Once every TASK is known.
std::optional<Diagnostic> NameResolver::unknown_task(const Name& task) const {
  if (known_task(task.key)) return std::nullopt;
  std::vector<std::string> names;
  for (const auto& [key, name] : tasks_) names.push_back(name->spelling);
  return make_error(task.range, fmt::format("unknown task `{}`{}", task.spelling,
                                            suggestion(task.spelling, names, budget_)));
}

}  // namespace slp
