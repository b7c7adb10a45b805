#include "interpreter/suggest.hpp"

#include <catch2/catch.hpp>

namespace slp {

TEST_CASE("edit distance counts insertions, deletions, substitutions and swaps", "[suggest]") {
  CHECK(edit_distance("puma", "puma") == 0);
  CHECK(edit_distance("PUMA", "puma") == 0);
  CHECK(edit_distance("pumo", "puma") == 1);
  CHECK(edit_distance("pmua", "puma") == 1);
  CHECK(edit_distance("pum", "puma") == 1);
  CHECK(edit_distance("", "abc") == 3);
  CHECK(edit_distance("camera", "force") == 6);
}

TEST_CASE("the nearest defined name is suggested only when it is close", "[suggest]") {
  const std::vector<std::string> actuators = {"puma", "table"};
  CHECK(nearest_name("pumo", actuators) == "puma");
  CHECK(nearest_name("tabel", actuators) == "table");
  CHECK_FALSE(nearest_name("gripper", actuators).has_value());
  CHECK_FALSE(nearest_name("x", {}).has_value());
  CHECK_FALSE(nearest_name("y", {"x"}).has_value());
  CHECK(nearest_name("pum", actuators) == "puma");
}

}  // namespace slp
