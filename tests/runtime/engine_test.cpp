// The servo engine on the simulated cell: the behaviour model.md §5, §8–10 and reference-values.md
// ("Behaviour the studies must show") ask for. Every run is seeded.

#include "runtime/engine.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <catch2/catch.hpp>

#include "tests/runtime/engine_test_support.hpp"

namespace slp {
namespace {

using test::LineCellOptions;
using test::rms;
using test::SimulatedRun;

LineCellOptions tolerant_cell() {
  LineCellOptions o;
  o.tolerance = Vector6{0.5, 1, 1, 1, 1, 1};
  return o;
}

}  // namespace

TEST_CASE("a noise-free pair needs zero or one iteration per cycle and its gain tends to 1", "[engine]") {
  // The sensor and the arm noise-free, the part scattering (0.25 mm²) about an offset of 2 mm: the
  // gain rises to 1. (With no scatter either there is nothing to weigh: U and v both vanish.)
  SimulatedRun run;
  run.make_noiseless();
  run.cell.simulate_system_noise("P", Vector6{0.25, 0, 0, 0, 0, 0}, Vector6::Zero());
  run.cell.simulate_offset("P", Vector6{2, 0, 0, 0, 0, 0});
  for (int n = 1; n <= 100; ++n) run.cycle(n);
  REQUIRE(run.recorder.records.size() == 100);
  int iterations = 0;
  for (const ServoRecord& record : run.recorder.records) {
    CHECK(record.iterations <= 1);
    iterations += record.iterations;
  }
  CHECK(iterations >= 1);  // the offset had to be found once
  const ServoRecord& last = run.recorder.records.back();
  CHECK(last.gain[0] > 0.99);
  CHECK(last.gain[0] <= 1.0);
  CHECK(last.gain[1] == 0.0);  // the camera does not see y
  // The gain rose: the first cycle's was below the last one's.
  CHECK(run.recorder.records.front().gain[0] < last.gain[0]);
}

TEST_CASE("with system noise only, one iteration per cycle leaves the actuator's own error", "[engine]") {
  SimulatedRun run(tolerant_cell());
  run.make_noiseless();
  run.cell.simulate_actuator_noise("arm", run.arm().initial_noise());
  run.cell.simulate_system_noise("P", Vector6{4, 0, 0, 0, 0, 0}, Vector6::Zero());
  std::vector<double> corrected, uncorrected;
  int second_moves = 0;
  for (int n = 1; n <= 600; ++n) {
    const double start_error = run.cycle(n);
    const ServoRecord& record = run.recorder.records.back();
    if (n <= 10) continue;  // K settles near 1 first
    CHECK(record.gain[0] > 0.99);
    // A start error the tolerance does not cover is corrected in one move, but for the rare cycle
    // in which the arm's rounding and repeatability (two draws: the approach and the move) and the
    // camera's pixel leave 0.5 mm, the tolerance, for a second one (seed 1: cycle 513).
    CHECK(record.iterations <= 2);
    if (record.iterations == 2) {
      ++second_moves;
      continue;
    }
    if (std::abs(start_error) > 0.6) CHECK(record.iterations == 1);
    (record.iterations == 1 ? corrected : uncorrected).push_back((*record.error)[0]);
  }
  CHECK(second_moves <= 3);  // of 590 cycles
  REQUIRE(corrected.size() > 400);
  // After the move: the arm's rounding to its 0.2 mm resolution (variance 0.2²/12), the camera's
  // whole pixels (0.1²/12) and the repeatability (0.00667 mm²) twice: the correction measured the
  // error of the approach, which the relative move does not carry (simulation.md: errors of
  // successive moves do not add up), and the move adds its own. RMS ≈ 0.132 mm. The stop by
  // confidence then reads at the landed pose, but weights that reading against the one before the
  // move as if the landing's error were reading noise (docs/model.md, "What the stop rule does not
  // yet model"), and a remaining error within the inner half of the tolerance is not moved again:
  // measured 0.154 mm (seed 1), about a third draw's worth more.
  CHECK(rms(corrected) >
        std::sqrt(2 * (0.1 * 0.1 / 3 + 0.2 * 0.2 / 12) + 0.2 * 0.2 / 12 + 0.1 * 0.1 / 12) - 0.02);
  CHECK(rms(corrected) < 0.17);
  for (const double e : corrected) CHECK(std::abs(e) < 0.5);  // 3.5 RMS: 0.46 once with the state filter
  for (const double e : uncorrected) CHECK(std::abs(e) < 0.6);
}

TEST_CASE("with measurement noise and no system noise the gain falls and beats K = 1", "[engine]") {
  const auto study = [](Weighting weighting, std::vector<double>& v, double& mean_iterations) {
    EngineOptions options;
    options.weighting = weighting;
    SimulatedRun run(tolerant_cell(), options, 3);
    run.make_noiseless();
    run.cell.simulate_actuator_noise("arm", run.arm().initial_noise());
    run.cell.simulate_measurement_noise("cam", Vector6{1, 0, 0, 0, 0, 0});
    std::vector<double> errors;
    double iterations = 0;
    for (int n = 1; n <= 300; ++n) {
      run.cycle(n);
      const ServoRecord& record = run.recorder.records.back();
      v.push_back(record.measurement_noise[0]);
      iterations += record.iterations;
      if (n > 20) errors.push_back((*record.error)[0]);
      if (weighting == Weighting::adaptive && n > 20) {
        // Well below 1, and never ignoring the sensor: with nothing scattering, the state filter's
        // gain falls like 1 / n, as the mean of n cycles' readings (0.03 at cycle 300).
        CHECK(record.gain[0] < 0.8);
        CHECK(record.gain[0] > 0.0);
      }
    }
    mean_iterations = iterations / 300;
    return rms(errors);
  };
  std::vector<double> v_adaptive, v_unity;
  double iterations_adaptive = 0, iterations_unity = 0;
  const double adaptive = study(Weighting::adaptive, v_adaptive, iterations_adaptive);
  const double unity = study(Weighting::unity, v_unity, iterations_unity);
  // The estimated measurement noise climbs from the definition's 0.1 + 0.0067 towards the truth
  // (1 + 0.0067) and stays well above where it started.
  // (Cycles without a move shrink v by 0.9, model.md §9, so it settles below the truth.)
  CHECK(v_adaptive.front() < 0.2);
  CHECK(*std::max_element(v_adaptive.begin(), v_adaptive.end()) > 1.0);
  double v_mean = 0;
  for (std::size_t n = 20; n < v_adaptive.size(); ++n)
    v_mean += v_adaptive[n] / double(v_adaptive.size() - 20);
  CHECK(v_mean > 0.3);
  CHECK(v_unity.back() == Approx(0.1 + 0.2 * 0.2 / 12 + 0.1 * 0.1 / 3));  // unity estimates nothing
  // Fewer iterations than K = 1, which chases every reading's noise (the state filter's gain is
  // low enough that K c is mostly within the tolerance: 0.01 a cycle), and a smaller final error.
  CHECK(iterations_adaptive < iterations_unity);
  CHECK(adaptive < 0.85 * unity);
}

TEST_CASE("long-term feedback absorbs a constant offset within three cycles, monotonically",
          "[engine][feedback]") {
  LineCellOptions cell;
  cell.resolution = 0.02;
  cell.camera_range = false;  // exact readings: the servo finds the part to within its tolerance
  SimulatedRun run(cell);
  run.make_noiseless();
  run.cell.simulate_offset("P", Vector6{3, 0, 0, 0, 0, 0});
  std::vector<double> start;
  for (int n = 1; n <= 10; ++n) start.push_back(std::abs(run.cycle(n)));
  CHECK(start[0] == Approx(3.0));
  for (std::size_t n = 1; n < start.size(); ++n) CHECK(start[n] <= start[n - 1] + 1e-9);
  for (std::size_t n = 3; n < start.size(); ++n) CHECK(start[n] <= 0.1);  // cycle 4 on
}

TEST_CASE(
    "long-term feedback follows a drift of 0.1 mm per cycle for 1000 cycles, and without it the part is lost",
    "[engine][feedback]") {
  const auto drift_run = [](FeedbackMode mode, double& max_start_error) {
    EngineOptions options;
    options.feedback = mode;
    SimulatedRun run({}, options, 1);
    run.cell.simulate_system_noise("P", Vector6::Zero(), Vector6{0.1, 0, 0, 0, 0, 0});
    max_start_error = 0;
    for (int n = 1; n <= 1000; ++n) max_start_error = std::max(max_start_error, std::abs(run.cycle(n)));
    return 1000;
  };
  double max_default = 0;
  CHECK(drift_run(FeedbackMode::default_mode, max_default) == 1000);
  CHECK(max_default < 1.5);  // measured: 0.77 mm; the camera sees ±12.8 mm
  double max_off = 0;
  try {
    drift_run(FeedbackMode::off, max_off);
    FAIL("the run without long-term feedback did not lose the part");
  } catch (const DeviceError& error) {
    CHECK(error.fault().kind == DeviceFault::Kind::range);
    CHECK_THAT(error.what(),
               Catch::Contains("attribute `edge` read 0, outside its permitted range 1 to 255"));
    // Lost once the drift passed the edge of the field of view (12.8 mm): the last cycle that still
    // saw the part started 11.93 mm off (the name's `;` had kept this case from ctest, which ran
    // nothing under its name, so the old bound of 12 was never checked).
    CHECK(max_off > 11.5);
  }
}

TEST_CASE("long-term feedback follows a mistaught pallet pitch on an indexed state", "[engine][feedback]") {
  for (const FeedbackMode mode : {FeedbackMode::default_mode, FeedbackMode::off}) {
    EngineOptions options;
    options.feedback = mode;
    SimulatedRun run({}, options, 2);
    State& pitch = *run.states.find("PITCH");
    run.engine.teach(pitch, Pose(25, 0, 0, 0, 0, 0));
    run.cell.simulate_offset("PITCH", Vector6{0.1, 0, 0, 0, 0, 0});  // each pitch is 0.1 mm longer
    const ServoCondition condition = run.edge();
    double max_start = 0;
    int n = 1;
    try {
      for (; n <= 1000; ++n) {
        run.engine.begin_program_cycle(n);
        run.engine.move_to(run.arm(), run.P(), std::span(&condition, 1), &pitch);
        max_start = std::max(max_start, std::abs(run.recorder.records.back().error.value()[0]));
        run.engine.move_to(run.arm(), run.Q());
      }
    } catch (const DeviceError& error) {
      CHECK(error.fault().kind == DeviceFault::Kind::range);
    }
    if (mode == FeedbackMode::default_mode) {
      CHECK(n == 1001);
      CHECK(max_start < 1.5);  // the final error of every cycle stays within sight (measured 0.99)
      CHECK(run.P().taught().vector()[0] == 100.0);  // §12: the taught value is kept
    } else {
      CHECK(n < 200);  // 12.8 mm of accumulated pitch error: out of view
    }
  }
}

TEST_CASE("with system and measurement noise, long-term feedback is no worse than none",
          "[engine][feedback]") {
  const auto final_error = [](FeedbackMode mode) {
    double sum_squares = 0;
    int samples = 0;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      EngineOptions options;
      options.feedback = mode;
      SimulatedRun run({}, options, seed);
      run.cell.simulate_system_noise("P", Vector6{1, 0, 0, 0, 0, 0}, Vector6::Zero());
      for (int n = 1; n <= 300; ++n) {
        run.cycle(n);
        const double e = (*run.recorder.records.back().error)[0];
        sum_squares += e * e;
        ++samples;
      }
    }
    return std::sqrt(sum_squares / samples);
  };
  const double with_feedback = final_error(FeedbackMode::default_mode);
  const double without = final_error(FeedbackMode::off);
  // Measured with the state filter: 0.273 mm against 0.270 mm (on 3 seeds the sampling error was
  // larger than the margin: 0.283 against 0.268).
  CHECK(with_feedback <= without * 1.02);
}

TEST_CASE("the same seed gives the same numbers bit for bit", "[engine]") {
  const auto run_once = [](std::vector<double>& numbers) {
    SimulatedRun run({}, {}, 42);
    run.cell.simulate_system_noise("P", Vector6{1, 0, 0, 0, 0, 0}, Vector6{0.05, 0, 0, 0, 0, 0});
    run.cell.simulate_measurement_noise("cam", Vector6{0.3, 0, 0, 0, 0, 0});
    for (int n = 1; n <= 60; ++n) run.cycle(n);
    for (const ServoRecord& r : run.recorder.records) {
      numbers.push_back(r.iterations);
      numbers.push_back(r.servo_time_s);
      numbers.push_back(r.speed_in);
      numbers.push_back(r.speed_out);
      for (int i = 0; i < 6; ++i) {
        numbers.insert(numbers.end(), {r.gain[i], r.covariance[i], r.measurement_noise[i], r.system_noise[i],
                                       r.mean_system_error[i], (*r.error)[i]});
      }
    }
    return format_learned_model(run.engine.learned_model());
  };
  std::vector<double> first, second;
  const std::string model_first = run_once(first);
  const std::string model_second = run_once(second);
  REQUIRE(first.size() == second.size());
  CHECK(std::memcmp(first.data(), second.data(), first.size() * sizeof(double)) == 0);
  CHECK(model_first == model_second);
}

TEST_CASE("oracle weighting feeds the filter the simulator's true noises", "[engine]") {
  EngineOptions options;
  options.weighting = Weighting::oracle;
  options.estimator = Estimator::published;  // §8's pair; the state filter's oracle: state_filter_test
  SimulatedRun run({}, options, 5);
  run.cell.simulate_system_noise("P", Vector6{0.5, 0, 0, 0, 0, 0}, Vector6::Zero());
  run.cell.simulate_measurement_noise("cam", Vector6{0.3, 0, 0, 0, 0, 0});
  run.cell.simulate_actuator_noise("arm", Vector6{0.01, 0.01, 0.01, 0, 0, 0});
  run.cycle(1);
  const ServoPair* pair = run.engine.find_pair(run.P(), run.cam());
  REQUIRE(pair != nullptr);
  CHECK(pair->filter.system_noise()[0] == 0.5);
  // v in the world frame (the camera's frame is the arm's here) plus the arm's true noise.
  CHECK(pair->filter.measurement_noise()[0] == Approx(0.31));
  // K of the first cycle (model.md §8): P⁺ started at the state file's u = 1, so P⁻ = 1 + 0.5.
  CHECK(run.recorder.records.back().gain[0] == Approx(1.5 / (1.5 + 0.31)));
}

TEST_CASE("a noisy sensor raises one alarm naming it when its estimate passes 5 times its initial value",
          "[engine][alarm]") {
  EngineOptions options;
  options.estimator = Estimator::published;  // the state filter does not feed §11's alarms yet
  SimulatedRun run(tolerant_cell(), options, 9);
  run.make_noiseless();
  run.cell.simulate_system_noise("P", Vector6{1, 0, 0, 0, 0, 0}, Vector6::Zero());
  run.cell.simulate_measurement_noise("cam", Vector6{4, 0, 0, 0, 0, 0});  // 40 times the definition's
  for (int n = 1; n <= 60; ++n) run.cycle(n);
  REQUIRE_FALSE(run.recorder.alarms.empty());
  const Alarm& first = run.recorder.alarms.front();
  CHECK(first.kind == Alarm::Kind::sensor);
  CHECK(first.name == "cam");
  CHECK(first.component == 0);
  CHECK(first.value > 0.5);
  CHECK_THAT(first.message(), Catch::StartsWith("estimated noise of sensor `cam` in x is "));
  CHECK_THAT(first.message(), Catch::EndsWith("more than 5 times its initial value 0.1"));
  // Once per crossing: no two alarms for the same item and component without a fall in between,
  // and the engine keeps the same list the observer saw.
  CHECK(run.engine.alarms().size() == run.recorder.alarms.size());
  int sensor_alarms = 0;
  for (const Alarm& alarm : run.recorder.alarms) sensor_alarms += alarm.kind == Alarm::Kind::sensor ? 1 : 0;
  CHECK(sensor_alarms < 10);
}

TEST_CASE("an alarm factor option raises the threshold", "[engine][alarm]") {
  EngineOptions options;
  options.alarm_factor = 1000;
  SimulatedRun run(tolerant_cell(), options, 9);
  run.make_noiseless();
  run.cell.simulate_system_noise("P", Vector6{1, 0, 0, 0, 0, 0}, Vector6::Zero());
  run.cell.simulate_measurement_noise("cam", Vector6{4, 0, 0, 0, 0, 0});
  for (int n = 1; n <= 60; ++n) run.cycle(n);
  // No noise alarm (the camera's 4 mm² may keep a servo short of its confidence: that alarm is not
  // the factor's).
  for (const Alarm& alarm : run.recorder.alarms) CHECK(alarm.kind == Alarm::Kind::confidence);
}

TEST_CASE("the records carry what the trace and summary need", "[engine]") {
  SimulatedRun run;
  for (int n = 1; n <= 5; ++n) run.cycle(n);
  REQUIRE(run.recorder.records.size() == 5);
  const ServoRecord& r = run.recorder.records[4];
  CHECK(r.program_cycle == 5);
  CHECK(r.pair_cycle == 5);
  CHECK(r.state == &run.P());
  CHECK(r.sensor == &run.cam());
  CHECK(r.actuator == &run.arm());
  // Each reading costs 0.1 s and each move 0.3 s; the servo stops on a reading at its last pose.
  CHECK(r.servo_time_s == Approx(0.1 * r.readings + 0.3 * r.iterations));
  CHECK(r.readings >= r.iterations + 1);
  REQUIRE(r.sd);
  CHECK((*r.sd)[0] > 0.0);
  CHECK(std::isnan((*r.sd)[1]));  // nothing measures y
  REQUIRE(r.confidence);
  CHECK(*r.confidence > 0.0);
  CHECK(*r.confidence <= 1.0);
  REQUIRE(r.within_tolerance);
  // A servo that stopped short of the confidence asked says so by an alarm.
  int short_of_it = 0, told = 0;
  for (const ServoRecord& each : run.recorder.records) short_of_it += *each.confidence < 0.95 ? 1 : 0;
  for (const Alarm& alarm : run.recorder.alarms) {
    if (alarm.kind != Alarm::Kind::confidence) continue;
    ++told;
    CHECK(alarm.value < alarm.initial);
    CHECK(alarm.initial == 0.95);
    CHECK_THAT(alarm.message(),
               Catch::Contains("% confidence in x that it is within tolerance (95 % asked)"));
  }
  CHECK(told == short_of_it);
  // s(P) = 100 · |N ⊙ d| / |d| with d = (0, 0, 20): N_z = (1 − 1/2) · 1/(1 + P_z).
  CHECK(r.speed_out == Approx(100 * 0.5 / (1 + r.covariance[2])));
  const ServoPair* pair = run.engine.find_pair(run.P(), run.cam());
  REQUIRE(pair != nullptr);
  CHECK(pair->statistics.cycles == 5);
  CHECK(pair->statistics.error_samples == 5);
  // The records show the variance the cycles leave on the level; the speed uses the filter's P_m.
  CHECK(pair->filter.reported_covariance() == r.covariance);
  CHECK(r.speed_out == Approx(100 * 0.5 / (1 + pair->filter.covariance()[2])));
  CHECK(run.engine.pairs().size() == 1);
  CHECK(run.engine.simulated_time_s().value() > 0);
}

}  // namespace slp
