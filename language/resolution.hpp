#pragma once
// What the resolver (language/name_resolver.hpp) is given and what it gives back, apart from the
// tree it reads, which stays const (jlox's Resolver and its side table): the slots of a run's or
// a session's variables and tasks, and a table of what every name of a program was bound to, by
// the id the parser gave the name (grammar/ast.hpp, Name::id). The evaluator, the language server
// and the tests read the table; nothing writes into the tree.

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "grammar/ast.hpp"
#include "grammar/source.hpp"

namespace slp {

// What the checks resolved a name to, plain integers so that the table knows nothing of the runtime:
// - actuator, sensor: its index in the installed task's tables; attribute: its index among its
//   sensor's; io_channel: the channel's index among the task's I/O lines; io_device: an I/O
//   device (SIMULATE FAILURE), index 0. `table` is the stamp of the task (runtime
//   InstalledTask::stamp()).
// - state: its slot in the state table whose stamp `table` is (runtime StateTable::slot_of; a
//   state the program teaches has a slot before it exists).
// - component: x, y, z, o, a, t (0 to 5) of `x OF state` or `x OF actuator`.
// - variable: its slot among the variables of the run or session; builtin: `cycle` (0), `ON` (1),
//   `OFF` (2); task: its slot among the tasks. `table` 0.
// `none`: not resolved (no task or state file, or not a name of the cell); the evaluator then looks
// the name up, and says so when it is unknown.
struct Binding {
  enum class Kind : std::uint8_t {
    none,
    actuator,
    sensor,
    attribute,
    io_channel,
    io_device,
    state,
    component,
    variable,
    builtin,
    task
  };
  Kind kind = Kind::none;
  std::uint32_t index = 0;
  std::uint64_t table = 0;
};

// The bindings of the names whose ids lie in [first, first + size): one program's (a check's
// result), or every chunk's of a REPL session (each chunk's ids follow the last one's, so a task
// of an earlier chunk that a later one performs reads the bindings it was checked with). A name
// outside the table, or never bound, reads as `none`.
class Bindings {
 public:
  Bindings() = default;
  // A table for the names of `program`, none of them bound yet.
  explicit Bindings(const Program& program)
      : first_(program.first_name_id), bindings_(program.end_name_id - program.first_name_id) {}

  const Binding& operator[](const Name& name) const {
    static const Binding none;
    const std::uint32_t at = name.id - first_;  // wraps for an id below `first_`
    return name.id >= first_ && at < bindings_.size() ? bindings_[at] : none;
  }
  void bind(const Name& name, Binding binding) {
    if (name.id < first_) return;  // not a name of this table's program (none is bound so)
    const std::uint32_t at = name.id - first_;
    if (at >= bindings_.size()) bindings_.resize(at + 1);
    bindings_[at] = binding;
  }
  // Takes in the bindings of a later table (a REPL chunk's), whose ids follow this one's.
  void add(const Bindings& later);
  void clear() {
    first_ = 0;
    bindings_.clear();
  }

 private:
  std::uint32_t first_ = 0;
  std::vector<Binding> bindings_;
};

// Names given slots in the order first met: the variables of a run or of a REPL session, and its
// tasks. The checks bind each variable's and each task's name to its slot (Binding), so that the
// run keeps their values and definitions by slot. Lower-case keys.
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
  // List every name bound (CheckResult::bound_names): the language server's.
  bool list_names = false;
};

}  // namespace slp
