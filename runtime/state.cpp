#include "runtime/state.hpp"

#include <fmt/format.h>

#include <atomic>

#include "names/names.hpp"
#include "runtime/definition_error.hpp"

namespace slp {
namespace {

void check_non_negative(const std::string& state, const Vector6& v, const char* what, const char* rule) {
  for (std::size_t i = 0; i < 6; ++i) {
    if (!(v[i] >= 0.0)) {
      throw DefinitionError(DefinitionKind::state, state,
                            fmt::format("state `{}`: {} of component {} is {}; {}", state, what,
                                        component_names[i], v[i], rule));
    }
  }
}

}  // namespace

State::State(std::string name, const Correction& departure, const Vector6& system_noise,
             const Vector6& tolerance)
    : name_(std::move(name)), departure_(departure), system_noise_(system_noise), tolerance_(tolerance) {
  if (!departure.vector().allFinite()) {
    throw DefinitionError(
        DefinitionKind::state, name_,
        fmt::format("state `{}`: the departure vector has a component that is not a number", name_));
  }
  check_non_negative(name_, system_noise, "system noise", "a variance cannot be negative");
  check_non_negative(name_, tolerance, "tolerance", "a tolerance cannot be negative");
}

void State::teach(const Pose& X_taught) {
  taught_ = X_taught;
  estimate_ = X_taught;
  has_position_ = true;
}

Pose& State::working_copy() {
  if (!working_copy_) working_copy_ = estimate_;
  return *working_copy_;
}

void State::advance_working_copy(const Correction& index) { working_copy() = working_copy() + index; }

Correction as_offset(const Pose& X_offset) { return Correction(X_offset.vector()); }

StateTable::StateTable() {
  static std::atomic<std::uint64_t> tables_built{0};
  stamp_ = ++tables_built;
}

State& StateTable::add(State state) {
  std::size_t slot = slots_.size();
  if (!reserved_.empty()) {
    if (const auto found = reserved_.find(fold_case(state.name())); found != reserved_.end())
      slot = found->second;
  }
  state.slot_ = slot;
  State& added = states_.add(std::move(state));  // throws on a duplicate, before a slot is taken
  slot_of_position_.push_back(slot);
  if (slot == slots_.size()) {
    slots_.push_back(states_.size() - 1);
  } else {
    slots_[slot] = states_.size() - 1;
    reserved_.erase(fold_case(added.name()));
  }
  return added;
}

std::optional<std::size_t> StateTable::slot_of(std::string_view name) const {
  ++slot_lookups_;
  const std::string key = fold_case(name);
  if (const auto found = reserved_.find(key); found != reserved_.end()) return found->second;
  const auto index = states_.index_of(key);
  if (!index) return std::nullopt;
  return slot_of_position_[*index];
}

std::size_t StateTable::reserve(std::string_view name) {
  if (const auto slot = slot_of(name)) return *slot;
  slots_.push_back(empty_slot);
  reserved_.emplace(fold_case(name), slots_.size() - 1);
  return slots_.size() - 1;
}

State& StateTable::teach(std::string_view name, const Pose& X_taught) {
  State* state = states_.find(name);
  if (state == nullptr) {
    throw DefinitionError(DefinitionKind::position, std::string(name),
                          fmt::format("position of `{}`: no state `{}` is defined", name, name));
  }
  state->teach(X_taught);
  return *state;
}

}  // namespace slp
