#include "runtime/clock.hpp"

#include <catch2/catch.hpp>

namespace slp {

TEST_CASE("a feedback iteration costs 0.4 s by default", "[clock]") {
  SimulatedClock clock;
  CHECK(clock.now_s() == 0.0);
  clock.advance_reading();
  CHECK(clock.now_s() == Approx(0.1));
  clock.advance_move();
  CHECK(clock.now_s() == Approx(0.4));
}

TEST_CASE("a motion costs its length over the speed, the slower of translation and rotation", "[clock]") {
  const SimulatedClock clock;
  CHECK(clock.motion_time_s(500, 0, 100) == Approx(1.0));  // 500 mm/s at 100 %
  CHECK(clock.motion_time_s(500, 0, 50) == Approx(2.0));
  CHECK(clock.motion_time_s(0, 90, 100) == Approx(1.0));   // 90 °/s at 100 %
  CHECK(clock.motion_time_s(50, 45, 100) == Approx(0.5));  // the turn is the slower
  CHECK(clock.motion_time_s(250, 9, 10) == Approx(5.0));   // the translation is the slower
  CHECK(clock.motion_time_s(0, 0, 1) == 0.0);
}

TEST_CASE("clock costs are options", "[clock]") {
  SimulatedClock clock(ClockCosts{0.05, 0.2, 1000.0, 180.0});
  clock.advance_reading();
  clock.advance_move();
  CHECK(clock.now_s() == Approx(0.25));
  clock.advance_motion(1000, 90, 100);
  CHECK(clock.now_s() == Approx(1.25));
  clock.advance(2.0);
  clock.advance(-1.0);
  CHECK(clock.now_s() == Approx(3.25));
}

}  // namespace slp
