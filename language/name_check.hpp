#pragma once
// The checks `slp check` makes before anything moves (language.md, *Errors a program can
// contain*): every name resolved against the definitions in force, with "did you mean"
// suggestions; variables assigned somewhere; tasks defined once; vectors of six; constant speeds
// and loop counts in range; numbers where numbers are wanted and tests where tests are.

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "grammar/ast.hpp"
#include "grammar/diagnostic.hpp"
#include "grammar/source.hpp"
#include "language/cell_builder.hpp"

namespace slp {

// Names given slots in the order first met: the variables of a run or of a REPL session, and its
// tasks. The checks bind each variable's and each task's name to its slot (grammar/ast.hpp
// Binding), so that the run keeps their values and definitions by slot. Lower-case keys.
class NameSlots {
 public:
  // The key's slot, a new one (the next) when it has none.
  std::uint32_t slot(const std::string& key);
  const std::vector<std::string>& keys() const { return keys_; }
  std::size_t size() const { return keys_.size(); }
  // How many times slot() has searched for a key (the evaluator's test that a checked program runs
  // without looking its variables and tasks up, tests/language/session_test.cpp).
  std::size_t lookups() const { return lookups_; }
  void clear() {
    keys_.clear();
    slots_.clear();
  }

 private:
  std::vector<std::string> keys_;
  std::unordered_map<std::string, std::uint32_t> slots_;
  std::size_t lookups_ = 0;
};

// What an earlier part of a session has defined (the REPL), and what the check is asked for.
struct CheckContext {
  // The variables with a value and the tasks defined: lower-case keys.
  std::vector<std::string> variables;
  std::vector<std::string> tasks;
  const SourceMap* sources = nullptr;  // the program's text, for a constant quoted as written
  // The slots the checks bind variables and tasks to so far (a session's); the program's names
  // are added to them (CheckResult).
  NameSlots variable_slots;
  NameSlots task_slots;
  // List every use of a state the state file lacks (CheckResult::unknown_states).
  bool list_unknown_states = false;
};

// What a check found besides its diagnostics.
struct CheckResult {
  // CheckContext's slots, grown by the names the program adds.
  NameSlots variable_slots;
  NameSlots task_slots;
  // The states the program's TEACH and DEFINE create that the state table has no slot for yet, in
  // the order of the slots the checks bound them to (from the table's slot_count() on). The
  // caller reserves them (StateTable::reserve, in this order) before the program runs.
  std::vector<std::string> reserved_states;
  // With CheckContext::list_unknown_states: every use of a state the state file lacks (and the
  // program does not teach), in the order of the walk, repeats included (`slp define states`).
  std::vector<const Name*> unknown_states;
};

// Appends the errors and warnings of `program` to `diagnostics`. Names of the cell are checked
// only against the parts of `cell` that are present (no task file: actuators and sensors are not
// checked; no state file: states are not).
CheckResult check_names(const Program& program, const CellDefinitions& cell,
                        std::vector<Diagnostic>& diagnostics, CheckContext context = {});

}  // namespace slp
