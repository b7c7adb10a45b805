#include "language/faults.hpp"

#include <fmt/format.h>

#include "runtime/device.hpp"
#include "runtime/digital_io.hpp"
#include "runtime/engine.hpp"
#include "runtime/stop_request.hpp"

namespace slp {

std::optional<FaultKind> catchable_kind(const std::exception_ptr& fault) {
  try {
    std::rethrow_exception(fault);
  } catch (const StopError&) {
    return std::nullopt;
  } catch (const ServoError& e) {
    switch (e.kind()) {
      case ServoError::Kind::not_converged:
        return FaultKind::servo;
      case ServoError::Kind::conflicting_conditions:
        return FaultKind::conflict;
      case ServoError::Kind::guard_not_met:
        return FaultKind::guard;
      case ServoError::Kind::safety_level:
        return FaultKind::safety;
      case ServoError::Kind::search_not_found:
        return FaultKind::search;
      default:
        return std::nullopt;
    }
  } catch (const DeviceError& e) {
    return e.fault().kind == DeviceFault::Kind::range ? FaultKind::reading : FaultKind::device;
  } catch (const IoTimeoutError&) {
    return FaultKind::timeout;
  } catch (...) {
    return std::nullopt;
  }
}

std::string message_of(const std::exception_ptr& fault) {
  try {
    std::rethrow_exception(fault);
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return {};
  }
}

Diagnostic stop_diagnostic(const SourceRange& where, const StopError& e) {
  Diagnostic d = make_error(where, e.what());
  if (e.emergency()) {
    // A second signal (docs/repl.md): say what it did and what undoes it.
    d.notes.push_back(make_note(where,
                                "a second signal: an emergency stop (command 13) was sent to every "
                                "actuator; each moves again only after `INITIALIZE` (language.md)"));
  }
  return d;
}

void add_emergency_stop_hint(const std::exception& e, Diagnostic& d) {
  const auto* device = dynamic_cast<const DeviceError*>(&e);
  if (!device || device->fault().kind != DeviceFault::Kind::actuator_code ||
      device->fault().code != device_code::stopped) {
    return;
  }
  d.notes.push_back(
      make_note(d.range, fmt::format("an emergency stop holds `{0}`: `INITIALIZE {0}` lets it move again",
                                     device->fault().device)));
}

}  // namespace slp
