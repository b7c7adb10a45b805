#include "language/resolution.hpp"

#include <algorithm>

namespace slp {

void Bindings::add(const Bindings& later) {
  if (bindings_.empty()) {
    *this = later;
    return;
  }
  if (later.first_ < first_) return;  // ids only grow within a session
  const std::size_t end = std::size_t{later.first_ - first_} + later.bindings_.size();
  if (end > bindings_.size()) bindings_.resize(end);
  std::copy(later.bindings_.begin(), later.bindings_.end(),
            bindings_.begin() + static_cast<std::ptrdiff_t>(later.first_ - first_));
}

std::uint32_t NameSlots::slot(const std::string& key) {
  ++lookups_;
  const auto [it, added] = slots_.try_emplace(key, static_cast<std::uint32_t>(keys_.size()));
  if (added) keys_.push_back(key);
  return it->second;
}

}  // namespace slp
