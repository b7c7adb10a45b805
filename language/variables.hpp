#pragma once
// What a run or a REPL session keeps of its program between statements: the variables' values and
// the tasks defined, each by the slot the checks bound its name to (language/resolution.hpp).

#include <string>
#include <vector>

#include "grammar/ast.hpp"
#include "language/resolution.hpp"

namespace slp {

// The variables of a run or a REPL session by the slots the checks bound them to (language.md,
// *TASK*: one slot per name, a task's parameters saved and restored around each PERFORM), each
// with or without a value.
struct Variables {
  NameSlots slots;
  std::vector<double> values;
  std::vector<char> assigned;

  // Sizes the values to the slots (after a check has added some); a new slot has no value.
  void size_to_slots();
  // The keys of the variables that have a value, by slot.
  std::vector<std::string> assigned_keys() const;
  void clear();
};

// The tasks of a run or a REPL session by slot, null for a slot whose task is not defined (yet).
struct Tasks {
  NameSlots slots;
  std::vector<const TaskStatement*> nodes;

  void size_to_slots();
  // Takes the tasks `program` defines (the checks have bound their names to slots in
  // `bindings`); `program` outlives them.
  void define(const Program& program, const Bindings& bindings);
  // The keys of the defined tasks, by slot.
  std::vector<std::string> defined_keys() const;
  // The defined tasks' names as spelled at their TASK, by slot.
  std::vector<std::string> defined_spellings() const;
  void clear();
};

}  // namespace slp
