// Engine::search (engine.hpp, search.cpp; language.md *SEARCH*) on the simulated line cell: the
// camera `cam` on `arm` reads its edge 10 px per mm along x, within 1 to 255 (12.7 mm either way
// of the part), so a part more than that off the state's estimate is lost there.
#include <span>

#include <catch2/catch.hpp>

#include "engine_test_support.hpp"

namespace slp {

using test::SimulatedRun;

namespace {

// A noise-free line cell whose state P lies `offset_x` mm along x from its estimate, and a search
// around P for the camera's edge.
struct SearchRun {
  SimulatedRun run;
  SearchReading edge;
  SearchRequest request;

  SearchRun(double offset_x, SearchPattern pattern, double radius_mm, double step_mm) {
    run.make_noiseless();
    run.cell.simulate_offset("P", Vector6{offset_x, 0, 0, 0, 0, 0});
    edge = {&run.cam(), 0};
    request.pattern = pattern;
    request.radius_mm = radius_mm;
    request.step_mm = step_mm;
    request.attributes = std::span(&edge, 1);
  }
  SearchOutcome search() { return run.engine.search(run.arm(), run.P(), request); }
};

}  // namespace

TEST_CASE("a spiral search finds a lost part at the first point within reach and moves the state there",
          "[engine][search]") {
  SearchRun search(30, SearchPattern::spiral, 20, 5);
  SimulatedRun& run = search.run;
  const SearchOutcome found = search.search();
  // Rings 0 to 3 (49 points) reach x = 115 at most, 15 mm short; ring 4 starts at (+20, −15).
  CHECK(found.points == 50);
  CHECK(found.offset.translation == Eigen::Vector3d(20, -15, 0));
  CHECK(run.P().estimate() == Pose(120, -15, 50, 0, 0, 0));
  CHECK(run.engine.current_pose(run.arm()) == Pose(120, -15, 50, 0, 0, 0));
  CHECK(run.engine.last_state(run.arm()) == &run.P());
  CHECK(run.engine.read(run.cam(), 0) == 28);  // 10 mm off: 128 − 100, back in range
}

TEST_CASE("a search looks at the state first, and a raster found there moves nothing", "[engine][search]") {
  SearchRun search(8, SearchPattern::raster, 5, 5);
  SimulatedRun& run = search.run;
  const SearchOutcome found = search.search();
  CHECK(found.points == 1);
  CHECK(found.offset == Correction());
  CHECK(run.P().estimate() == Pose(100, 0, 50, 0, 0, 0));
}

TEST_CASE("the UNTIL test must hold too, and a reading out of range in it means not there",
          "[engine][search]") {
  SearchRun search(8, SearchPattern::raster, 10, 5);
  SimulatedRun& run = search.run;
  SearchRequest& request = search.request;
  int asked = 0;
  request.until = [&](std::span<const SearchPointReading> point) {
    ++asked;
    // The point's reading of the FOR attribute's sensor is handed over, one reply per sensor.
    CHECK(point.size() == 1);
    CHECK(point[0].sensor == &run.cam());
    CHECK(point[0].reply != nullptr);
    return run.engine.read(run.cam(), 0) > 100;  // within 2.7 mm: x = 110 only
  };
  const SearchOutcome found = search.search();
  // The centre (x = 100 reads 48), then the raster's first row from (−10, −10): x = 90 and 95 are
  // lost, 100 reads 48 and 105 98, and 110, the row's last point, 148.
  CHECK(found.offset.translation == Eigen::Vector3d(10, -10, 0));
  CHECK(found.points == 6);
  CHECK(asked == 4);  // at the centre and at x = 100, 105, 110; not where the edge is lost
}

TEST_CASE("a search that finds nothing is the fault search_not_found, the state unchanged",
          "[engine][search]") {
  SearchRun search(40, SearchPattern::spiral, 10, 5);
  SimulatedRun& run = search.run;
  SearchRequest& request = search.request;
  request.looked_for = "`edge OF cam` in range";
  try {
    search.search();
    FAIL("no fault");
  } catch (const ServoError& e) {
    CHECK(e.kind() == ServoError::Kind::search_not_found);
    CHECK(e.controlled());
    CHECK(
        std::string(e.what()) ==
        "search of `arm` around `P` in a spiral within 10 mm in steps of 5 mm did not find `edge OF cam` in "
        "range at any of its 25 points; it stopped at (110, -10, 50, 0, 0, 0)");
  }
  CHECK(run.P().estimate() == Pose(100, 0, 50, 0, 0, 0));
}

TEST_CASE("a search with bounds it cannot search is an invalid request", "[engine][search]") {
  SearchRun search(0, SearchPattern::spiral, 100, 0.5);
  try {
    search.search();
    FAIL("no fault");
  } catch (const ServoError& e) {
    CHECK(e.kind() == ServoError::Kind::invalid_request);
    CHECK_THAT(e.what(), Catch::Contains("at most 10000 points"));
  }
}

}  // namespace slp
