#include "runtime/search_pattern.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <utility>

#include <catch2/catch.hpp>

namespace slp {
namespace {

// The points as whole multiples of the step, for exact comparisons.
std::vector<std::pair<int, int>> grid(const std::vector<Eigen::Vector2d>& points, double step) {
  std::vector<std::pair<int, int>> cells;
  for (const Eigen::Vector2d& p : points) {
    cells.emplace_back(static_cast<int>(std::lround(p.x() / step)),
                       static_cast<int>(std::lround(p.y() / step)));
  }
  return cells;
}

}  // namespace

TEST_CASE("the spiral's first ring goes right, up, left, down around the centre", "[search]") {
  const auto cells = grid(search_points(SearchPattern::spiral, 2.0, 2.0), 2.0);
  const std::vector<std::pair<int, int>> expected{{0, 0},  {1, 0},   {1, 1},  {0, 1}, {-1, 1},
                                                  {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};
  CHECK(cells == expected);
}

TEST_CASE("the raster sweeps rows from the corner, each the other way", "[search]") {
  const auto cells = grid(search_points(SearchPattern::raster, 1.0, 1.0), 1.0);
  const std::vector<std::pair<int, int>> expected{{-1, -1}, {0, -1}, {1, -1}, {1, 0}, {0, 0},
                                                  {-1, 0},  {-1, 1}, {0, 1},  {1, 1}};
  CHECK(cells == expected);
}

TEST_CASE("both patterns visit every point of the square once, one step apart", "[search]") {
  for (const SearchPattern pattern : {SearchPattern::spiral, SearchPattern::raster}) {
    for (const auto& [radius, step] :
         {std::pair{10.0, 2.0}, std::pair{11.0, 2.0}, std::pair{3.0, 0.1}, std::pair{5.0, 5.0}}) {
      INFO(search_pattern_name(pattern) << " within " << radius << " step " << step);
      const auto points = search_points(pattern, radius, step);
      const int n = static_cast<int>(std::floor(radius / step + 1e-9));
      const std::size_t side = static_cast<std::size_t>(2 * n + 1);
      REQUIRE(points.size() == side * side);
      CHECK(double(points.size()) == search_point_count(radius, step));
      const auto cells = grid(points, step);
      CHECK(std::set<std::pair<int, int>>(cells.begin(), cells.end()).size() == points.size());
      for (std::size_t i = 0; i < points.size(); ++i) {
        CHECK(std::abs(points[i].x()) <= radius + 1e-9);
        CHECK(std::abs(points[i].y()) <= radius + 1e-9);
        if (i > 0) CHECK((points[i] - points[i - 1]).norm() == Approx(step));
      }
    }
  }
}

TEST_CASE("the spiral visits the rings in order: nearer points first", "[search]") {
  const auto cells = grid(search_points(SearchPattern::spiral, 4.0, 1.0), 1.0);
  int ring = 0;
  for (const auto& [x, y] : cells) {
    const int r = std::max(std::abs(x), std::abs(y));
    CHECK(r >= ring);
    ring = r;
  }
  CHECK(ring == 4);
}

TEST_CASE("a search's bounds: positive, the step within the bound, at most 10000 points", "[search]") {
  CHECK_FALSE(search_bounds_problem(10, 1));
  CHECK(search_bounds_problem(0, 1) ==
        "the bound of a search (WITHIN) must be a positive number of mm, not 0");
  CHECK(search_bounds_problem(10, -1) == "the step of a search must be a positive number of mm, not -1");
  CHECK(search_bounds_problem(1, 2) ==
        "the step of a search (2 mm) must be at most its bound (1 mm): it would visit the state alone");
  CHECK_FALSE(search_bounds_problem(49, 1));  // 99² = 9801 points
  CHECK(search_bounds_problem(50, 1) ==
        "a search visits at most 10000 points; this one would visit 10201 (within 50 mm in steps of 1 mm)");
  CHECK(search_bounds_problem(1e300, 1e-300).has_value());
  CHECK(search_bounds_problem(std::nan(""), 1).has_value());
  CHECK_THROWS_AS(search_points(SearchPattern::spiral, 50, 1), std::invalid_argument);
}

TEST_CASE("without finds the remembering order is the pattern's", "[search]") {
  const auto points = search_points(SearchPattern::spiral, 10.0, 5.0);
  CHECK(remembered_order(points, Eigen::Vector2d(300, 200), {}, 5.0) == points);
}

TEST_CASE("the remembering order looks first where the part was found, the centre still first", "[search]") {
  const auto points = search_points(SearchPattern::spiral, 10.0, 5.0);
  const std::vector<Eigen::Vector2d> finds{{310, 195}};  // the point (10, -5) of a search around (300, 200)
  const auto cells = grid(remembered_order(points, Eigen::Vector2d(300, 200), finds, 5.0), 5.0);
  REQUIRE(cells.size() == points.size());
  CHECK(cells[0] == std::pair{0, 0});
  CHECK(cells[1] == std::pair{2, -1});
  // Then its neighbours one step away (a kernel of the step's width), nearest first.
  CHECK((cells[2] == std::pair{1, -1} || cells[2] == std::pair{2, 0} || cells[2] == std::pair{2, -2}));
  // The points no find is near keep the spiral's order: (−2, 2) before (−2, 1) before (−2, 0).
  const auto at = [&](std::pair<int, int> c) {
    return std::find(cells.begin(), cells.end(), c) - cells.begin();
  };
  CHECK(at({-2, 2}) < at({-2, 1}));
  CHECK(at({-2, 1}) < at({-2, 0}));
}

TEST_CASE("a newer find counts more than an older one", "[search]") {
  const auto points = search_points(SearchPattern::spiral, 10.0, 5.0);
  const std::vector<Eigen::Vector2d> finds{{290, 200}, {310, 200}};  // oldest first
  const auto cells = grid(remembered_order(points, Eigen::Vector2d(300, 200), finds, 5.0), 5.0);
  CHECK(cells[1] == std::pair{2, 0});
  CHECK(cells[2] == std::pair{-2, 0});
}

}  // namespace slp
