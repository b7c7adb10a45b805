#include "runtime/fusion.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include <catch2/catch.hpp>

#include "runtime/random.hpp"

namespace slp {
namespace {

using Reading = FusedEstimate::Reading;

TEST_CASE("independent readings add their information to one estimate") {
  // Prior N(0, 4); readings 1.0 (variance 1) and 2.0 (variance 0.25): the information form gives
  // precision 1/4 + 1 + 4 = 5.25 and mean (0/4 + 1/1 + 2/0.25) / 5.25.
  FusedEstimate f;
  f.begin(0.0, 4.0, 2);
  const std::vector<Reading> readings{{0, 1.0, 1.0, 0.0, 0.0}, {1, 2.0, 0.25, 0.0, 0.0}};
  CHECK(f.read(readings) == 0);
  CHECK(f.variance() == Approx(1.0 / 5.25));
  CHECK(f.mean() == Approx(9.0 / 5.25));
  // The shares are the readings' information: 1 and 4 of 5.
  CHECK(f.share(0) == Approx(0.2));
  CHECK(f.share(1) == Approx(0.8));
  CHECK(f.total_readings() == 2);
  CHECK(FusedEstimate::combined_variance(readings) == Approx(0.2));
}

TEST_CASE("two attributes of one sensor are intersected, not counted twice") {
  // One source, two readings of variances 1 and 0.5: covariance intersection keeps the better one.
  FusedEstimate f;
  f.begin(0.0, 1e6, 1);
  const std::vector<Reading> readings{{0, 3.0, 1.0, 0.0, 0.0}, {0, 1.0, 0.5, 0.0, 0.0}};
  f.read(readings);
  CHECK(f.mean() == Approx(1.0).epsilon(1e-5));
  CHECK(f.variance() == Approx(0.5).epsilon(1e-5));
  CHECK(f.total_readings() == 1);
  CHECK(FusedEstimate::combined_variance(readings) == Approx(0.5));
}

TEST_CASE("sensors the actuator carries share its jitter once") {
  // Two carried sensors, each of variance 0.3 of which 0.2 is the arm's jitter: their own noises
  // (0.1 each) average to 0.05, the jitter stays 0.2: 0.25, not the 0.15 of independent readings.
  const std::vector<Reading> readings{{0, 0.0, 0.3, 0.2, 0.0}, {1, 0.0, 0.3, 0.2, 0.0}};
  CHECK(FusedEstimate::combined_variance(readings) == Approx(0.25));
  FusedEstimate f;
  f.begin(0.0, 1e9, 2);
  f.read(readings);
  CHECK(f.variance() == Approx(0.25).epsilon(1e-6));
  CHECK(f.share(0) == Approx(0.5));
}

TEST_CASE("a fused estimate with the jitter modelled is calibrated where counting it twice is not") {
  // The seen error is δ + a + s_i: a the arm's jitter (variance A) common to both sensors, s_i
  // their own noises. Over many trials |mean − δ| ≤ 1.96 sd must hold about 95 % of the time.
  Random random(7);
  const double A = 0.2, S1 = 0.1, S2 = 0.4;
  int within = 0, within_naive = 0;
  const int trials = 4000;
  for (int t = 0; t < trials; ++t) {
    const double delta = random.normal(0.0, 1.0);
    FusedEstimate f, naive;
    f.begin(0.0, 1.0, 2);
    naive.begin(0.0, 1.0, 2);
    for (int k = 0; k < 5; ++k) {
      const double a = random.normal(0.0, A);
      const double y1 = delta + a + random.normal(0.0, S1);
      const double y2 = delta + a + random.normal(0.0, S2);
      const std::vector<Reading> r{{0, y1, A + S1, A, 0.0}, {1, y2, A + S2, A, 0.0}};
      const std::vector<Reading> n{{0, y1, A + S1, 0.0, 0.0}, {1, y2, A + S2, 0.0, 0.0}};
      f.read(r);
      naive.read(n);
    }
    if (std::abs(f.mean() - delta) <= 1.96 * std::sqrt(f.variance())) ++within;
    if (std::abs(naive.mean() - delta) <= 1.96 * std::sqrt(naive.variance())) ++within_naive;
  }
  const double share = double(within) / trials, naive_share = double(within_naive) / trials;
  CHECK(share > 0.93);
  CHECK(share < 0.97);
  CHECK(naive_share < 0.92);  // over-confident: the jitter counted once per sensor
}

TEST_CASE(
    "a gate rejects a source that disagrees with the others, not readings that agree against the prior") {
  FusedEstimate f;
  f.begin(0.0, 0.01, 2);    // a confident prior at 0
  const double gate = 9.0;  // χ²₁ at 0.9973 (three standard deviations)
  // Both sources read 5: far from the prior, but they agree: nothing is gated.
  f.read(std::vector<Reading>{{0, 5.0, 0.1, 0.0, gate}, {1, 5.1, 0.1, 0.0, gate}});
  CHECK(f.rejected(0) == 0);
  CHECK(f.rejected(1) == 0);
  // Now source 1 reads 20: 15 from source 0's readings (variance about 0.1 + 0.1): rejected.
  CHECK(f.read(std::vector<Reading>{{0, 5.0, 0.1, 0.0, gate}, {1, 20.0, 0.1, 0.0, gate}}) == 1);
  CHECK(f.rejected(1) == 1);
  CHECK(f.readings(1) == 1);
  // Without a gate the same reading is used.
  FusedEstimate open;
  open.begin(0.0, 0.01, 2);
  open.read(std::vector<Reading>{{0, 5.0, 0.1, 0.0, 0.0}, {1, 20.0, 0.1, 0.0, 0.0}});
  CHECK(open.rejected(1) == 0);
}

TEST_CASE("readings that contradict the prior are believed over it") {
  // A prior N(0, 0.01) and ten readings at 3 of variance 1: the posterior is held near 0 by the
  // prior, but the readings alone say 3 with sd 1/√10: z² = 9 / (0.01 + 0.1) > 1.
  FusedEstimate f;
  f.begin(0.0, 0.01, 1);
  for (int k = 0; k < 10; ++k) f.read(std::vector<Reading>{{0, 3.0, 1.0, 0.0, 0.0}});
  CHECK(f.mean() < 0.5);
  const FusedEstimate::Remaining r = f.remaining(0.0, 1.0);
  CHECK(r.prior_contradicted);
  CHECK(r.mean == Approx(3.0));
  CHECK(r.sd == Approx(std::sqrt(0.1)));
  // After a move of 3 and a landing of variance 0.05, readings at 0 (relative: start error 3).
  f.widen(0.05);
  f.read(std::vector<Reading>{{0, 3.0, 1.0, 0.0, 0.0}});
  const FusedEstimate::Remaining after = f.remaining(3.0, 1.0);
  CHECK(after.mean == Approx(0.0).margin(1e-12));
  CHECK(after.sd < std::sqrt(0.1 + 0.05));
}

TEST_CASE("parallel corrections are one direction, whatever their length and sign") {
  Vector6 a, b, c;
  a << 1, 0, 0, 0, 0, 0;
  b << -2, 0, 0, 0, 0, 0;
  c << 1, 0.01, 0, 0, 0, 0;
  CHECK(parallel_corrections(a, b));
  CHECK_FALSE(parallel_corrections(a, c));
  CHECK_FALSE(parallel_corrections(a, Vector6::Zero()));
  CHECK(std::isinf(FusedEstimate::combined_variance({})));
}

}  // namespace
}  // namespace slp
