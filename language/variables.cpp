#include "language/variables.hpp"

#include <variant>

namespace slp {

void Variables::size_to_slots() {
  values.resize(slots.size(), 0.0);
  assigned.resize(slots.size(), 0);
}

std::vector<std::string> Variables::assigned_keys() const {
  std::vector<std::string> keys;
  for (std::size_t slot = 0; slot < assigned.size(); ++slot) {
    if (assigned[slot]) keys.push_back(slots.keys()[slot]);
  }
  return keys;
}

void Variables::clear() {
  slots.clear();
  values.clear();
  assigned.clear();
}

void Tasks::size_to_slots() { nodes.resize(slots.size(), nullptr); }

void Tasks::define(const Program& program, const Bindings& bindings) {
  for (const Statement& s : program.statements) {
    if (const auto* t = std::get_if<TaskStatement>(&s.node)) nodes[bindings[t->name].index] = t;
  }
}

std::vector<std::string> Tasks::defined_keys() const {
  std::vector<std::string> keys;
  for (std::size_t slot = 0; slot < nodes.size(); ++slot) {
    if (nodes[slot]) keys.push_back(slots.keys()[slot]);
  }
  return keys;
}

std::vector<std::string> Tasks::defined_spellings() const {
  std::vector<std::string> names;
  for (const TaskStatement* task : nodes) {
    if (task) names.push_back(task->name.spelling);
  }
  return names;
}

void Tasks::clear() {
  slots.clear();
  nodes.clear();
}

}  // namespace slp
