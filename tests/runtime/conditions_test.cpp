#include "runtime/conditions.hpp"

#include <catch2/catch.hpp>

namespace slp {

TEST_CASE("unit corrections along different axes are orthogonal, along the same one not", "[conditions]") {
  const Vector6 x{1, 0, 0, 0, 0, 0}, y{0, 1, 0, 0, 0, 0}, minus_x{-1, 0, 0, 0, 0, 0},
      oblique{0.6, 0.8, 0, 0, 0, 0};
  const Vector6 turn_x{0, 0, 0, 1, 0, 0};
  CHECK(pairwise_orthogonal(std::vector<Vector6>{x, y, turn_x}));
  CHECK_FALSE(pairwise_orthogonal(std::vector<Vector6>{x, minus_x}));
  CHECK_FALSE(pairwise_orthogonal(std::vector<Vector6>{y, turn_x, oblique}));
  CHECK(pairwise_orthogonal(std::vector<Vector6>{x}));
  CHECK(touched_components(Vector6{0.6, 1e-12, 0, -2, 0, 0}) == Vector6{1, 0, 0, 1, 0, 0});
}

TEST_CASE("two boxes that overlap meet at the midpoint of their centres", "[conditions]") {
  const Vector6 A{0.1, 1, 1, 1, 1, 1};
  const Vector6 x{1, 0, 0, 0, 0, 0};
  const std::vector<Vector6> moves{{0.5, 0, 0, 0, 0, 0}, {0.65, 0, 0, 0, 0, 0}};
  const BoxIntersection box = intersect_tolerance_boxes(moves, std::vector<Vector6>{x, x}, A);
  CHECK(box.meets);
  CHECK(box.centre[0] == Approx(0.575));
  CHECK(box.centre.tail<5>().isZero());
}

TEST_CASE("boxes further apart than twice the tolerance do not meet, naming the component", "[conditions]") {
  const Vector6 A{0.1, 1, 1, 1, 1, 1};
  const Vector6 xy{1, 1, 0, 0, 0, 0};
  // |X₁ − X₂| / A = 0.3 / 0.1 = 3 ≥ 2 in x; y would meet.
  const std::vector<Vector6> moves{{0.8, 0.5, 0, 0, 0, 0}, {0.5, 0.2, 0, 0, 0, 0}, {0.6, 0.4, 0, 0, 0, 0}};
  const BoxIntersection box = intersect_tolerance_boxes(moves, std::vector<Vector6>{xy, xy, xy}, A);
  CHECK_FALSE(box.meets);
  CHECK(box.component == 0);
  CHECK(box.lowest == 1);
  CHECK(box.highest == 0);
  CHECK(box.spread == Approx(0.3));
  CHECK(box.centre.isZero());
}

TEST_CASE("three boxes meet at the centre of their common part", "[conditions]") {
  const Vector6 A = Vector6::Constant(0.5);
  const Vector6 x{1, 0, 0, 0, 0, 0};
  const std::vector<Vector6> moves{{0.2, 0, 0, 0, 0, 0}, {0.9, 0, 0, 0, 0, 0}, {0.5, 0, 0, 0, 0, 0}};
  const BoxIntersection box = intersect_tolerance_boxes(moves, std::vector<Vector6>{x, x, x}, A);
  REQUIRE(box.meets);
  // [0.4, 0.7] is common to [−0.3, 0.7], [0.4, 1.4] and [0, 1]: its centre is (max + min) / 2.
  CHECK(box.centre[0] == Approx(0.55));
}

TEST_CASE("a component only one condition constrains goes where that condition asks", "[conditions]") {
  const Vector6 A{0.1, 0.1, 0.1, 0, 0, 0};
  const std::vector<Vector6> moves{{0.5, 0, 0, 0, 0, 0}, {0.55, 3, 0, 0, 0, 0}};
  const std::vector<Vector6> touched{{1, 0, 0, 0, 0, 0}, {1, 1, 0, 0, 0, 0}};
  const BoxIntersection box = intersect_tolerance_boxes(moves, touched, A);
  REQUIRE(box.meets);
  CHECK(box.centre[0] == Approx(0.525));
  CHECK(box.centre[1] == 3);
  // With zero tolerance, boxes of zero width meet only where they coincide.
  const std::vector<Vector6> same{{0.5, 0, 0, 0, 0, 0}, {0.5, 0, 0, 0, 0, 0}};
  CHECK(intersect_tolerance_boxes(same, std::vector<Vector6>{touched[0], touched[0]}, Vector6::Zero()).meets);
}

}  // namespace slp
