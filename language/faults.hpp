#pragma once
// The faults of a run: those a TRY can catch (language.md, *TRY*: the faults of the cell, a servo
// that does not converge, a device, a reading out of range, a safety level, a search, an I/O
// time-out; not the program's own errors, ABORT or a stop), and how a stop or a fault that ends
// the run is reported.

#include <exception>
#include <optional>
#include <string>

#include "grammar/ast.hpp"
#include "grammar/diagnostic.hpp"
#include "runtime/stop_request.hpp"

namespace slp {

// The kind of `fault` as an ON handler names it; none when no TRY catches it.
std::optional<FaultKind> catchable_kind(const std::exception_ptr& fault);

// What `fault` says (its what()), empty when it is no std::exception.
std::string message_of(const std::exception_ptr& fault);

// A stop's error at `where`; an emergency one says what it did.
Diagnostic stop_diagnostic(const SourceRange& where, const StopError& e);

// A motion refused with code 6 (stopped by an emergency stop) gets the way out as a note.
void add_emergency_stop_hint(const std::exception& e, Diagnostic& d);

}  // namespace slp
