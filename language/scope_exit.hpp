#pragma once
// Undoing, when a scope ends, what the scope changed for its own time: a flag set while a test
// runs, a frame pushed while a handler or a PERFORM runs. The scope's end is every way out of it,
// an exception included. One helper for all of them instead of a struct with a destructor each
// (the C++ library fundamentals TS's scope_exit).

#include <utility>

namespace slp {

template <class Undo>
class [[nodiscard]] ScopeExit {
 public:
  explicit ScopeExit(Undo undo) : undo_(std::move(undo)) {}
  ~ScopeExit() { undo_(); }
  ScopeExit(const ScopeExit&) = delete;
  ScopeExit& operator=(const ScopeExit&) = delete;

 private:
  Undo undo_;
};

}  // namespace slp
