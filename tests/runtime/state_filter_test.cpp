#include "runtime/state_filter.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <catch2/catch.hpp>

#include "runtime/random.hpp"

namespace slp {
namespace {

// One servo cycle on a channel, as the engine runs it (model.md §5 with the filter's gains): the
// part lies `start_error` from the estimate; each reading sees what is left of it plus noise of
// variance v; the arm moves by gain · correction until that move is within `tolerance`; then one
// confirming reading at the stopped pose. Returns the estimate's move for the next cycle.
double servo_cycle(StateFilter& filter, int channel, double start_error, double v, Random& random,
                   double tolerance, const ChannelNoise* truth = nullptr, int limit = 100) {
  filter.begin_cycle(channel, truth);
  double moved = 0.0;
  for (int j = 0; j < limit; ++j) {
    const double correction = start_error - moved + random.normal(0.0, v);
    const double K = filter.read(channel, correction, moved);
    const double move = K * correction;
    if (std::abs(move) < tolerance) break;
    moved += move;
  }
  filter.read(channel, start_error - moved + random.normal(0.0, v), moved);  // the confirming reading
  return filter.end_cycle(channel);
}

}  // namespace

TEST_CASE("a constant level: the level's variance falls as 1/n, the estimate converges", "[state_filter]") {
  // No part scatter, reading noise 1, one reading a cycle, P₀ = 1, no drift: P after n cycles is
  // 1 / (1 + n), the variance of the mean of n readings with the prior as one.
  StateFilterSettings settings;
  settings.estimate_noise = false;
  StateFilter filter(1, settings);
  filter.start_channel(0, {0.0, 1.0}, 1.0, 0.0);
  Random random(7);
  double estimate = 0.0;
  const double level = 2.5;
  for (int n = 1; n <= 400; ++n) {
    filter.begin_cycle(0);
    filter.read(0, level - estimate + random.normal(0.0, 1.0), 0.0);
    estimate += filter.end_cycle(0);
    CHECK(filter.state(0).covariance(0, 0) == Approx(1.0 / (1.0 + n)).epsilon(1e-9));
  }
  CHECK(std::abs(estimate - level) < 3.0 / std::sqrt(400.0));
}

TEST_CASE("a channel follows an estimate moved elsewhere, and its belief is the next prior",
          "[state_filter]") {
  // A fused servo moved the estimate by 0.3 where this channel's own level moved it 0.5: the
  // channel's origin follows the estimate, its belief (0.2) is the next cycle's prior mean, and a
  // reading at the estimate (y = 0) is then news against it; the fixed coordinates of its readings
  // (origin + y) are unchanged by the following.
  StateFilterSettings settings;
  settings.estimate_noise = false;
  StateFilter filter(1, settings);
  filter.start_channel(0, {0.0, 1.0}, 1.0, 0.0);
  filter.begin_cycle(0);
  filter.read(0, 1.0, 0.0);
  const double own = filter.end_cycle(0);
  CHECK(own == Approx(0.5));  // the level's mean after one reading of 1 with a prior of 1: 0.5
  const double origin = filter.state(0).origin;
  filter.follow(0, own, 0.3);
  CHECK(filter.state(0).origin == Approx(origin - 0.2));
  CHECK(filter.state(0).belief == Approx(0.2));
  filter.begin_cycle(0);
  CHECK(filter.posterior_mean(0) == Approx(0.2));
  // The next end of a cycle moves to the channel's own prediction again: the belief is spent.
  filter.read(0, 0.2, 0.0);
  filter.end_cycle(0);
  CHECK(filter.state(0).belief == 0.0);
}

TEST_CASE("within a cycle each reading is news: the gain falls reading by reading", "[state_filter]") {
  StateFilterSettings settings;
  settings.estimate_noise = false;
  StateFilter filter(1, settings);
  filter.start_channel(0, {1.0, 1.0}, 1.0);  // prior P_m + U = 2, v = 1
  CHECK(filter.begin_cycle(0) == Approx(2.0 / 3.0));
  CHECK(filter.read(0, 3.0, 0.0) == Approx(2.0 / 3.0));                   // S: 2 → 2/3
  CHECK(filter.next_gain(0) == Approx((2.0 / 3.0) / (2.0 / 3.0 + 1.0)));  // 0.4
  CHECK(filter.read(0, 1.0, 2.0) == Approx(0.4));
  CHECK(filter.next_gain(0) == Approx(0.4 / 1.4));  // S: 2/3 → 0.4
}

TEST_CASE("a drift is followed: the error at the cycle start goes to zero", "[state_filter]") {
  StateFilterSettings settings;
  settings.estimate_noise = false;
  StateFilter filter(1, settings);
  filter.start_channel(0, {1.0, 0.01}, diffuse_level_variance);
  Random random(3);
  double estimate = 0.0;
  double worst_late = 0.0;
  for (int k = 0; k < 300; ++k) {
    const double level = 5.0 + 0.1 * k;
    estimate += servo_cycle(filter, 0, level - estimate, 0.0, random, 0.0, nullptr, 3);
    if (k >= 100) worst_late = std::max(worst_late, std::abs(level + 0.1 - estimate));
  }
  CHECK(filter.state(0).drift == Approx(0.1).margin(1e-3));
  CHECK(worst_late < 0.01);
}

TEST_CASE("a drift without part scatter is followed (the oracle of the pallet-drift study)",
          "[state_filter]") {
  // U = 0 and a drift of 0.1 a cycle: with the drift's prior U / 100 = 0 the oracle lost the part
  // (the error grew by 0.1 a cycle out of the camera's field); it is told the true drift, 0.1².
  StateFilterSettings settings;
  settings.estimate_noise = false;
  StateFilter filter(1, settings);
  const ChannelNoise truth{0.0, 0.01};
  filter.start_channel(0, truth, diffuse_level_variance, 0.1 * 0.1);
  Random random(5);
  double estimate = 0.0;
  double worst_late = 0.0;
  for (int k = 0; k < 300; ++k) {
    const double level = 0.1 * k;
    estimate += servo_cycle(filter, 0, level - estimate, 0.1, random, 0.0, &truth, 3);
    if (k >= 100) worst_late = std::max(worst_late, std::abs(level + 0.1 - estimate));
  }
  CHECK(filter.state(0).drift == Approx(0.1).margin(1e-2));
  CHECK(worst_late < 0.1);
}

TEST_CASE("a constant offset, noise-free: absorbed within 3 cycles, monotonically", "[state_filter]") {
  for (const double offset : {1.0, -3.7, 10.0}) {
    StateFilter filter(1, StateFilterSettings{});
    filter.start_channel(0, {1.0, 0.1}, diffuse_level_variance);  // the lay-up START in x
    Random random(1);
    double estimate = 0.0;
    double last = std::abs(offset);
    for (int k = 1; k <= 10; ++k) {
      estimate += servo_cycle(filter, 0, offset - estimate, 0.0, random, 0.1);
      const double error = std::abs(offset - estimate);
      INFO("offset " << offset << " cycle " << k << " error at the next start " << error);
      CHECK(error <= last + 1e-6);
      if (k >= 3) CHECK(error < 0.1);
      last = error;
    }
  }
}

TEST_CASE("a channel no cycle reads keeps its uncertainty", "[state_filter]") {
  StateFilter filter(2, StateFilterSettings{});
  filter.start_channel(0, {1.0, 0.1}, 1.0);
  filter.start_channel(1, {0.5, 0.1}, 0.5);
  Random random(5);
  for (int k = 0; k < 50; ++k) {
    servo_cycle(filter, 0, random.normal(0.0, 1.0), 0.1, random, 0.1);
    filter.begin_cycle(1);  // in the servo, never read
    CHECK(filter.end_cycle(1) == 0.0);
  }
  CHECK(filter.start_variance(1) == Approx(0.5 + 0.5));
  CHECK(filter.state(0).cycles == 50);
}

TEST_CASE("the reported level variance is what the cycles leave, not the pinned prior's", "[state_filter]") {
  // The default weighting's channel: the level's prior estimated (none given), no offset in the
  // parts (U = 1, v = 0.1). The test keeps the taught value, so P_m, which weights the gains and the
  // speed, is the pinned prior's (1e-12); the records' variance is the diffuse fit's, which falls as
  // (U + v/N) / n with the n cycles held, and never below P_m.
  StateFilter filter(1, StateFilterSettings{});
  filter.start_channel(0, {1.0, 0.1}, std::nullopt);
  Random random(11);
  double after_one = 0.0;
  for (int k = 1; k <= 20; ++k) {
    servo_cycle(filter, 0, random.normal(0.0, 1.0), 0.1, random, 0.1);
    const double pinned = filter.state(0).covariance(0, 0);
    const double reported = filter.reported_level_variance(0);
    CHECK(reported >= pinned);
    if (pinned < 1e-9) CHECK(reported > 1e-3);
    if (k == 1) after_one = reported;
  }
  CHECK(after_one > 0.3);  // one cycle says the level only to about U + v/N
  CHECK(filter.reported_level_variance(0) < after_one / 5.0);
  CHECK(filter.reported_level_variance(0) > 0.01);
}

TEST_CASE("the reported level variance is P_m where the level's prior is given (oracle)", "[state_filter]") {
  StateFilter filter(1, StateFilterSettings{});
  filter.start_channel(0, {1.0, 0.1}, 0.0, 0.0);  // the oracle: no offset, no drift
  Random random(12);
  for (int k = 0; k < 3; ++k) servo_cycle(filter, 0, random.normal(0.0, 1.0), 0.1, random, 0.1);
  CHECK(filter.reported_level_variance(0) == filter.state(0).covariance(0, 0));
}

TEST_CASE("a noise-free sensor drives its gain to 1", "[state_filter]") {
  StateFilter filter(1, StateFilterSettings{});
  filter.start_channel(0, {0.25, 0.1}, 0.25);  // the definition says v = 0.1; the truth is 0
  Random random(11);
  double estimate = 0.0;
  for (int k = 0; k < 100; ++k)
    estimate += servo_cycle(filter, 0, random.normal(0.0, 0.25) - estimate, 0.0, random, 0.1);
  CHECK(filter.begin_cycle(0) > 0.99);
}

TEST_CASE("noise estimates: v within 15 % everywhere on the grid, U where the readings can tell",
          "[state_filter]") {
  // estimation.md: U ∈ {0.01, 0.1, 1} × v ∈ {0.01, 0.1, 1, 10}, 1000 cycles of the servo above
  // (tolerance 0.1), the truth unknown to the filter (it starts from U = v = 1). Two readings a
  // cycle or more; with fewer than about (v/N)/U ≤ 1 the scatter of the means is mostly reading
  // noise, and the Cramér–Rao bound of U from 1000 cycles, √(2/1000)·(U + v/N), is then more
  // than 15 % of U: no estimator can meet it there. Those cells are asserted within 3 standard
  // errors of that bound (docs/model.md, "Estimating the noises").
  for (const double U : {0.01, 0.1, 1.0}) {
    for (const double v : {0.01, 0.1, 1.0, 10.0}) {
      StateFilter filter(1, StateFilterSettings{});
      filter.start_channel(0, {1.0, 1.0}, diffuse_level_variance);
      Random random(static_cast<std::uint64_t>(1000 * U + 10 * v) + 17);
      double estimate = 0.0;
      const double level = 1.5;
      for (int k = 0; k < 1000; ++k)
        estimate += servo_cycle(filter, 0, level + random.normal(0.0, U) - estimate, v, random, 0.1);
      const ChannelNoise& found = filter.state(0).noise;
      INFO("U " << U << " v " << v << ": estimated U " << found.part_scatter << ", v " << found.reading);
      WARN("grid U " << U << " v " << v << ": U " << found.part_scatter << " v " << found.reading);
      CHECK(found.reading == Approx(v).epsilon(0.15));
      const double bound = std::sqrt(2.0 / 1000.0) * (U + v / 2.0);
      if (bound < 0.075 * U) {
        CHECK(found.part_scatter == Approx(U).epsilon(0.15));
      } else {
        CHECK(std::abs(found.part_scatter - U) < 3.0 * bound);
      }
    }
  }
}

}  // namespace slp

namespace slp {

namespace {

// A channel's cycles of two readings each about `location(k)`, the readings' noise of variance v
// and the part's of U, added to `likelihood` one by one; `each(k)` after every cycle.
template <typename Location, typename Each>
void two_reading_cycles(NoiseLikelihood& likelihood, Random& random, int cycles, double U, double v,
                        Location location, Each each, bool detect = true) {
  for (int k = 1; k <= cycles; ++k) {
    const double part = location(k) + (U > 0.0 ? random.normal(0.0, U) : 0.0);
    const double a = random.normal(0.0, v), b = random.normal(0.0, v);
    const double mean = (a + b) / 2.0;
    likelihood.add({2, part + mean, (a - mean) * (a - mean) + (b - mean) * (b - mean), double(k)}, detect);
    each(k);
  }
}

}  // namespace

TEST_CASE("the drift's model average keeps to no drift in pure noise and follows a drift", "[state_filter]") {
  const ChannelNoise noise{0.0, 2.0};
  SECTION("pure noise: the no-drift model keeps its weight, the prediction stays the level's") {
    // 100 seeds of 50 noisy cycles of a fixed level: the average's prediction of cycle 51 is
    // hardly worse than the no-drift fit's (the tested line it replaced took up a drift in at most
    // a few seeds; the untested estimate max(b̂² − Var b̂, 0) is positive in about a third).
    double averaged_squares = 0.0, level_squares = 0.0, weight = 0.0;
    for (std::uint64_t seed = 1; seed <= 100; ++seed) {
      NoiseLikelihood likelihood(noise);
      Random random(seed);
      two_reading_cycles(
          likelihood, random, 50, 0.0, 2.0, [](int) { return 3.0; }, [](int) {});
      const NoiseLikelihood::Averaged a = likelihood.predict_over_drifts(51.0, noise, diffuse_level_variance);
      const NoiseLikelihood::Prediction flat = likelihood.predict(51.0, noise, diffuse_level_variance, 0.0);
      averaged_squares += (a.prediction.level - 3.0) * (a.prediction.level - 3.0);
      level_squares += (flat.level - 3.0) * (flat.level - 3.0);
      weight += a.no_drift_weight / 100.0;
    }
    // Measured: 2.303 against 2.300, the no-drift model's mean weight 0.993.
    CHECK(weight > 0.98);
    CHECK(averaged_squares < 1.02 * level_squares);
  }
  SECTION("0.1 a cycle under the same noise: found, the no-drift model ruled out") {
    NoiseLikelihood likelihood(noise);
    Random random(1);
    two_reading_cycles(
        likelihood, random, 50, 0.0, 2.0, [](int k) { return 0.1 * k; }, [](int) {});
    const NoiseLikelihood::Averaged a = likelihood.predict_over_drifts(51.0, noise, diffuse_level_variance);
    CHECK(a.prediction.drift == Approx(0.1).margin(0.03));
    CHECK(a.prediction.level == Approx(5.1).margin(0.8));
    CHECK(a.no_drift_weight < 1e-3);
  }
  SECTION("the combined study's drift, 0.02 a cycle under U = 0.1, v = 1: taken up by cycle 50") {
    // The tested line took this drift up only after some 75 cycles (a z² above 9 + 3 ln n).
    const ChannelNoise truth{0.1, 1.0};
    double at_30 = 0.0, at_50 = 0.0;
    for (std::uint64_t seed = 1; seed <= 100; ++seed) {
      NoiseLikelihood likelihood(truth);
      Random random(seed);
      two_reading_cycles(
          likelihood, random, 50, 0.1, 1.0, [](int k) { return 0.02 * k; },
          [&](int k) {
            if (k != 30 && k != 50) return;
            const double found = likelihood.predict_over_drifts(k + 1.0, truth, 1e-12).prediction.drift;
            (k == 30 ? at_30 : at_50) += found / 100.0;
          });
    }
    // Measured: the mean drift found 0.0025 after 30 cycles, 0.0175 after 50.
    CHECK(at_30 > 0.001);
    CHECK(at_50 > 0.012);
  }
}

TEST_CASE("the drift's model average falls back to the no-drift model when the evidence overflows",
          "[state_filter]") {
  // Locations so far out that the evidence's squares overflow to infinity: no NaN weights, the
  // no-drift model's prediction.
  NoiseLikelihood likelihood({0.5, 1.0});
  for (int k = 1; k <= 5; ++k) likelihood.add({2, 1e200 * k, 0.5, double(k)});
  const NoiseLikelihood::Averaged a = likelihood.predict_over_drifts(6.0, {0.5, 1.0}, diffuse_level_variance);
  const NoiseLikelihood::Prediction flat = likelihood.predict(6.0, {0.5, 1.0}, diffuse_level_variance, 0.0);
  CHECK(a.no_drift_weight == 1.0);
  CHECK(a.prediction.level == flat.level);
  CHECK(std::isfinite(a.prediction.variance));
}

namespace {

// 1000 cycles of two readings, U and v given, a fixed level; the estimates after them and the
// maximum of the likelihood, in closed form for cycles of equal size about a fitted line:
// v̂ = Σ squares within / n, Û = Σ (mean − line)² / n − v̂ / 2.
struct Estimates {
  ChannelNoise found, maximum;
  double lowest_U = 1e300;  // the least U estimated after cycle 10
};
Estimates two_reading_estimates(std::uint64_t seed, double U, double v) {
  NoiseLikelihood likelihood({1.0, 1.0});
  Random random(seed);
  std::vector<double> means;
  double within = 0.0, lowest = 1e300;
  two_reading_cycles(
      likelihood, random, 1000, U, v, [](int) { return 1.5; },
      [&](int k) {
        likelihood.update();
        if (k > 10) lowest = std::min(lowest, likelihood.estimate().part_scatter);
        const CycleSummary c = likelihood.snapshot().cycles.back();  // a copy: the snapshot is a temporary
        means.push_back(c.location), within += c.within;
      },
      false);  // one v: the closed form's model
  const double n = static_cast<double>(means.size()), t_bar = (n + 1.0) / 2.0;
  double mean = 0.0, tt = 0.0, ty = 0.0, squares = 0.0;
  for (const double y : means) mean += y / n;
  for (std::size_t k = 0; k < means.size(); ++k) {
    const double t = static_cast<double>(k + 1) - t_bar;
    tt += t * t, ty += t * (means[k] - mean);
  }
  for (std::size_t k = 0; k < means.size(); ++k) {
    const double r = means[k] - mean - ty / tt * (static_cast<double>(k + 1) - t_bar);
    squares += r * r;
  }
  return {likelihood.estimate(), {squares / n - within / n / 2.0, within / n}, lowest};
}

}  // namespace

TEST_CASE("the noises' estimates follow the likelihood's maximum where U is small against v",
          "[state_filter]") {
  // U = 1, v = 10, two readings a cycle: EM's rate is about 0.97 a step there. Five warm-started EM
  // steps a cycle left U at 96 % of the maximum on average, 38 % in one seed; two cycles of SQUAREM
  // a cycle within 1.4 % in each (and none at U's floor: the next test).
  double ratios = 0.0, lowest = 1.0;
  int seeds = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const Estimates e = two_reading_estimates(seed * 7919 + 5, 1.0, 10.0);
    if (e.maximum.part_scatter <= 0.0) continue;  // the maximum on the boundary: not this test's
    const double ratio = e.found.part_scatter / e.maximum.part_scatter;
    ratios += ratio, lowest = std::min(lowest, ratio), ++seeds;
    CHECK(e.found.reading == Approx(e.maximum.reading).epsilon(2e-3));
    CHECK(ratio == Approx(1.0).margin(0.02));  // measured: within 1.4 %
  }
  CHECK(ratios / seeds == Approx(1.0).margin(0.005));
  CHECK(lowest > 0.97);
}

TEST_CASE("EM leaves U = 0 when the cycles say otherwise", "[state_filter]") {
  // Seed 4 of the search that found it: the first cycles say there is no part scatter, EM takes U
  // to its floor, and from there each step multiplied U by about 1 + O(U): after 1000 cycles U was
  // 6.5e-9 where the likelihood's maximum is 0.575. Restarted from the method of moments, it
  // leaves the floor once the cycles say so, and ends at the maximum.
  const Estimates e = two_reading_estimates(4 * 7919 + 5, 1.0, 10.0);
  CHECK(e.lowest_U < 1e-6);  // it was there (2e-8 after some cycles: the data said so then)
  CHECK(e.maximum.part_scatter == Approx(0.575).margin(0.001));
  CHECK(e.found.part_scatter == Approx(e.maximum.part_scatter).epsilon(1e-3));
}

TEST_CASE("where the likelihood's maximum is U = 0, the estimate stays there", "[state_filter]") {
  // No part scatter: in about half the seeds the maximum is on the boundary (the means scatter less
  // than v/N says), and so are the moments' estimates: the restart must not move U off it.
  int boundary = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Estimates e = two_reading_estimates(seed, 0.0, 2.0);
    if (e.maximum.part_scatter > 0.0) continue;
    ++boundary;
    CHECK(e.found.part_scatter < 1e-3);
  }
  CHECK(boundary >= 5);
}

TEST_CASE("a prediction's evidence is the readings' marginal likelihood under its priors", "[state_filter]") {
  // Four cycles of one reading each, U + v = 1.5: the cycle means are N(0, Σ) with
  // Σ = 1.5 I + X Λ⁻¹ Xᵀ, X = [1, k − 1] (the level at cycle 1 and the drift). The evidence of two
  // priors must differ as log N(y; 0, Σ) does.
  NoiseLikelihood likelihood({0.5, 1.0});
  const double y[] = {0.3, -0.2, 0.9, 1.4};
  for (int k = 0; k < 4; ++k) likelihood.add({1, y[k], 0.0, double(k + 1)});
  const auto direct = [&](double level_prior, double drift_prior) {
    Eigen::Matrix4d sigma = 1.5 * Eigen::Matrix4d::Identity();
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) sigma(i, j) += level_prior + drift_prior * i * j;
    const Eigen::Vector4d readings(y[0], y[1], y[2], y[3]);
    return -0.5 * (readings.dot(sigma.ldlt().solve(readings)) + std::log(sigma.determinant()));
  };
  const auto evidence = [&](double level_prior, double drift_prior) {
    return likelihood.predict(5.0, {0.5, 1.0}, level_prior, drift_prior).log_evidence;
  };
  CHECK(evidence(2.0, 0.3) - evidence(2.0, 0.01) ==
        Approx(direct(2.0, 0.3) - direct(2.0, 0.01)).epsilon(1e-9));
  CHECK(evidence(0.5, 0.3) - evidence(2.0, 0.3) == Approx(direct(0.5, 0.3) - direct(2.0, 0.3)).epsilon(1e-9));
  // No drift is the limit of a vanishing drift prior.
  CHECK(evidence(2.0, 0.0) - evidence(2.0, 0.3) == Approx(direct(2.0, 0.0) - direct(2.0, 0.3)).epsilon(1e-9));
}

TEST_CASE("the tests' statistic is Student's t: no offset is taken from the first cycles' low noise estimate",
          "[state_filter]") {
  // Pure noise of variance 2 a reading, two readings a cycle, with the definitions' v = 1 (half the
  // truth) as the prior: in the first cycles the estimated v is low, and z² computed with it as if
  // it were the truth crosses the level's boundary 9 + ln n within the first ten cycles in 39 of
  // these 200 seeds (the constant-noise study's seeds 59 and 179 were such: an offset taken at
  // cycle 2 to 5 and given back later). With the statistic turned into the z² of the same tail
  // probability under Student's t with the noises' degrees of freedom, in 3.
  int offsets = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    NoiseLikelihood likelihood({0.0, 1.0});
    Random random(seed);
    bool found = false;
    for (int k = 1; k <= 10 && !found; ++k) {
      const double a = random.normal(0.0, 2.0), b = random.normal(0.0, 2.0);
      const double mean = (a + b) / 2.0;
      likelihood.add({2, mean, (a - mean) * (a - mean) + (b - mean) * (b - mean), double(k)});
      const ChannelNoise& noise = likelihood.update();
      found = likelihood.level_prior_variance(noise, 0.0) > 0.0;
    }
    if (found) ++offsets;
  }
  CHECK(offsets <= 5);
}

TEST_CASE("the noises' degrees of freedom: every reading where v dominates, the cycles where U does",
          "[state_filter]") {
  NoiseLikelihood likelihood({0.0, 1.0});
  for (int k = 1; k <= 10; ++k) likelihood.add({3, 0.1 * (k % 3), 0.5, double(k)});
  // 10 cycles of 3 readings: the cycle means about a level (9) and the squares within (20).
  CHECK(likelihood.noise_freedom({0.0, 1.0}, 1) == Approx(29.0));
  CHECK(likelihood.noise_freedom({1e9, 1.0}, 1) == Approx(9.0).margin(1e-6));
  CHECK(likelihood.noise_freedom({1e9, 1.0}, 2) == Approx(8.0).margin(1e-6));
  // U = v/N: half of the squares within count.
  CHECK(likelihood.noise_freedom({1.0 / 3.0, 1.0}, 1) == Approx(19.0));
}

TEST_CASE("the level is the weighted least-squares line: without a drift the mean of the findings",
          "[state_filter]") {
  NoiseLikelihood likelihood({0.5, 1.0});
  const double locations[] = {1.0, 2.0, 4.0, 5.0};
  for (int k = 0; k < 4; ++k) likelihood.add({2, locations[k], 0.5, double(k + 1)});
  // Equal weights 1 / (U + v/N) = 1: the mean 3, variance (U + v/2) / 4 with a diffuse level.
  const NoiseLikelihood::Prediction flat = likelihood.predict(5.0, {0.5, 1.0}, diffuse_level_variance, 0.0);
  CHECK(flat.level == Approx(3.0).epsilon(1e-5));
  CHECK(flat.variance == Approx(1.0 / 4.0).epsilon(1e-5));
  // A diffuse drift: the least-squares line 1.4 k − 0.5, extrapolated to cycle 5: 6.5.
  const NoiseLikelihood::Prediction line =
      likelihood.predict(5.0, {0.5, 1.0}, diffuse_level_variance, std::numeric_limits<double>::infinity());
  CHECK(line.drift == Approx(1.4).epsilon(1e-5));
  CHECK(line.level == Approx(6.5).epsilon(1e-5));
  // Var of the extrapolation: σ² (1/n + (5 − 2.5)² / Σ(k − 2.5)²) = 1/4 + 6.25 / 5.
  CHECK(line.variance == Approx(0.25 + 6.25 / 5.0).epsilon(1e-5));
}

TEST_CASE("a sensor that turns noisy: v follows within two cycles, the gain falls", "[state_filter]") {
  // U = 0.25, v = 0.01 for 40 cycles, then v = 2 (the changing-noise study). Without the test of a
  // rise, the window's mean would take some twenty cycles to reach v = 1.
  StateFilter filter(1, StateFilterSettings{});
  filter.start_channel(0, {0.25, 0.01}, diffuse_level_variance);
  Random random(21);
  double estimate = 0.0;
  for (int k = 0; k < 40; ++k)
    estimate += servo_cycle(filter, 0, random.normal(0.0, 0.25) - estimate, 0.01, random, 0.1);
  const double gain_before = filter.begin_cycle(0);
  CHECK(filter.state(0).noise.reading < 0.05);
  for (int k = 0; k < 2; ++k)
    estimate += servo_cycle(filter, 0, random.normal(0.0, 0.25) - estimate, 2.0, random, 0.1);
  INFO("v after two noisy cycles " << filter.state(0).noise.reading);
  CHECK(filter.state(0).noise.reading > 1.0);
  CHECK(filter.begin_cycle(0) < 0.5 * gain_before);
}

TEST_CASE("constant noise raises no false change of v in 1000 cycles", "[state_filter]") {
  StateFilter filter(1, StateFilterSettings{});
  filter.start_channel(0, {1.0, 1.0}, diffuse_level_variance);
  Random random(4);
  double estimate = 0.0;
  for (int k = 0; k < 1000; ++k)
    estimate += servo_cycle(filter, 0, random.normal(0.0, 0.1) - estimate, 1.0, random, 0.1);
  CHECK(filter.state(0).noise.reading == Approx(1.0).epsilon(0.15));
  CHECK(filter.likelihood(0).change_cycle() <= 3.0);  // none after the prior's cycles
}

}  // namespace slp

namespace slp {

TEST_CASE("the likelihood on grouped moments gives the numbers of the cycle-by-cycle sums",
          "[state_filter]") {
  // 3000 cycles (the 1024-cycle window turns over, the moments are rebuilt), 1 to 6 readings a
  // cycle, a drift, a rise of v at cycle 1500 (the sides change): both ways agree to rounding at
  // every cycle, in the estimates and in the fit.
  NoiseLikelihood grouped({1.0, 1.0}), one_by_one({1.0, 1.0});
  one_by_one.use_moments(false);
  Random random(99);
  for (int k = 1; k <= 3000; ++k) {
    const int N = 1 + k % 6;
    const double v = k < 1500 ? 0.1 : 2.0;
    const double location = 5.0 + 0.01 * k + random.normal(0.0, 0.2);
    double sum = 0.0, squares = 0.0, readings[6];
    for (int j = 0; j < N; ++j) sum += readings[j] = location + random.normal(0.0, v);
    const double mean = sum / N;
    for (int j = 0; j < N; ++j) squares += (readings[j] - mean) * (readings[j] - mean);
    const CycleSummary cycle{N, mean, squares, double(k)};
    grouped.add(cycle);
    one_by_one.add(cycle);
    const ChannelNoise a = grouped.update(), b = one_by_one.update();
    REQUIRE(a.part_scatter == Approx(b.part_scatter).epsilon(1e-6));
    REQUIRE(a.reading == Approx(b.reading).epsilon(1e-6));
    const auto p = grouped.predict(k + 1.0, a, diffuse_level_variance, 0.01);
    const auto q = one_by_one.predict(k + 1.0, a, diffuse_level_variance, 0.01);
    REQUIRE(p.level == Approx(q.level).epsilon(1e-9));
    REQUIRE(p.variance == Approx(q.variance).epsilon(1e-6));
  }
  CHECK(grouped.change_cycle() > 1400.0);  // the rise was found
  CHECK(grouped.estimate().reading == Approx(2.0).epsilon(0.15));
}

}  // namespace slp

namespace slp {

TEST_CASE("groups whose cycles have all left the window give their slots up", "[state_filter]") {
  // A servo whose number of readings changes from cycle to cycle meets more than group_slots (128)
  // numbers between two rebuilds of the moments: here N = 1 + k/2, a hundred numbers in a window of
  // 200 cycles, three hundred in all. The groups no held cycle is in any more make room for new
  // ones (the moments rebuilt), so the EM goes on summing groups, not every cycle one by one (ten
  // times its work), and agrees with the cycle-by-cycle sums.
  NoiseLikelihood grouped({1.0, 1.0}, 200), one_by_one({1.0, 1.0}, 200);
  one_by_one.use_moments(false);
  Random random(5);
  for (int k = 1; k <= 600; ++k) {
    const int N = 1 + k / 2;
    const double squares = 0.1 * (N - 1) * std::exp(random.normal(0.0, 0.1));
    const CycleSummary cycle{N, 5.0 + random.normal(0.0, 0.3), squares, double(k)};
    grouped.add(cycle);
    one_by_one.add(cycle);
    REQUIRE(grouped.snapshot().ungrouped == 0);
    const ChannelNoise a = grouped.update(), b = one_by_one.update();
    REQUIRE(a.part_scatter == Approx(b.part_scatter).epsilon(1e-6));
    REQUIRE(a.reading == Approx(b.reading).epsilon(1e-6));
  }
}

TEST_CASE("a channel restored from its snapshot goes on bit for bit", "[state_filter]") {
  // The learned model keeps each channel's snapshot; a resumed run must go on exactly as the run
  // that wrote it. Snapshots before the window turns over, after a rise of v (the sides of the
  // change), and after the turn-over (the moments rebuilt), each followed for 40 cycles in step
  // with the original: every gain, move and estimate the same double.
  StateFilter filter(2, StateFilterSettings{});
  filter.start_channel(1, {1.0, 0.5}, std::nullopt, std::nullopt);
  Random random(31);
  double estimate = 0.0;
  int k = 0;
  const auto cycle = [&k](StateFilter& f, double& e, Random& r) {
    const double v = k < 600 ? 0.2 : 1.5;
    const double move = servo_cycle(f, 1, r.normal(0.0, 0.3) + 0.001 * k - e, v, r, 0.05);
    e += move;
    return move;
  };
  for (const int checkpoint : {300, 700, 1100}) {
    while (k < checkpoint) cycle(filter, estimate, random), ++k;
    const std::vector<ChannelSnapshot> snapshots = filter.snapshot();
    REQUIRE(snapshots.size() == 1);
    CHECK(snapshots[0].channel == 1);
    StateFilter restored(2, StateFilterSettings{});
    restored.restore(snapshots[0]);
    CHECK_FALSE(restored.started(0));
    Random random_copy = random;
    double estimate_copy = estimate;
    const int resume_at = k;
    for (int j = 0; j < 40; ++j, ++k) {
      const double a = cycle(filter, estimate, random);
      const double b = cycle(restored, estimate_copy, random_copy);
      REQUIRE(a == b);
      REQUIRE(filter.first_gain(1) == restored.first_gain(1));
      REQUIRE(filter.state(1).noise.part_scatter == restored.state(1).noise.part_scatter);
      REQUIRE(filter.state(1).noise.reading == restored.state(1).noise.reading);
      REQUIRE(filter.start_variance(1) == restored.start_variance(1));
    }
    INFO("resumed at cycle " << resume_at);
    CHECK(filter.likelihood(1).cycles() == restored.likelihood(1).cycles());
  }
  CHECK(filter.likelihood(1).change_cycle() > 590.0);  // the rise of v was found
  CHECK(filter.likelihood(1).cycles() == 1024);        // the window turned over
}

TEST_CASE("a snapshot that cannot be a channel's is refused with its reason", "[state_filter]") {
  StateFilter filter(1, StateFilterSettings{});
  filter.start_channel(0, {1.0, 0.5}, std::nullopt, std::nullopt);
  Random random(5);
  for (int k = 0; k < 5; ++k) servo_cycle(filter, 0, random.normal(0.0, 0.3), 0.2, random, 0.05);
  const ChannelSnapshot good = filter.snapshot().at(0);
  const auto refusal = [](const ChannelSnapshot& snapshot, int channels = 1) {
    StateFilter f(channels, StateFilterSettings{});
    try {
      f.restore(snapshot);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  CHECK(refusal(good) == "accepted");
  CHECK(refusal(good, 0) == "a channel 0 of a sensor with 0 attributes");
  ChannelSnapshot bad = good;
  bad.likelihood.window = 3;
  CHECK(refusal(bad) == "5 cycles held, more than the window of 3");
  bad = good;
  bad.likelihood.cycles[2].readings = 0;
  CHECK(refusal(bad) == "a held cycle with no readings");
  bad = good;
  bad.likelihood.groups.push_back(bad.likelihood.groups.at(0));
  CHECK_THAT(refusal(bad), Catch::StartsWith("two groups in slot "));
  bad = good;
  bad.likelihood.groups.at(0).slot = 128;
  CHECK(refusal(bad) == "a group in slot 128, not 0 to 127");
  bad = good;
  bad.likelihood.ungrouped = 6;
  CHECK(refusal(bad) == "more ungrouped cycles than are held");
}

}  // namespace slp

namespace slp {

TEST_CASE("remaining: the posterior less the moves, or the readings alone where they contradict the prior",
          "[state_filter][confidence]") {
  StateFilterSettings settings;
  settings.estimate_noise = false;
  StateFilter filter(1, settings);
  filter.start_channel(0, {0.01, 0.1}, 0.0);  // prior P_m + U = 0.01, v = 0.1
  filter.begin_cycle(0);
  // A reading in line with the prior (0.05 against a spread of 0.1 + 0.1): the posterior.
  filter.read(0, 0.05, 0.0);
  StateFilter::Remaining r = filter.remaining(0, 0.0, 1.0);
  CHECK(!r.prior_contradicted);
  CHECK(r.mean == Approx(filter.posterior_mean(0)));
  CHECK(r.sd == Approx(std::sqrt(1.0 / (1.0 / 0.01 + 1.0 / 0.1))));
  // Readings of 2 mm: z² = 2² / (0.01 + 0.1 / 3) far above 1: the readings alone, their mean and
  // sqrt(v / n).
  filter.begin_cycle(0);
  for (int n = 0; n < 3; ++n) filter.read(0, 2.0, 0.0);
  r = filter.remaining(0, 0.0, 1.0);
  CHECK(r.prior_contradicted);
  CHECK(r.mean == Approx(2.0));
  CHECK(r.sd == Approx(std::sqrt(0.1 / 3)));
  // After a move of 2 the arm lands with variance 0.0067: the readings before it count with that
  // added, the readings after it alone (mean 0.1 from the landed pose) with v / n.
  filter.widen(0, 0.0067);
  for (int n = 0; n < 2; ++n) filter.read(0, 0.1, 2.0);
  r = filter.remaining(0, 2.0, 1.0);
  const double before = 1.0 / (0.1 / 3 + 0.0067), here = 2 / 0.1;
  CHECK(r.mean == Approx((before * 0.0 + here * 0.1) / (before + here)));
  CHECK(r.sd == Approx(std::sqrt(1.0 / (before + here))));
}

TEST_CASE("restart_level: the level's history dropped, the level at the estimate with the variance given",
          "[state_filter]") {
  StateFilter filter(1, StateFilterSettings{});
  filter.start_channel(0, {0.01, 0.1}, std::nullopt);
  Random random(3);
  for (int n = 0; n < 20; ++n) servo_cycle(filter, 0, random.normal(0.0, 0.1), 0.3, random, 0.05);
  CHECK(filter.state(0).cycles == 20);
  const ChannelNoise noise = filter.state(0).noise;
  CHECK(filter.begin_cycle(0) < 0.9);  // the level is known: the first reading is weighed against it
  // A search found the part 10 mm away, within a reach of 12.8 mm: variance 12.8² / 3.
  filter.restart_level(0, 12.8 * 12.8 / 3.0, std::nullopt);
  CHECK(filter.state(0).cycles == 0);
  CHECK(filter.state(0).origin == 0.0);
  CHECK(filter.start_variance(0) == Approx(12.8 * 12.8 / 3.0 + noise.part_scatter));
  CHECK(filter.state(0).noise.reading == noise.reading);  // the noises go on
  // So the first reading after it is believed nearly whole.
  CHECK(filter.begin_cycle(0) > 0.99);
}

}  // namespace slp

namespace slp {
namespace {

// `cycles` cycles of `N` readings each of the one-way model, U and v the truth, fed to a likelihood.
NoiseLikelihood one_way(int cycles, int N, double U, double v, std::uint64_t seed) {
  NoiseLikelihood likelihood({1.0, 1.0});
  Random random(seed);
  for (int k = 1; k <= cycles; ++k) {
    const double part = random.normal(0.0, U);
    double sum = 0.0, squares = 0.0;
    std::vector<double> y;
    for (int j = 0; j < N; ++j) y.push_back(part + random.normal(0.0, v)), sum += y.back();
    const double mean = sum / N;
    for (const double r : y) squares += (r - mean) * (r - mean);
    likelihood.add({N, mean, squares, static_cast<double>(k)});
    likelihood.update();
  }
  return likelihood;
}

}  // namespace

TEST_CASE("U's sampling variance is the one-way model's 2/n (τ² + v²/(N²(N − 1)))", "[state_filter]") {
  // The balanced one-way model's estimator of U from the cycle means' and the readings' squares has
  // this variance (Searle, Casella and McCulloch 1992, §3.6), the inverse of the Fisher information
  // at the estimates; the line's two parameters take 2 of the 1000 cycles (0.2 %).
  const NoiseLikelihood likelihood = one_way(1000, 4, 1.0, 2.0, 31);
  const double U = likelihood.estimate().part_scatter, v = likelihood.estimate().reading;
  const double tau = U + v / 4.0;
  const double expected = 2.0 / 1000.0 * (tau * tau + v * v / (16.0 * 3.0));
  CHECK(likelihood.scatter_variance() == Approx(expected).epsilon(0.003));
  CHECK(likelihood.scatter_variance() > expected);  // the discount for the line: never less
}

TEST_CASE("U's posterior mean: Û where the cycles pin it, about 0.8 s where Û is 0, never below Û",
          "[state_filter]") {
  // Many cycles: the truncation is far away (Û / s ≈ 9 here), the mean is Û.
  const NoiseLikelihood many = one_way(1000, 4, 1.0, 2.0, 31);
  CHECK(many.scatter_posterior_mean() == Approx(many.estimate().part_scatter).epsilon(1e-6));
  // No part scatter, ten cycles: in about half the seeds the maximum is on the boundary, U = 0; the
  // posterior mean of a normal truncated at 0 about 0 is s·φ(0)/Φ(0) = s·√(2/π).
  int boundary = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const NoiseLikelihood few = one_way(10, 2, 0.0, 1.0, seed);
    const double U = few.estimate().part_scatter;
    const double s = std::sqrt(few.scatter_variance());
    CHECK(few.scatter_posterior_mean() >= U);
    if (U > 0.01 * s) continue;  // at the boundary (EM nears it: 1e-4 to 1e-3 after ten cycles)
    ++boundary;
    CHECK(few.scatter_posterior_mean() == Approx(s * std::sqrt(2.0 / M_PI)).epsilon(0.01));
    CHECK(few.scatter_posterior_mean() > 0.05);  // s ≈ 2/√10·(v/N): far from nothing
  }
  CHECK(boundary >= 3);
}

TEST_CASE("the cycle's prior holds U's posterior mean, not its maximum-likelihood estimate",
          "[state_filter]") {
  StateFilter filter(1, StateFilterSettings{});
  filter.start_channel(0, {1.0, 1.0}, diffuse_level_variance);
  Random random(5);
  for (int k = 0; k < 6; ++k) servo_cycle(filter, 0, random.normal(0.0, 0.1), 2.0, random, 0.1);
  const NoiseLikelihood& likelihood = filter.likelihood(0);
  CHECK(filter.state(0).noise.part_scatter == likelihood.scatter_posterior_mean());
  CHECK(filter.state(0).noise.part_scatter > likelihood.estimate().part_scatter);
  CHECK(filter.state(0).noise.reading == likelihood.estimate().reading);
}

}  // namespace slp
