#include "runtime/confidence.hpp"

#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

namespace slp {

TEST_CASE("within_probability is the normal's mass within the band", "[confidence]") {
  // Φ(1.959964) − Φ(−1.959964) = 0.95.
  CHECK(within_probability(0.0, 1.0, 1.959964) == Approx(0.95).epsilon(1e-6));
  // A mean at the band's edge: half the mass is inside, less what lies beyond the far edge.
  CHECK(within_probability(1.0, 0.1, 1.0) == Approx(0.5).epsilon(1e-9));
  // Symmetric in the mean.
  CHECK(within_probability(0.3, 0.2, 0.5) == Approx(within_probability(-0.3, 0.2, 0.5)));
  // Far outside: nothing (and no cancellation below zero).
  CHECK(within_probability(10.0, 0.1, 0.1) >= 0.0);
  CHECK(within_probability(10.0, 0.1, 0.1) < 1e-300);
  // Exact knowledge: inside or not.
  CHECK(within_probability(0.05, 0.0, 0.1) == 1.0);
  CHECK(within_probability(0.15, 0.0, 0.1) == 0.0);
  CHECK(within_probability(0.0, 1.0, 0.0) == 0.0);  // no tolerance: never within
}

TEST_CASE("two_sided_quantile inverts within_probability", "[confidence]") {
  CHECK(two_sided_quantile(0.95) == Approx(1.959964).epsilon(1e-6));
  CHECK(two_sided_quantile(0.99) == Approx(2.575829).epsilon(1e-6));
  CHECK(two_sided_quantile(0.9) == Approx(1.644854).epsilon(1e-6));  // the one-sided 95 %
  for (const double c : {0.5, 0.8, 0.999})
    CHECK(within_probability(0.0, 1.0, two_sided_quantile(c)) == Approx(c));
}

TEST_CASE("channel_tolerance is the tightest component along the unit correction", "[confidence]") {
  // A turn about a pivot: 1 degree in o swings the origin 0.26 mm in y.
  Vector6 unit, touched, tolerance;
  unit << 0, 0.26, 0, 1, 0, 0;
  touched << 0, 1, 0, 1, 0, 0;
  tolerance << 0.1, 1, 1, 1, 1, 1;
  CHECK(channel_tolerance(unit, touched, tolerance) == Approx(1.0));
  tolerance[1] = 0.1;
  CHECK(channel_tolerance(unit, touched, tolerance) == Approx(0.1 / 0.26));
  tolerance[3] = 0.0;
  CHECK(channel_tolerance(unit, touched, tolerance) == 0.0);  // a zero tolerance: no confidence
  CHECK(std::isinf(channel_tolerance(unit, Vector6::Zero(), tolerance)));
}

TEST_CASE("fixed_sample_readings is (z σ / A)²", "[confidence]") {
  // The lay-up camera: 0.1075 mm² against START's 0.1 mm at 95 %: 41.3 readings.
  CHECK(fixed_sample_readings(0.1075, 0.1, 0.95) == Approx(1.959964 * 1.959964 * 10.75).epsilon(1e-6));
  CHECK(fixed_sample_readings(0.0, 0.1, 0.95) == 0.0);
  CHECK(std::isinf(fixed_sample_readings(0.1, 0.0, 0.95)));
}

}  // namespace slp
