#include "runtime/vector6.hpp"

#include <catch2/catch.hpp>

namespace slp {

TEST_CASE("components are named x y z o a t in that order", "[vector6]") {
  CHECK(component_index("x") == 0);
  CHECK(component_index("a") == 4);
  CHECK(component_index("t") == 5);
  CHECK(component_index("q") == -1);
}

}  // namespace slp
