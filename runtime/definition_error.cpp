#include "runtime/definition_error.hpp"

namespace slp {

std::string_view to_string(DefinitionKind kind) {
  switch (kind) {
    case DefinitionKind::sensor:
      return "sensor";
    case DefinitionKind::attribute:
      return "attribute";
    case DefinitionKind::actuator:
      return "actuator";
    case DefinitionKind::relationship:
      return "relationship";
    case DefinitionKind::state:
      return "state";
    case DefinitionKind::position:
      return "position";
    case DefinitionKind::task:
      return "installed task";
    case DefinitionKind::io_channel:
      return "I/O channel";
  }
  return "definition";
}

}  // namespace slp
