#include "runtime/vector6.hpp"

namespace slp {

int component_index(std::string_view name) {
  for (std::size_t i = 0; i < component_names.size(); ++i) {
    if (component_names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace slp
