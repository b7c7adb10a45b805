#pragma once
// Items looked up by name, ignoring case (language.md: names are case-insensitive), kept in the
// order of definition with their names spelled as first defined.

#include <algorithm>
#include <cstddef>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>

#include <fmt/format.h>

#include "names/names.hpp"
#include "runtime/definition_error.hpp"

namespace slp {

// T has `const std::string& name() const`. References to items stay valid as items are added.
template <class T>
class NamedTable {
 public:
  explicit NamedTable(DefinitionKind kind) : kind_(kind) {}

  // Throws DefinitionError when the name (ignoring case) is already defined.
  T& add(T item) {
    std::string key = fold_case(item.name());
    if (const auto found = index_.find(key); found != index_.end()) {
      const std::string& first = items_[found->second].name();
      throw DefinitionError(
          kind_, item.name(),
          fmt::format("{} `{}` is defined twice (first as `{}`)", to_string(kind_), item.name(), first));
    }
    index_.emplace(std::move(key), items_.size());
    items_.push_back(std::move(item));
    // An item that keeps its place (Actuator, Sensor) is told it: the engine's slot of it.
    if constexpr (requires(T & t) { t.set_slot(std::size_t{}); }) items_.back().set_slot(items_.size() - 1);
    return items_.back();
  }

  // nullptr when no item has that name.
  T* find(std::string_view name) { return const_cast<T*>(std::as_const(*this).find(name)); }
  const T* find(std::string_view name) const {
    ++lookups_;
    // Most names looked up are keys already (a program's names are lowered once, when parsed):
    // those are looked up as they are, without a lower-case copy.
    const bool lower = std::all_of(name.begin(), name.end(), [](char c) { return fold_letter(c) == c; });
    const auto found = lower ? index_.find(name) : index_.find(fold_case(name));
    return found == index_.end() ? nullptr : &items_[found->second];
  }

  // The position of the item with that name (in the order of definition), none when no item has it.
  std::optional<std::size_t> index_of(std::string_view name) const {
    const T* item = find(name);
    if (item == nullptr) return std::nullopt;
    return index_.find(fold_case(item->name()))->second;
  }
  // The item at a position index_of gave; `index` < size().
  const T& at(std::size_t index) const { return items_[index]; }
  T& at_mutable(std::size_t index) { return items_[index]; }

  // How many times find() (or index_of) has looked a name up: the evaluator's test that a checked
  // program is run without looking its names up (tests/language/session_test.cpp).
  std::size_t lookups() const { return lookups_; }

  std::size_t size() const { return items_.size(); }
  bool empty() const { return items_.empty(); }
  auto begin() { return items_.begin(); }
  auto end() { return items_.end(); }
  auto begin() const { return items_.begin(); }
  auto end() const { return items_.end(); }

 private:
  DefinitionKind kind_;
  std::deque<T> items_;
  // Transparent, so that a std::string_view is looked up without making a std::string of it.
  struct KeyHash {
    using is_transparent = void;
    std::size_t operator()(std::string_view key) const { return std::hash<std::string_view>{}(key); }
  };
  std::unordered_map<std::string, std::size_t, KeyHash, std::equal_to<>> index_;
  mutable std::size_t lookups_ = 0;
};

}  // namespace slp
