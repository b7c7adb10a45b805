#include "runtime/kalman_pair.hpp"

#include <array>
#include <cmath>
#include <vector>

#include <catch2/catch.hpp>

#include "layup_cell.hpp"
#include "runtime/noise.hpp"
#include "runtime/world_correction.hpp"

namespace slp {
namespace {

const Vector6 x_only{1, 0, 0, 0, 0, 0};

// Runs cycles of a pair fed fixed noises (oracle weighting) and returns the gains in x.
std::vector<double> gains_in_x(double u, double v, int cycles) {
  KalmanPair pair(Vector6::Constant(u), Vector6::Constant(v), Weighting::oracle);
  std::vector<double> gains;
  for (int i = 0; i < cycles; ++i) {
    gains.push_back(pair.begin_cycle(x_only, Vector6::Constant(u), Vector6::Constant(v))[0]);
    pair.end_cycle({});
  }
  return gains;
}

}  // namespace

TEST_CASE("the forgetting factor halves a sample's weight in ten cycles", "[kalman_pair]") {
  CHECK(forgetting_rate == Approx(0.0693).margin(5e-5));
  CHECK(forgetting_factor == Approx(std::exp(-forgetting_rate)).epsilon(1e-15));
  CHECK(std::pow(forgetting_factor, 10) == Approx(0.5).epsilon(1e-14));
}

TEST_CASE("u = 4, v = 2 settles at P+ = 1.464 and K = 0.732", "[kalman_pair]") {
  KalmanPair pair(Vector6::Constant(4), Vector6::Constant(2), Weighting::oracle);
  for (int i = 0; i < 50; ++i) {
    pair.begin_cycle(x_only, Vector6::Constant(4), Vector6::Constant(2));
    pair.end_cycle({});
  }
  CHECK(pair.gain()[0] == Approx(0.732).margin(1e-3));
  CHECK(pair.covariance()[0] == Approx(1.464).margin(1e-3));
  CHECK(pair.gain()[1] == 0.0);  // not measured
}

TEST_CASE("from P+ = u the gain is within 1 % of its final value in fewer than 6 cycles", "[kalman_pair]") {
  const std::vector<double> K = gains_in_x(4, 2, 60);
  const double final_gain = K.back();
  int cycles = 0;
  while (std::abs(K[cycles] - final_gain) > 0.01 * final_gain) ++cycles;
  CHECK(cycles + 1 < 6);
  CHECK(K[0] == Approx(0.8));  // P- = 2u = 8: K = 8 / 10
}

TEST_CASE("u = 1, v = 0.1 (the line camera at START) settles at K = 0.916, P+ = 0.0916", "[kalman_pair]") {
  const std::vector<double> K = gains_in_x(1, 0.1, 50);
  CHECK(K.back() == Approx(0.916).margin(5e-4));
  KalmanPair pair(Vector6::Constant(1), Vector6::Constant(0.1), Weighting::oracle);
  for (int i = 0; i < 50; ++i) {
    pair.begin_cycle(x_only, Vector6::Constant(1), Vector6::Constant(0.1));
    pair.end_cycle({});
  }
  CHECK(pair.covariance()[0] == Approx(0.0916).margin(5e-5));
}

TEST_CASE("a hole taught at 100 and seen at 115 is estimated at 110.98", "[kalman_pair]") {
  KalmanPair pair(Vector6::Constant(4), Vector6::Constant(2), Weighting::oracle);
  for (int i = 0; i < 50; ++i) {
    pair.begin_cycle(x_only, Vector6::Constant(4), Vector6::Constant(2));
    pair.end_cycle({});
  }
  State hole("HOLE", Correction(), Vector6::Constant(4), Vector6::Constant(0.1));
  hole.teach(Pose(100, 0, 0, 0, 0, 0));
  const Vector6& K = pair.begin_cycle(x_only, Vector6::Constant(4), Vector6::Constant(2));
  const Correction seen(Vector6{15, 0, 0, 0, 0, 0});
  hole.set_estimate(hole.estimate() + Correction(K.cwiseProduct(seen.vector())));
  CHECK(hole.estimate().vector()[0] == Approx(110.98).margin(5e-3));
}

TEST_CASE("the gain is 0 where H = 0 and 1 where v = 0", "[kalman_pair]") {
  KalmanPair pair(Vector6{1, 1, 0, 0, 1, 1}, Vector6{0, 0.5, 0, 0, 0, 0});
  const Vector6 K = pair.begin_cycle(Vector6{1, 1, 1, 0, 0, 1});
  CHECK(K[0] == 1.0);                // v = 0, P- > 0
  CHECK(K[1] == Approx(2.0 / 2.5));  // P- = 2, v = 0.5
  CHECK(K[2] == 0.0);                // P- = v = 0
  CHECK(K[3] == 0.0);                // H = 0
  CHECK(K[4] == 0.0);                // H = 0
  CHECK(K[5] == 1.0);
  pair.end_cycle({});
  CHECK(pair.covariance()[0] == 0.0);  // P+ = (1 - KH) P-
  CHECK(pair.covariance()[4] == 2.0);  // not measured: P+ = P-
}

TEST_CASE("unity weighting keeps K = 1 and estimates no noise", "[kalman_pair]") {
  KalmanPair pair(Vector6::Constant(1), Vector6::Constant(0.1), Weighting::unity);
  CHECK(pair.begin_cycle(x_only) == Vector6::Ones());
  const std::array<Vector6, 2> moves{Vector6{0.8, 0, 0, 0, 0, 0}, Vector6{-0.3, 0, 0, 0, 0, 0}};
  pair.end_cycle(moves);
  CHECK(pair.system_noise() == Vector6::Constant(1));
  CHECK(pair.measurement_noise() == Vector6::Constant(0.1));
  CHECK(pair.mean_system_error()[0] == Approx(0.8 / (1 + forgetting_factor)));
}

TEST_CASE("oracle weighting needs the true noises", "[kalman_pair]") {
  KalmanPair pair(Vector6::Constant(1), Vector6::Constant(0.1), Weighting::oracle);
  CHECK_THROWS_AS(pair.begin_cycle(x_only), std::logic_error);
  CHECK(pair.begin_cycle(x_only, Vector6::Constant(3), Vector6::Constant(1))[0] == Approx(4.0 / 5.0));
  CHECK(pair.system_noise()[0] == 3.0);
}

TEST_CASE("a cycle without moves decays u by 0.95 and v by 0.9 in measured components", "[kalman_pair]") {
  KalmanPair pair(Vector6::Constant(1), Vector6::Constant(0.1));
  pair.begin_cycle(x_only);
  const CycleEstimate estimate = pair.end_cycle({});
  CHECK(estimate.moves == 0);
  CHECK(pair.system_noise()[0] == Approx(0.95));
  CHECK(pair.measurement_noise()[0] == Approx(0.09));
  CHECK(pair.system_noise()[1] == 1.0);
  CHECK(pair.sample_weight() == 1.0);
  CHECK(pair.mean_weight() == 1.0);
}

TEST_CASE("a noise-free pair's gain tends to 1", "[kalman_pair]") {
  // reference-values.md, behaviour: zero moves per cycle once the state is found.
  KalmanPair pair(Vector6::Constant(1), Vector6::Constant(0.1));
  for (int i = 0; i < 100; ++i) {
    pair.begin_cycle(x_only);
    pair.end_cycle({});
  }
  CHECK(pair.begin_cycle(x_only)[0] > 0.99);
}

TEST_CASE("the estimation after moves follows §9 step by step", "[kalman_pair]") {
  const double u0 = 1.0;
  const double v0 = 0.5;
  KalmanPair pair(Vector6::Constant(u0), Vector6::Constant(v0));
  const double K = pair.begin_cycle(x_only)[0];  // P- = 2: K = 0.8
  REQUIRE(K == Approx(0.8));
  const std::array<Vector6, 3> moves{Vector6{2.0, 0, 0, 0, 0, 0}, Vector6{0.5, 0, 0, 0, 0, 0},
                                     Vector6{0.2, 0, 0, 0, 0, 0}};
  const CycleEstimate estimate = pair.end_cycle(moves);
  // D'_j = D_j - K (1 - K)^(j-1) M, M = D_1 = 2.
  const double d1 = 2.0 - 0.8 * 2.0;
  const double d2 = 0.5 - 0.8 * 0.2 * 2.0;
  const double d3 = 0.2 - 0.8 * 0.04 * 2.0;
  const double sample = (d1 * d1 + d2 * d2 + d3 * d3) / 3.0 / (K * K + K * K * K * K);
  const double lambda = forgetting_factor;
  const double Y = lambda + 3;
  const double Yp = lambda + 1;
  const double r = 2.0 / Yp;
  CHECK(estimate.moves == 3);
  CHECK(estimate.system_error[0] == 2.0);
  CHECK(estimate.measurement_noise_sample[0] == Approx(sample));
  CHECK(estimate.estimated == x_only);
  CHECK(pair.sample_weight() == Approx(Y));
  CHECK(pair.mean_weight() == Approx(Yp));
  CHECK(pair.measurement_noise()[0] == Approx((lambda * v0 + 3 * sample) / Y));
  CHECK(pair.mean_system_error()[0] == Approx(r));
  CHECK(pair.system_noise()[0] == Approx((lambda * u0 + (2.0 - r) * (2.0 - r)) / Yp));
  CHECK(pair.covariance()[0] == Approx(0.2 * 2.0));
  // Components not measured learn nothing.
  CHECK(pair.system_noise()[1] == u0);
  CHECK(pair.measurement_noise()[1] == v0);
}

TEST_CASE("a learned pair resumes where it stopped", "[kalman_pair]") {
  KalmanPair pair(Vector6::Constant(1), Vector6::Constant(0.5));
  pair.begin_cycle(x_only);
  const std::array<Vector6, 1> moves{Vector6{1.0, 0, 0, 0, 0, 0}};
  pair.end_cycle(moves);
  KalmanPair resumed(pair.learned(), Weighting::adaptive);
  CHECK(resumed.begin_cycle(x_only) == pair.begin_cycle(x_only));
}

TEST_CASE("weighting modes read and print by name", "[kalman_pair]") {
  CHECK(parse_weighting("oracle") == Weighting::oracle);
  CHECK_FALSE(parse_weighting("kalman").has_value());
  CHECK(to_string(Weighting::unity) == "unity");
}

TEST_CASE("estimators read and print by name: published and filter, no longer history", "[kalman_pair]") {
  CHECK(parse_estimator("published") == Estimator::published);
  CHECK(parse_estimator("filter") == Estimator::filter);
  CHECK(to_string(Estimator::published) == "published");
  CHECK(to_string(Estimator::filter) == "filter");
  CHECK_FALSE(
      parse_estimator("history").has_value());  // removed (docs/model.md, "The history estimator (removed)")
}

TEST_CASE("check: the force sensor at the lay-up START and END would be ignored in o", "[kalman_pair]") {
  const InstalledTask task = test::layup_task();
  const StateTable states = test::layup_states();
  const Sensor& force = *task.find_sensor("force");
  const Actuator& puma = *task.find_actuator("puma");
  const std::array<std::size_t, 1> angle{0};
  for (const char* name : {"START", "END"}) {
    const State& state = *states.find(name);
    const Eigen::Isometry3d X_world_puma = state.estimate().transform();
    const Eigen::Isometry3d X_world_force = *task.sensor_to_world("puma", "force", X_world_puma);
    const Vector6 H = measurement_matrix(force, angle, X_world_force, X_world_puma.translation());
    const Vector6 v = initial_measurement_noise(X_world_force.linear(), force.noise(), puma.initial_noise());
    INFO(name);
    CHECK(v[3] == Approx(1.0 + puma.initial_noise()[3]));
    // The pivot's offset makes y and z measured too (with gain 0.997: u = 1 there); the turn
    // about x, where START and END have zero system noise, starts at gain 0.
    const Vector6 K = initial_gain(state.system_noise(), v, H);
    CHECK(K[1] == Approx(2.0 / (2.0 + puma.initial_noise()[1])));
    CHECK(K[3] == 0.0);
    CHECK(ignored_components(state.system_noise(), v, H) == std::vector<int>{3});
  }
  // The camera at START is not ignored: K = 2 / (2 + 0.1 + actuator noise) in x.
  const Sensor& camera = *task.find_sensor("camera");
  const std::array<std::size_t, 2> edges{0, 1};
  const State& start = *states.find("start");
  const Eigen::Isometry3d X_world_puma = start.estimate().transform();
  const Eigen::Isometry3d X_world_camera = *task.sensor_to_world("puma", "camera", X_world_puma);
  const Vector6 H = measurement_matrix(camera, edges, X_world_camera, X_world_puma.translation());
  const Vector6 v = initial_measurement_noise(X_world_camera.linear(), camera.noise(), puma.initial_noise());
  CHECK(ignored_components(start.system_noise(), v, H).empty());
}

}  // namespace slp
