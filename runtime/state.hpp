#pragma once
// States: the key locations of the cell (concepts.md, files.md "State parameter file" and
// "Taught positions"), with their current estimates and indexing working copies (model.md §12).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "runtime/correction.hpp"
#include "runtime/named_table.hpp"
#include "runtime/pose.hpp"
#include "runtime/vector6.hpp"

namespace slp {

// A validated state definition with its taught value and current estimate (both the origin of
// the actuator's frame until taught). The constructor throws DefinitionError naming the state.
class State {
 public:
  // departure: a correction (mm, degrees); system_noise: variances (mm², deg²); tolerance: the
  // largest acceptable error per component (mm, degrees).
  State(std::string name, const Correction& departure, const Vector6& system_noise, const Vector6& tolerance);

  const std::string& name() const { return name_; }
  // Its slot in the StateTable that holds it (StateTable::slot_of), none before it is added.
  std::size_t slot() const { return slot_; }
  const Correction& departure() const { return departure_; }
  const Vector6& system_noise() const { return system_noise_; }
  const Vector6& tolerance() const { return tolerance_; }

  // TEACH, DEFINE ... AS POSITION OF, a positions file: the taught value, which also becomes the
  // estimate.
  void teach(const Pose& X_taught);
  const Pose& taught() const { return taught_; }
  // Whether the state has a position of its own: taught, or an estimate restored from a learned
  // model. One that has none is at the origin, where nothing should be sent (language.md, MOVE).
  bool has_position() const { return has_position_; }

  // The best current estimate (changed by feed-forward, SHIFT, INDEX and long-term feedback).
  const Pose& estimate() const { return estimate_; }
  void set_estimate(const Pose& X) { estimate_ = X; }
  // The estimate a learned model holds (cli.md --resume): the state has a position from then on.
  void restore_estimate(const Pose& X) {
    estimate_ = X;
    has_position_ = true;
  }

  // NAME.INT = estimate + departure (the approach starts and the leave ends there).
  Pose intermediate() const { return estimate_ + departure_; }

  // model.md §12. The working copy of an indexed move, made from the estimate on first use.
  Pose& working_copy();
  bool is_indexing() const { return working_copy_.has_value(); }
  // After the move and its servo: X ← X + index (the offset state's coordinates as a correction).
  void advance_working_copy(const Correction& index);
  // END INDEXING: the next indexed move starts from the estimate again.
  void end_indexing() { working_copy_.reset(); }
  // What feed-forward and long-term feedback act on: the working copy while indexing, else the
  // estimate.
  Pose& current() { return working_copy_ ? *working_copy_ : estimate_; }
  const Pose& current() const { return working_copy_ ? *working_copy_ : estimate_; }

 private:
  std::string name_;
  Correction departure_;
  Vector6 system_noise_;
  Vector6 tolerance_;
  Pose taught_;
  Pose estimate_;
  bool has_position_ = false;
  std::optional<Pose> working_copy_;
  std::size_t slot_ = static_cast<std::size_t>(-1);
  friend class StateTable;
};

// An offset state's coordinates taken as a correction (model.md §12, `INDEX state BY index`).
Correction as_offset(const Pose& X_offset);

// The states of the cell, by name ignoring case, and their slots: what the checks bind a state's
// name to (grammar/ast.hpp Binding), so that a run takes its states by slot, not by name. A state
// of the file has the slot of its place in the file; a state a program's TEACH or DEFINE will
// create has a slot reserved for its name before the run (language/name_check.hpp), empty until
// the first TEACH or DEFINE of it that runs adds the state.
class StateTable {
 public:
  StateTable();

  // Throws DefinitionError on a duplicate name. A reserved name's state takes its slot.
  State& add(State state);
  // A taught position (positions file, TEACH): throws DefinitionError (kind position) when no
  // state of that name is defined.
  State& teach(std::string_view name, const Pose& X_taught);

  State* find(std::string_view name) { return states_.find(name); }
  const State* find(std::string_view name) const { return states_.find(name); }
  std::size_t size() const { return states_.size(); }
  auto begin() { return states_.begin(); }
  auto end() { return states_.end(); }
  auto begin() const { return states_.begin(); }
  auto end() const { return states_.end(); }

  // The slot of a state, or of a name reserved for one; none when it is neither. By name.
  std::optional<std::size_t> slot_of(std::string_view name) const;
  // The slot for a state the program will create, `name` not a state yet (the same slot when it
  // is reserved already).
  std::size_t reserve(std::string_view name);
  std::size_t slot_count() const { return slots_.size(); }
  // The state in `slot` (< slot_count()); null when the slot is reserved and no state has it yet.
  State* at_slot(std::size_t slot) {
    return slots_[slot] == empty_slot ? nullptr : &states_.at_mutable(slots_[slot]);
  }
  const State* at_slot(std::size_t slot) const {
    return slots_[slot] == empty_slot ? nullptr : &states_.at(slots_[slot]);
  }

  // Different for every table built (a copy keeps it): the checks' bindings of state names carry
  // the stamp of the table whose slots they are.
  std::uint64_t stamp() const { return stamp_; }
  // How many times a name was searched for (find, teach, slot_of, reserve): the evaluator's test
  // that a checked program runs without looking its states up (tests/language/session_test.cpp).
  std::size_t lookups() const { return states_.lookups() + slot_lookups_; }

 private:
  static constexpr std::size_t empty_slot = static_cast<std::size_t>(-1);
  NamedTable<State> states_{DefinitionKind::state};
  std::vector<std::size_t> slots_;                         // slot → position in states_, or empty_slot
  std::vector<std::size_t> slot_of_position_;              // position in states_ → slot
  std::unordered_map<std::string, std::size_t> reserved_;  // name key → slot, no state yet
  std::uint64_t stamp_;
  mutable std::size_t slot_lookups_ = 0;
};

}  // namespace slp
