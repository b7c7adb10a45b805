#include "runtime/actuator.hpp"

#include <catch2/catch.hpp>

namespace slp {

TEST_CASE("an actuator's initial noise is repeatability²/3 + resolution²/12 per component", "[actuator]") {
  const Actuator puma("puma", 80, {0.2, 0.01}, {0.1, 0.005});
  const Vector6 noise = puma.initial_noise();
  const double translational = 0.1 * 0.1 / 3 + 0.2 * 0.2 / 12;
  const double rotational = 0.005 * 0.005 / 3 + 0.01 * 0.01 / 12;
  for (int i = 0; i < 3; ++i) CHECK(noise[i] == Approx(translational));
  for (int i = 3; i < 6; ++i) CHECK(noise[i] == Approx(rotational));
  CHECK(translational == Approx(0.0066667).epsilon(1e-4));
  CHECK(puma.resolution().six() == Vector6{0.2, 0.2, 0.2, 0.01, 0.01, 0.01});
  CHECK(puma.repeatability().six() == Vector6{0.1, 0.1, 0.1, 0.005, 0.005, 0.005});
}

TEST_CASE("negative resolutions and repeatabilities are rejected naming the actuator", "[actuator]") {
  CHECK_THROWS_WITH(Actuator("puma", 80, {-0.2, 0.01}, {0.1, 0.005}),
                    "actuator `puma`: translational resolution is -0.2 mm; resolutions cannot be negative");
  CHECK_THROWS_WITH(
      Actuator("table", 82, {0, -0.1}, {0, 0.01}),
      "actuator `table`: rotational resolution is -0.1 degrees; resolutions cannot be negative");
  CHECK_THROWS_WITH(
      Actuator("puma", 80, {0.2, 0.01}, {0.1, -0.005}),
      "actuator `puma`: rotational repeatability is -0.005 degrees; repeatabilities cannot be negative");
  CHECK_THROWS_WITH(Actuator("puma", 256, {0.2, 0.01}, {0.1, 0.005}),
                    "actuator `puma`: bus address 256 is outside 0 to 255");
}

}  // namespace slp
