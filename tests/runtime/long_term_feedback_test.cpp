#include "runtime/long_term_feedback.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include <catch2/catch.hpp>

#include "runtime/kalman_pair.hpp"
#include "runtime/random.hpp"

namespace slp {
namespace {

// A scripted cell, x only: each cycle the true location is `truth(cycle)`, the servo starts at the
// state's estimate and finds the error, and long-term feedback gives the next estimate. The
// state is the lay-up START: system noise (1, 1, 1, 0, 0, 0), tolerance 0.1 mm in x.
struct Script {
  FeedbackMode mode = FeedbackMode::default_mode;
  int cycles = 20;
  std::function<double(int)> truth = [](int) { return 1.0; };  // mm, cycle from 1
  double measurement_noise = 0.0;                              // true variance of a reading, mm²
  double system_noise = 0.0;    // true variance of the location about truth(cycle), mm²
  double sensor_noise = 0.0;    // the definition's sensor noise: the pair's initial v
  bool iterate = false;         // false: one move finds the whole error; true: servo as model.md §5
  double resolution = 0.0;      // actuator resolution, mm (moves are rounded to it)
  double tolerance = 0.1;       // mm
  double field_of_view = 12.8;  // ± mm the sensor sees
  std::uint64_t seed = 1;
};

struct Outcome {
  std::vector<double> start_error;  // true location − estimate, at each cycle start
  std::vector<double> final_error;  // pose after the servo − true location
  int first_lost_cycle = 0;         // 0: never
};

Outcome play(const Script& script) {
  const Vector6 H{1, 0, 0, 0, 0, 0};
  KalmanPair pair(Vector6{1, 1, 1, 0, 0, 0}, Vector6::Constant(script.sensor_noise));
  LongTermFeedback feedback(script.mode);
  Random random(script.seed);
  Pose X_state;  // taught at the origin
  std::vector<Vector6> moves;
  moves.reserve(100);
  Outcome outcome;
  for (int cycle = 1; cycle <= script.cycles; ++cycle) {
    const double truth = random.normal(script.truth(cycle), script.system_noise);
    const Pose X_start = X_state;
    outcome.start_error.push_back(truth - X_start.vector()[0]);
    const Vector6& K = pair.begin_cycle(H);
    moves.clear();
    double x = X_start.vector()[0];
    for (int j = 0; j < 100; ++j) {
      const double error = truth - x;
      if (std::abs(error) > script.field_of_view) {
        if (outcome.first_lost_cycle == 0) outcome.first_lost_cycle = cycle;
        break;
      }
      const double reading_error = error + random.normal(0.0, script.measurement_noise);
      if (reading_error == 0.0) break;  // met
      double D = K[0] * reading_error;
      if (std::abs(D) < script.tolerance || std::abs(D) < script.resolution) break;
      if (script.resolution > 0) D = std::round(D / script.resolution) * script.resolution;
      x += D;
      moves.push_back(Vector6{D, 0, 0, 0, 0, 0});
      if (!script.iterate) break;
    }
    pair.end_cycle(moves);
    outcome.final_error.push_back(x - truth);
    const Pose X_found(x, 0, 0, 0, 0, 0);
    X_state = feedback.next_estimate(X_start, X_found, pair.mean_system_error());
  }
  return outcome;
}

double max_abs(const std::vector<double>& v, std::size_t from = 0) {
  double m = 0;
  for (std::size_t i = from; i < v.size(); ++i) m = std::max(m, std::abs(v[i]));
  return m;
}

double rms(const std::vector<double>& v) {
  double s = 0;
  for (const double e : v) s += e * e;
  return std::sqrt(s / static_cast<double>(v.size()));
}

}  // namespace

TEST_CASE("feedback modes read and print by name", "[long_term_feedback]") {
  CHECK(parse_feedback_mode("default") == FeedbackMode::default_mode);
  CHECK(parse_feedback_mode("thesis") == FeedbackMode::thesis);
  CHECK_FALSE(parse_feedback_mode("on").has_value());
  CHECK(to_string(FeedbackMode::off) == "off");
}

TEST_CASE("the default gains start as a least-squares line and settle on fading memory",
          "[long_term_feedback]") {
  CHECK(default_feedback_gains(1).level == 1.0);
  CHECK(default_feedback_gains(1).trend == 0.0);
  CHECK(default_feedback_gains(2).level == 1.0);
  CHECK(default_feedback_gains(2).trend == 0.0);
  CHECK(default_feedback_gains(3).level == Approx(10.0 / 12.0));
  CHECK(default_feedback_gains(3).trend == 1.0);
  const double theta = std::exp2(-1.0 / feedback_half_life_cycles);
  CHECK(default_feedback_gains(1000).level == Approx(1 - theta * theta));
  CHECK(default_feedback_gains(1000).trend == Approx((1 - theta) * (1 - theta)));
  // 1 − θ² = 1 − λ: the level's final gain is the weight of the newest sample in §9.
  CHECK(1 - theta * theta == Approx(1 - forgetting_factor));
}

TEST_CASE("off leaves the estimate alone and thesis adds r-hat", "[long_term_feedback]") {
  LongTermFeedback off(FeedbackMode::off);
  CHECK(off.next_estimate(Pose(1, 2, 3, 0, 0, 0), Pose(5, 2, 3, 0, 0, 0), Vector6::Ones()) ==
        Pose(1, 2, 3, 0, 0, 0));
  LongTermFeedback thesis(FeedbackMode::thesis);
  const Pose next =
      thesis.next_estimate(Pose(1, 2, 3, 0, 0, 0), Pose(5, 2, 3, 0, 0, 0), Vector6{0.5, 0, 0, 0, 0, 0});
  CHECK(next.vector()[0] == Approx(1.5));
}

TEST_CASE("thesis feedback rings on a constant 1 mm offset", "[long_term_feedback]") {
  Script script;
  script.mode = FeedbackMode::thesis;
  script.cycles = 40;
  script.tolerance = 0.0;  // the published figures: the servo finds every remaining error
  const Outcome outcome = play(script);
  // model.md §10: the remaining error at the start of cycles 2, 3, 4, ...
  CHECK(outcome.start_error[0] == 1.0);
  CHECK(outcome.start_error[1] == Approx(0.483).margin(5e-4));
  CHECK(outcome.start_error[2] == Approx(-0.022).margin(5e-4));
  CHECK(outcome.start_error[3] == Approx(-0.381).margin(5e-4));
  CHECK(outcome.start_error[4] == Approx(-0.57).margin(5e-3));
  CHECK(outcome.start_error[5] == Approx(-0.61).margin(5e-3));
  CHECK(outcome.start_error[6] == Approx(-0.54).margin(5e-3));
  // Still swinging after fifteen cycles: both signs, and well outside the tolerance.
  const auto late_begin = outcome.start_error.begin() + 15;
  CHECK(*std::max_element(late_begin, outcome.start_error.end()) > 0.1);
  CHECK(*std::min_element(late_begin, outcome.start_error.end()) < -0.1);
}

TEST_CASE("default feedback absorbs a constant offset monotonically within 3 cycles",
          "[long_term_feedback]") {
  for (const bool iterate : {false, true}) {
    for (const double offset : {1.0, -3.7, 10.0}) {
      Script script;
      script.truth = [offset](int) { return offset; };
      script.iterate = iterate;
      script.sensor_noise = iterate ? 0.1 : 0.0;  // the camera's defined noise: K < 1 at first
      script.resolution = iterate ? 0.2 : 0.0;
      const Outcome outcome = play(script);
      INFO("offset " << offset << (iterate ? ", iterating servo" : ", one-move servo"));
      for (std::size_t i = 1; i < outcome.start_error.size(); ++i) {
        CHECK(std::abs(outcome.start_error[i]) <= std::abs(outcome.start_error[i - 1]));
      }
      // -3.7 mm is 18.5 resolution steps: the best the puma reaches is half a step, 0.1 mm (the
      // tolerance), up to rounding.
      CHECK(max_abs(outcome.start_error, 3) <= script.tolerance + 1e-12);
    }
  }
}

TEST_CASE("default feedback follows a drift of 0.1 mm per cycle with bounded lag", "[long_term_feedback]") {
  for (const bool iterate : {false, true}) {
    Script script;
    script.cycles = 1000;
    script.truth = [](int cycle) { return 0.1 * cycle; };
    script.iterate = iterate;
    script.sensor_noise = iterate ? 0.1 : 0.0;
    script.resolution = iterate ? 0.2 : 0.0;
    const Outcome outcome = play(script);
    INFO((iterate ? "iterating servo" : "one-move servo"));
    CHECK(outcome.first_lost_cycle == 0);
    const double lag = max_abs(outcome.start_error);
    WARN("drift 0.1 mm/cycle, " << (iterate ? "iterating servo, resolution 0.2" : "one-move servo")
                                << ": max |error at cycle start| " << lag << " mm, after cycle 100 "
                                << max_abs(outcome.start_error, 100) << " mm");
    CHECK(lag <= 0.5);
    // Without long-term feedback the part drifts out of view: 12.8 mm after 128 cycles.
    script.mode = FeedbackMode::off;
    CHECK(play(script).first_lost_cycle == 129);
  }
}

TEST_CASE("default feedback follows a drift through system and measurement noise", "[long_term_feedback]") {
  Script script;
  script.cycles = 1000;
  script.truth = [](int cycle) { return 0.1 * cycle; };
  script.iterate = true;
  script.system_noise = 0.25;
  script.measurement_noise = 0.1;
  script.sensor_noise = 0.1;
  script.resolution = 0.2;
  const Outcome outcome = play(script);
  CHECK(outcome.first_lost_cycle == 0);
  WARN("drift 0.1 mm/cycle with noise (0.25, 0.1 mm²): max |error at cycle start| "
       << max_abs(outcome.start_error) << " mm");
  CHECK(max_abs(outcome.start_error) < 4.0);
}

TEST_CASE("with noise, default feedback ends no worse than feedback off", "[long_term_feedback]") {
  // The lay-up camera at START: system noise 1 mm², camera noise 0.1 mm², 0.2 mm resolution.
  for (const double offset : {0.0, 2.0}) {
    std::vector<double> final_default;
    std::vector<double> final_off;
    for (std::uint64_t seed = 1; seed <= 200; ++seed) {
      Script script;
      script.cycles = 30;
      script.truth = [offset](int) { return offset; };
      script.iterate = true;
      script.system_noise = 1.0;
      script.measurement_noise = 0.1;
      script.sensor_noise = 0.1;
      script.resolution = 0.2;
      script.seed = seed;
      const Outcome with_feedback = play(script);
      script.mode = FeedbackMode::off;
      const Outcome without = play(script);
      final_default.insert(final_default.end(), with_feedback.final_error.begin(),
                           with_feedback.final_error.end());
      final_off.insert(final_off.end(), without.final_error.begin(), without.final_error.end());
    }
    WARN("offset " << offset << " mm with noise: final error RMS default " << rms(final_default)
                   << " mm, off " << rms(final_off) << " mm");
    CHECK(rms(final_default) <= rms(final_off));
  }
}

}  // namespace slp
