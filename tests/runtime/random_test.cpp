#include "runtime/random.hpp"

#include <cmath>
#include <vector>

#include <catch2/catch.hpp>

namespace slp {

TEST_CASE("the engine is the standard's mt19937_64", "[random]") {
  // [rand.predef]: the 10000th output of a default-constructed mt19937_64 is fixed by the standard.
  Random random(5489);
  std::uint64_t last = 0;
  for (int i = 0; i < 10000; ++i) last = random.bits();
  CHECK(last == 9981545732273789042ULL);
}

TEST_CASE("seed 1 gives the recorded numbers bit for bit", "[random]") {
  // Recorded from this implementation; any change to the sampler changes every study's numbers.
  Random random(1);
  CHECK(random.normal() == -0.039399956754155314);
  CHECK(random.normal() == -0.38683176162103955);
  CHECK(random.normal() == -0.24894784633514516);
  CHECK(random.normal() == 0.68682363917932521);
  Random uniform(1);
  CHECK(uniform.uniform() == 0.13387664401253263);
  CHECK(uniform.uniform() == 0.13640703636619722);
  Random other(42);
  CHECK(other.normal() == 1.2938204232729367);
}

TEST_CASE("the same seed gives the same sequence, another seed another", "[random]") {
  Random a(7), b(7), c(8);
  bool all_equal = true, all_equal_other = true;
  for (int i = 0; i < 1000; ++i) {
    const double x = a.normal(), y = b.normal(), z = c.normal();
    all_equal = all_equal && x == y;
    all_equal_other = all_equal_other && x == z;
  }
  CHECK(all_equal);
  CHECK_FALSE(all_equal_other);
}

TEST_CASE("uniform variates lie from 0 up to 1 with mean one half", "[random]") {
  Random random(3);
  double sum = 0.0, low = 1.0, high = 0.0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double u = random.uniform();
    sum += u;
    low = std::min(low, u);
    high = std::max(high, u);
  }
  CHECK(low >= 0.0);
  CHECK(high < 1.0);
  CHECK(sum / n == Approx(0.5).margin(0.005));
}

TEST_CASE("normal variates have the requested mean and variance", "[random]") {
  Random random(11);
  const int n = 200000;
  double sum = 0.0, sum_squares = 0.0, fourth = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = random.normal(2.0, 9.0);
    sum += x;
    sum_squares += (x - 2.0) * (x - 2.0);
    fourth += std::pow((x - 2.0) / 3.0, 4);
  }
  // Standard errors: 3/sqrt(n) ≈ 0.0067 for the mean, 9·sqrt(2/n) ≈ 0.028 for the variance.
  CHECK(sum / n == Approx(2.0).margin(0.03));
  CHECK(sum_squares / n == Approx(9.0).margin(0.12));
  CHECK(fourth / n == Approx(3.0).margin(0.05));  // the kurtosis of a normal distribution
}

TEST_CASE("a zero variance gives the mean and draws nothing", "[random]") {
  Random a(5), b(5);
  CHECK(a.normal(1.5, 0.0) == 1.5);
  CHECK(a.normal() == b.normal());
}

}  // namespace slp
