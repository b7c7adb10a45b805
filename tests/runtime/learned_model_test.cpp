// The learned-model file (model.md §13, files.md): text and back bit for bit, versioned, rejected
// when it belongs to other definitions, and never torn, even when the writer is killed.

#include "runtime/learned_model.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>

#include "tests/runtime/engine_test_support.hpp"

namespace slp {
namespace {

namespace fs = std::filesystem;

fs::path temporary_path(const std::string& name) {
  return fs::temp_directory_path() / ("slp_" + name + "_" + std::to_string(::getpid()));
}

LearnedModel sample_model() {
  LearnedModel model;
  model.task_fingerprint = 0x0123456789abcdefULL;
  model.states_fingerprint = 0xfedcba9876543210ULL;
  model.program_cycles = 17;
  LearnedModel::StateEntry state;
  state.name = "START";
  state.estimate = Pose(450.1, -0.1, 150, 0, 1e-300, -179.99999999999997);
  state.noise = Vector6{1, 0.1, 1.0 / 3.0, 0, 0, 2.5e-7};
  state.feedback.cycles = 17;
  state.feedback.trend = Vector6{0.1, 0, 0, 0, 0, -0.0};
  model.states.push_back(state);
  LearnedModel::PairEntry pair;
  pair.state = "START";
  pair.actuator = "puma";
  pair.sensor = "camera";
  pair.cycles = 17;
  pair.filter = {
      Vector6::Constant(0.0916), Vector6::Ones(), Vector6::Constant(0.1), Vector6::Constant(-0.02), 9.7, 9.2};
  // The state filter's channel of the pair's attribute 0: two cycles held, in one group.
  ChannelSnapshot channel;
  channel.channel = 0;
  channel.state.started = true;
  channel.state.noise = {0.25, 1.0 / 3.0};
  channel.state.covariance << 0.0125, -1e-3, -1e-3, 2.5e-5;
  channel.state.level_prior = 4.0;
  channel.state.drift = -0.001;
  channel.state.origin = 0.7;
  channel.state.cycles = 2;
  NoiseLikelihood::Snapshot& l = channel.likelihood;
  l.prior = {1.0, 0.1};
  l.estimate = channel.state.noise;
  l.cycles = {{2, 0.75, 0.045, 1.0, -1.0}, {3, 0.5617, 0.125, 2.0, -1.0}};
  l.level = 0.65, l.drift = -0.19, l.t_origin = 1.0, l.y_origin = 0.75, l.since_rebuild = 1;
  l.groups = {{4, 0, 2, {1, 0, 0, 0, 0, 0, 0.045}}, {7, 1, 3, {1, 1, 1, -0.1883, -0.1883, 0.0355, 0.125}}};
  pair.channels = LearnedModel::PairEntry::Channels{StateFilterSettings{}, {channel}};
  model.pairs.push_back(pair);
  pair.state.clear();  // an (actuator, sensor) pair, without channels
  pair.channels.reset();
  model.pairs.push_back(pair);
  model.sensors.push_back({"camera", Vector6{0.1, 0, 0, 0, 0, 0}});
  model.actuators.push_back({"puma", Vector6::Constant(1.0 / 150)});
  return model;
}

void check_same(const Vector6& a, const Vector6& b) {
  CHECK(std::memcmp(a.data(), b.data(), sizeof(double) * 6) == 0);
}

std::string error_of_parse(const std::string& text) {
  try {
    parse_learned_model(text, "model.slpm");
  } catch (const LearnedModelError& error) {
    return error.what();
  }
  return "no error";
}

// The error of parsing `text` with its first `from` replaced by `to`.
std::string error_of_parse_with(std::string text, const std::string& from, const std::string& to) {
  REQUIRE(text.find(from) != std::string::npos);
  text.replace(text.find(from), from.size(), to);
  return error_of_parse(text);
}

}  // namespace

TEST_CASE("a learned model reads back exactly as it was written", "[learned-model]") {
  const LearnedModel model = sample_model();
  const std::string text = format_learned_model(model);
  CHECK_THAT(text, Catch::StartsWith("SLP learned model, format 4\n"));
  CHECK_THAT(text, Catch::Contains("\ntask 0123456789abcdef\nstates fedcba9876543210\n"));
  CHECK_THAT(text, Catch::Contains("\npair - puma camera cycles 17 P "));
  CHECK_THAT(text, Catch::Contains(" Y 9.7 Y' 9.2\n"));  // the pair line ends there: no history
  CHECK_THAT(text, !Catch::Contains("history"));
  CHECK_THAT(text, Catch::EndsWith("\nend\n"));
  const LearnedModel back = parse_learned_model(text, "model.slpm");
  CHECK(back.task_fingerprint == model.task_fingerprint);
  CHECK(back.states_fingerprint == model.states_fingerprint);
  CHECK(back.program_cycles == 17);
  REQUIRE(back.states.size() == 1);
  check_same(back.states[0].estimate.vector(), model.states[0].estimate.vector());
  check_same(back.states[0].noise, model.states[0].noise);
  check_same(back.states[0].feedback.trend, model.states[0].feedback.trend);
  REQUIRE(back.pairs.size() == 2);
  CHECK(back.pairs[1].state.empty());
  check_same(back.pairs[0].filter.covariance, model.pairs[0].filter.covariance);
  check_same(back.pairs[0].filter.mean_system_error, model.pairs[0].filter.mean_system_error);
  CHECK(back.pairs[0].filter.sample_weight == 9.7);
  CHECK(back.pairs[0].filter.mean_weight == 9.2);
  check_same(back.pairs[0].filter.system_noise, model.pairs[0].filter.system_noise);
  check_same(back.pairs[0].filter.measurement_noise, model.pairs[0].filter.measurement_noise);
  check_same(back.actuators[0].noise, model.actuators[0].noise);
  REQUIRE(back.pairs[0].channels);
  CHECK_FALSE(back.pairs[1].channels);
  CHECK_THAT(text, Catch::Contains("\nchannels adaptive level\nchannel 0 cycles 2 noise 0.25 "));
  CHECK_THAT(text, Catch::Contains(" level-prior 4 drift-prior estimated drift -0.001 origin 0.7\n"));
  CHECK_THAT(text, Catch::Contains(
                       "\ngroup 0 slot 7 side 1 readings 3 moments 1 1 1 -0.1883 -0.1883 0.0355 0.125\n"));
  CHECK_THAT(text, Catch::Contains("\nheld 0 2 3 0.5617 0.125 -1\n"));
  const ChannelSnapshot& channel = back.pairs[0].channels->channels.at(0);
  CHECK(channel.state.level_prior == 4.0);
  CHECK_FALSE(channel.state.drift_prior);
  CHECK(channel.likelihood.cycles.size() == 2);
  CHECK(format_learned_model(back) == text);
}

TEST_CASE("a fused channel's belief is kept on its channel line, and only where it is not 0",
          "[learned-model]") {
  LearnedModel model = sample_model();
  model.pairs[0].channels->channels[0].state.belief = -0.125;
  const std::string text = format_learned_model(model);
  CHECK_THAT(text, Catch::Contains(" drift -0.001 origin 0.7 belief -0.125\n"));
  const LearnedModel back = parse_learned_model(text, "model.slpm");
  CHECK(back.pairs[0].channels->channels.at(0).state.belief == -0.125);
  CHECK(format_learned_model(back) == text);
  // A damaged belief is the line's error, as any number of the model.
  CHECK_THAT(error_of_parse_with(text, "belief -0.125", "belief x"),
             Catch::Contains("expected the channel's belief (a number), found `x`"));
  CHECK_THAT(error_of_parse_with(text, "belief -0.125", "trust -0.125"), Catch::Contains("`belief`"));
}

TEST_CASE("a format-3 model, without channels, is still read", "[learned-model]") {
  LearnedModel model = sample_model();
  model.pairs[0].channels.reset();
  std::string text = format_learned_model(model);
  text.replace(0, std::string("SLP learned model, format 4").size(), "SLP learned model, format 3");
  const LearnedModel back = parse_learned_model(text, "model.slpm");
  CHECK_FALSE(back.pairs[0].channels);
  // Channel lines are format 4's only.
  const std::string with_channels = format_learned_model(sample_model());
  std::string format_3 = with_channels;
  format_3.replace(0, std::string("SLP learned model, format 4").size(), "SLP learned model, format 3");
  CHECK_THAT(error_of_parse(format_3), Catch::Contains("learned model: unknown line `channels`"));
}

TEST_CASE("a damaged channel line is rejected at its line", "[learned-model]") {
  const std::string text = format_learned_model(sample_model());
  const auto with = [&text](const std::string& from, const std::string& to) {
    return error_of_parse_with(text, from, to);
  };
  CHECK(with("channels adaptive level", "channels kalman level") ==
        "model.slpm:9: learned model: expected `adaptive` or `oracle`, found `kalman`");
  CHECK(with("channel 0 cycles 2 noise 0.25", "channel 0 cycles 2 noise -0.25") ==
        "model.slpm:10: learned model: the part scatter is `-0.25`; it cannot be negative");
  CHECK(with("level-prior 4", "level-prior nan") ==
        "model.slpm:10: learned model: the level's prior variance is `nan`, not a finite number");
  CHECK(with("group 0 slot 7", "group 0 slot 128") ==
        "model.slpm:13: learned model: the slot is `128`, not a whole number from 0 to 127");
  CHECK(with("held 0 2 3", "held 1 2 3") ==
        "model.slpm:15: learned model: a `held` line for channel 1, which is not the last `channel` line's");
  CHECK(with("held 0 2 3 0.5617 0.125", "held 0 2 3 0.5617 -0.125") ==
        "model.slpm:15: learned model: the squares within is `-0.125`; it cannot be negative");
  CHECK(with("window 1024", "window 1") == "model.slpm:15: learned model: more held cycles than the window");
  CHECK(with("channels adaptive level\n", "") ==
        "model.slpm:9: learned model: a `channel` line before the pair's `channels` line");
}

TEST_CASE("a file that is not a learned model, or of another format, is rejected with its reason",
          "[learned-model]") {
  CHECK(error_of_parse("") == "model.slpm: learned model: the file is empty");
  CHECK(error_of_parse("hello\n") ==
        "model.slpm:1: not a learned-model file (the first line must be `SLP learned model, format 4`)");
  CHECK(error_of_parse("SLP learned model, format 1\n") ==
        "model.slpm:1: learned model: format `1` is not format 4, 3 or 2, which this slp reads");
  CHECK(error_of_parse("SLP learned model, format 5\n") ==
        "model.slpm:1: learned model: format `5` is not format 4, 3 or 2, which this slp reads");
  const std::string text = format_learned_model(sample_model());
  // Cut anywhere before its end, a model is incomplete, never silently shorter.
  CHECK(error_of_parse(text.substr(0, text.size() - 4)) ==
        "model.slpm: learned model: the file is incomplete (no `end` line)");
  std::string bad = text;
  bad.replace(bad.find("cycles 17 P 0.0916"), 18, "cycles 17 P zero");
  CHECK_THAT(error_of_parse(bad),
             Catch::Matches("model\\.slpm:\\d+: learned model: expected P \\(a number\\), found `zero`"));
  CHECK_THAT(error_of_parse(text + "state\n"), Catch::Contains("text after `end`"));
}

namespace {

// A pair line of format 2 (before the history estimator was removed): the same numbers, then
// `history` and its 20 six-vectors.
std::string format_2_history() {
  std::string numbers;
  for (int vector = 0; vector < 20; ++vector) numbers += vector == 0 ? " 1 1 1 1 1 1" : " 0.5 0 2.5 0 0 0";
  return " history" + numbers;
}

std::string format_2_text() {
  return "SLP learned model, format 2\n"
         "# Written by slp after every program cycle (docs/model.md, \"The servo engine\").\n"
         "task 0123456789abcdef\n"
         "states fedcba9876543210\n"
         "program-cycles 17\n"
         "state START estimate 450.1 -0.1 150 0 0 -180 noise 1 0.1 0 0 0 0 feedback-cycles 17 trend 0.1 0 0 "
         "0 0 "
         "0\n"
         "pair START puma camera cycles 17 P 0.0916 0 0 0 0 0 u 1 0 0 0 0 0 v 0.1 0 0 0 0 0 r -0.02 0 0 0 0 "
         "0 "
         "Y 9.7 Y' 9.2" +
         format_2_history() +
         "\n"
         "sensor camera noise 0.1 0 0 0 0 0\n"
         "actuator puma noise 0.01 0.01 0.01 0.01 0.01 0.01\n"
         "end\n";
}

}  // namespace

TEST_CASE("a format-2 model, with the removed history estimator's numbers, is still read",
          "[learned-model]") {
  const LearnedModel model = parse_learned_model(format_2_text(), "model.slpm");
  CHECK(model.task_fingerprint == 0x0123456789abcdefULL);
  CHECK(model.program_cycles == 17);
  REQUIRE(model.pairs.size() == 1);
  const KalmanPairState& f = model.pairs[0].filter;
  CHECK(model.pairs[0].cycles == 17);
  CHECK(f.covariance[0] == 0.0916);
  CHECK(f.system_noise[0] == 1.0);
  CHECK(f.measurement_noise[0] == 0.1);
  CHECK(f.mean_system_error[0] == -0.02);
  CHECK(f.sample_weight == 9.7);
  CHECK(f.mean_weight == 9.2);
  REQUIRE(model.sensors.size() == 1);
  CHECK(model.sensors[0].noise[0] == 0.1);
  // Written again, it is format 4 and its history is gone.
  const std::string text = format_learned_model(model);
  CHECK_THAT(text, Catch::StartsWith("SLP learned model, format 4\n"));
  CHECK_THAT(text, !Catch::Contains("history"));
  CHECK(format_learned_model(parse_learned_model(text, "model.slpm")) == text);
}

TEST_CASE("the history numbers are format 2's only: checked there, refused in format 3", "[learned-model]") {
  const std::string text = format_2_text();
  // Format 2 without them, or with one short, is incomplete.
  std::string without = text;
  without.erase(without.find(format_2_history()), format_2_history().size());
  CHECK(error_of_parse(without) == "model.slpm:7: learned model: expected `history` at the end of the line");
  std::string short_one = text;
  short_one.replace(short_one.find(" 0.5 0 2.5 0 0 0\n"), 17, "\n");
  CHECK(error_of_parse(short_one) ==
        "model.slpm:7: learned model: expected the history's numbers at the end of the line");
  // They are checked as they were: not negative, finite.
  std::string negative = text;
  negative.replace(negative.find(" 0.5 0 2.5"), 10, " -0.5 0 2.5");
  CHECK(error_of_parse(negative) ==
        "model.slpm:7: learned model: the history's numbers in x is `-0.5`; it cannot be negative");
  // In format 3 they are text the pair line does not have.
  std::string format_3 = text;
  format_3.replace(0, std::string("SLP learned model, format 2").size(), "SLP learned model, format 3");
  CHECK(error_of_parse(format_3) ==
        "model.slpm:7: learned model: unexpected `history` at the end of the line");
}

TEST_CASE("program cycles are counted in 64 bits: a model past 2^31 cycles reads back", "[learned-model]") {
  LearnedModel model = sample_model();
  model.program_cycles = 3'000'000'000LL;
  const std::string text = format_learned_model(model);
  CHECK_THAT(text, Catch::Contains("\nprogram-cycles 3000000000\n"));
  CHECK(parse_learned_model(text, "model.slpm").program_cycles == 3'000'000'000LL);
  model.program_cycles = learned_model_max_program_cycles;
  CHECK(parse_learned_model(format_learned_model(model), "model.slpm").program_cycles ==
        learned_model_max_program_cycles);
}

TEST_CASE("a learned model with a count out of range is rejected at its line", "[learned-model]") {
  const std::string text = format_learned_model(sample_model());
  const auto with = [&text](const std::string& from, const std::string& to) {
    return error_of_parse_with(text, from, to);
  };
  CHECK(with("program-cycles 17", "program-cycles -1") ==
        "model.slpm:6: learned model: the number of program cycles is `-1`, not a whole number from 0 to "
        "1000000000000000000");
  CHECK(with("program-cycles 17", "program-cycles 99999999999999999999") ==
        "model.slpm:6: learned model: the number of program cycles is `99999999999999999999`, not a whole "
        "number from 0 to 1000000000000000000");
  CHECK(with("program-cycles 17", "program-cycles 1e3") ==
        "model.slpm:6: learned model: expected the number of program cycles (a whole number), found `1e3`");
  CHECK(with("pair START puma camera cycles 17", "pair START puma camera cycles 2147483648") ==
        "model.slpm:8: learned model: the pair's cycles is `2147483648`, not a whole number from 0 to "
        "1000000000");
  CHECK(with("feedback-cycles 17", "feedback-cycles -3") ==
        "model.slpm:7: learned model: the feedback cycles is `-3`, not a whole number from 0 to 1000000000");
}

TEST_CASE("a learned model with a value that is not finite or out of range is rejected at its line",
          "[learned-model]") {
  const std::string text = format_learned_model(sample_model());
  const auto with = [&text](const std::string& from, const std::string& to) {
    return error_of_parse_with(text, from, to);
  };
  CHECK(with("estimate 450.1", "estimate nan") ==
        "model.slpm:7: learned model: the estimate in x is `nan`, not a finite number");
  CHECK(with("estimate 450.1", "estimate -inf") ==
        "model.slpm:7: learned model: the estimate in x is `-inf`, not a finite number");
  CHECK(with("estimate 450.1", "estimate 1e400") ==
        "model.slpm:7: learned model: the estimate in x is `1e400`, out of the range of a number");
  CHECK(with("estimate 450.1", "estimate 1e308") ==
        "model.slpm:7: learned model: the estimate in x is `1e308`, beyond the limit of 1e+15 in magnitude");
  CHECK(with("cycles 17 P 0.0916", "cycles 17 P -0.0916") ==
        "model.slpm:8: learned model: P in x is `-0.0916`; it cannot be negative");
  CHECK(with("Y 9.7", "Y NAN") == "model.slpm:8: learned model: Y is `NAN`, not a finite number");
  CHECK(with("sensor camera noise 0.1", "sensor camera noise infinity") ==
        "model.slpm:17: learned model: the noise in x is `infinity`, not a finite number");
  // A word of any length is quoted cut.
  CHECK(with("estimate 450.1", "estimate 1" + std::string(400, '0')) ==
        "model.slpm:7: learned model: the estimate in x is `" + std::string("1") + std::string(39, '0') +
            "...`, out of the range of a number");
}

TEST_CASE("fingerprints tell installed tasks and state sets apart", "[learned-model]") {
  CHECK(fingerprint(test::line_task()) == fingerprint(test::line_task()));
  test::LineCellOptions other;
  other.resolution = 0.1;
  CHECK(fingerprint(test::line_task(other)) != fingerprint(test::line_task()));
  other = {};
  other.camera_range = false;
  CHECK(fingerprint(test::line_task(other)) != fingerprint(test::line_task()));
  other = {};
  other.tolerance[0] = 0.2;
  CHECK(fingerprint(test::line_states(other)) != fingerprint(test::line_states()));
  CHECK(fingerprint(test::line_task(other)) == fingerprint(test::line_task()));
  // Taught values are not part of it: the model carries the estimates.
  StateTable retaught = test::line_states();
  retaught.teach("P", Pose(1, 2, 3, 0, 0, 0));
  CHECK(fingerprint(retaught) == fingerprint(test::line_states()));
}

TEST_CASE("a run resumes from its learned model, and another task's or state set's model is refused",
          "[learned-model]") {
  const fs::path path = temporary_path("resume.model");
  std::string written;
  {
    EngineOptions options;
    options.estimator = Estimator::published;  // the published filter's numbers (the channels: below)
    options.learned_model = path;
    test::SimulatedRun run({}, options, 3);
    for (int n = 1; n <= 5; ++n) run.cycle(n);
    written = format_learned_model(run.engine.learned_model());
    CHECK(format_learned_model(read_learned_model_file(path)) == written);
  }
  {
    EngineOptions options;
    options.estimator = Estimator::published;
    options.learned_model = path;
    options.resume = true;
    test::SimulatedRun resumed({}, options, 3);
    CHECK(format_learned_model(resumed.engine.learned_model()) == written);
    const ServoPair* pair = resumed.engine.find_pair(resumed.P(), resumed.cam());
    REQUIRE(pair != nullptr);
    CHECK(pair->filter.mean_weight() > 1);
  }
  EngineOptions options;
  options.learned_model = path;
  options.resume = true;
  test::LineCellOptions other_task;
  other_task.repeatability = 0.05;
  try {
    test::SimulatedRun other(other_task, options, 3);
    FAIL("resumed a model of another installed task");
  } catch (const LearnedModelError& error) {
    CHECK_THAT(error.what(), Catch::StartsWith(path.string() + ": the learned model was learned with another "
                                                               "installed task (fingerprint "));
  }
  test::LineCellOptions other_states;
  other_states.departure = Vector6{0, 0, 30, 0, 0, 0};
  try {
    test::SimulatedRun other(other_states, options, 3);
    FAIL("resumed a model of another state set");
  } catch (const LearnedModelError& error) {
    CHECK_THAT(error.what(), Catch::Contains("was learned with another state set"));
  }
  fs::remove(path);
}

TEST_CASE("a resumed run goes on with the state filter's channels, another filtering starts them afresh",
          "[learned-model]") {
  const fs::path path = temporary_path("channels.model");
  std::string written;
  {
    EngineOptions options;
    options.learned_model = path;
    test::SimulatedRun run({}, options, 3);
    for (int n = 1; n <= 5; ++n) run.cycle(n);
    written = format_learned_model(run.engine.learned_model());
    CHECK_THAT(written, Catch::Contains("\nchannels adaptive level\nchannel 0 cycles 5 "));
    CHECK_THAT(written, Catch::Contains("\nheld 0 5 "));
  }
  {
    EngineOptions options;
    options.learned_model = path;
    options.resume = true;
    test::SimulatedRun resumed({}, options, 3);
    CHECK(format_learned_model(resumed.engine.learned_model()) == written);
  }
  for (const bool oracle : {false, true}) {
    EngineOptions options;
    options.learned_model = path;
    options.resume = true;
    if (oracle) {
      options.weighting = Weighting::oracle;
    } else {
      options.feedback = FeedbackMode::off;
    }
    test::SimulatedRun other({}, options, 3);
    const std::string text = format_learned_model(other.engine.learned_model());
    CHECK_THAT(text, !Catch::Contains("\nchannels "));
    CHECK_THAT(text, Catch::Contains("\npair P arm cam cycles 5 "));
  }
  fs::remove(path);
}

TEST_CASE("writing replaces the file whole, leaves no temporary file, and fails without harm",
          "[learned-model]") {
  const fs::path folder = temporary_path("write");
  fs::create_directories(folder);
  const fs::path path = folder / "cell.model";
  write_learned_model_file(path, sample_model());
  LearnedModel changed = sample_model();
  changed.program_cycles = 18;
  write_learned_model_file(path, changed);
  CHECK(read_learned_model_file(path).program_cycles == 18);
  int files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(folder)) ++files;
  CHECK(files == 1);
  CHECK_THROWS_WITH(write_learned_model_file(folder / "missing" / "cell.model", changed),
                    "cannot write the learned model `" + (folder / "missing" / "cell.model").string() +
                        "`: the folder `" + (fs::canonical(folder) / "missing").string() +
                        "` does not exist");
  CHECK_THROWS_WITH(
      read_learned_model_file(folder / "none.model"),
      Catch::StartsWith("cannot read the learned model `" + (folder / "none.model").string() + "`"));
  fs::remove_all(folder);
}

TEST_CASE("the model is written through a symlink, which stays one, with the replaced file's mode",
          "[learned-model]") {
  const fs::path folder = temporary_path("symlink");
  fs::remove_all(folder);
  fs::create_directories(folder / "models");
  const fs::path target = folder / "models" / "cell.model";
  write_learned_model_file(target, sample_model());
  fs::permissions(target, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);  // 0640
  fs::create_symlink("models/cell.model", folder / "cell.model");
  LearnedModel changed = sample_model();
  changed.program_cycles = 7;
  write_learned_model_file(folder / "cell.model", changed);
  CHECK(fs::is_symlink(fs::symlink_status(folder / "cell.model")));
  CHECK(read_learned_model_file(target).program_cycles == 7);
  CHECK((fs::status(target).permissions() & fs::perms::all) ==
        (fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read));
  int files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(folder / "models")) ++files;
  CHECK(files == 1);  // no temporary left beside the target
  fs::remove_all(folder);
}

TEST_CASE("a model path that is not a regular file is refused, not renamed over", "[learned-model]") {
  const fs::path folder = temporary_path("special");
  fs::remove_all(folder);
  fs::create_directories(folder / "a-folder");
  REQUIRE(::mkfifo((folder / "fifo").c_str(), 0600) == 0);
  CHECK_THROWS_WITH(write_learned_model_file(folder / "fifo", sample_model()),
                    Catch::EndsWith("is a pipe (FIFO), not a regular file (a learned model is written by "
                                    "renaming a new file over it)"));
  CHECK(fs::is_fifo(folder / "fifo"));
  CHECK_THROWS_WITH(LearnedModelLock(folder / "a-folder"),
                    Catch::Contains("is a folder, not a regular file"));
  CHECK_THROWS_WITH(LearnedModelLock("/dev/null"), Catch::Contains("is a character device"));
  CHECK_THROWS_WITH(LearnedModelLock(folder / "none" / "cell.model"), Catch::Contains("does not exist"));
  fs::remove_all(folder);
}

TEST_CASE("a second writer of one model is refused while the first holds it", "[learned-model]") {
  const fs::path folder = temporary_path("lock");
  fs::remove_all(folder);
  fs::create_directories(folder);
  const fs::path path = folder / "cell.model";
  {
    const LearnedModelLock first(path);
    CHECK(first.target() == fs::canonical(folder) / "cell.model");
    CHECK_THROWS_WITH(LearnedModelLock(path),
                      Catch::StartsWith("another run is writing this learned model (it holds the lock `" +
                                        (fs::canonical(folder) / "cell.model.lock").string() + "`)"));
    fs::create_symlink("cell.model", folder / "link.model");  // the same model by another name
    CHECK_THROWS_WITH(LearnedModelLock(folder / "link.model"), Catch::StartsWith("another run is writing"));
  }
  CHECK_NOTHROW(LearnedModelLock(path));  // released with the first
  CHECK_FALSE(fs::exists(path));          // and nothing written by taking it
  fs::remove_all(folder);
}

TEST_CASE("a lock released with no model removes its file, one released beside a model keeps it",
          "[learned-model]") {
  const fs::path folder = temporary_path("lock_file");
  fs::remove_all(folder);
  fs::create_directories(folder);
  const fs::path path = folder / "cell.model";
  const fs::path lock_file = folder / "cell.model.lock";
  {
    const LearnedModelLock refused_run(path);  // a run that stops before it writes a model
    CHECK(fs::exists(lock_file));
  }
  CHECK_FALSE(fs::exists(lock_file));  // no model, no lock
  CHECK_FALSE(fs::exists(path));
  {
    const LearnedModelLock run(path);
    write_learned_model_file(path, sample_model());
  }
  CHECK(fs::exists(path));
  CHECK(fs::exists(lock_file));  // beside the model it guards
  // A lock file another run left, with no model: taken, and removed with the lock.
  fs::remove(path);
  { const LearnedModelLock run(path); }
  CHECK_FALSE(fs::exists(lock_file));
  // Through a symlink the lock is beside the target, and the link's model counts.
  fs::create_directories(folder / "real");
  fs::create_symlink("real/cell.model", folder / "link.model");
  { const LearnedModelLock run(folder / "link.model"); }
  CHECK_FALSE(fs::exists(folder / "real" / "cell.model.lock"));
  CHECK_FALSE(fs::exists(folder / "link.model.lock"));
  fs::remove_all(folder);
}

TEST_CASE("runs taking and releasing one model's lock at once never hold it together", "[learned-model]") {
  // Each release with no model removes the lock file, so a run may have opened the file another
  // removes: the lock must still be held by one run at a time (a marker file made exclusively
  // under it would otherwise exist twice).
  const fs::path folder = temporary_path("lock_race");
  fs::remove_all(folder);
  fs::create_directories(folder);
  const fs::path path = folder / "cell.model";
  const fs::path marker = folder / "held";
  std::vector<pid_t> children;
  for (int c = 0; c < 4; ++c) {
    const pid_t child = ::fork();
    REQUIRE(child >= 0);
    if (child == 0) {
      int held = 0;
      for (int attempt = 0; attempt < 300; ++attempt) {
        try {
          const LearnedModelLock lock(path);
          const int fd = ::open(marker.c_str(), O_CREAT | O_EXCL | O_WRONLY, 0600);
          if (fd < 0) ::_exit(1);  // another run holds the lock as well
          ::close(fd);
          ::unlink(marker.c_str());
          ++held;
        } catch (const LearnedModelError&) {
          // another run holds it: try again
        }
      }
      ::_exit(held > 0 ? 0 : 2);
    }
    children.push_back(child);
  }
  for (const pid_t child : children) {
    int status = 0;
    REQUIRE(::waitpid(child, &status, 0) == child);
    CHECK(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) != 1);
  }
  CHECK_FALSE(fs::exists(folder / "cell.model.lock"));
  fs::remove_all(folder);
}

TEST_CASE("taking the lock removes the temporaries of killed writers, and only those", "[learned-model]") {
  const fs::path folder = temporary_path("stale");
  fs::remove_all(folder);
  fs::create_directories(folder);
  const auto touch = [&](const std::string& name) { std::ofstream(folder / name) << "partial"; };
  // A process that has ended: its PID names no process now.
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) ::_exit(0);
  REQUIRE(::waitpid(child, nullptr, 0) == child);
  const std::string dead = std::to_string(child);
  const std::string alive = std::to_string(::getppid());
  touch("cell.model.tmp-" + dead);   // removed: its writer is gone
  touch("cell.model.tmp-" + alive);  // kept: its writer may be writing it now
  touch("cell.model.tmp-1");         // its PID is alive, but it is too old for a write in progress
  fs::last_write_time(folder / "cell.model.tmp-1", fs::file_time_type::clock::now() - std::chrono::hours(1));
  touch("cell.model.tmp-" + dead + "x");  // not the pattern
  touch("other.model.tmp-" + dead);       // another model's
  touch("cell.model.tmp-");
  const LearnedModelLock lock(folder / "cell.model");
  CHECK(lock.removed_temporaries() == 2);
  CHECK_FALSE(fs::exists(folder / ("cell.model.tmp-" + dead)));
  CHECK_FALSE(fs::exists(folder / "cell.model.tmp-1"));
  CHECK(fs::exists(folder / ("cell.model.tmp-" + alive)));
  CHECK(fs::exists(folder / ("cell.model.tmp-" + dead + "x")));
  CHECK(fs::exists(folder / ("other.model.tmp-" + dead)));
  CHECK(fs::exists(folder / "cell.model.tmp-"));
  fs::remove_all(folder);
}

TEST_CASE("a run killed at random moments always leaves a learned model that loads",
          "[learned-model][kill]") {
  const fs::path folder = temporary_path("kill");
  fs::create_directories(folder);
  const fs::path path = folder / "cell.model";
  // The run's first model, so that there is always one to find.
  {
    EngineOptions options;
    options.learned_model = path;
    test::SimulatedRun run({}, options, 11);
    run.cycle(1);
  }
  std::mt19937_64 delays(20240613);  // the moments are random, but the same each time
  constexpr int kills = 60;
  int last_cycles = 1;
  for (int k = 0; k < kills; ++k) {
    // The child tells through a pipe when it has finished its first cycle (so it is in the middle
    // of its run, not starting up), and is killed at a random moment after that.
    int ready[2];
    REQUIRE(::pipe(ready) == 0);
    const pid_t child = ::fork();
    REQUIRE(child >= 0);
    if (child == 0) {
      // A long simulated run resuming from the model and writing it after every cycle, until it
      // is killed. Nothing here returns to Catch.
      ::close(ready[0]);
      try {
        const int done = read_learned_model_file(path).program_cycles;
        EngineOptions options;
        options.learned_model = path;
        options.resume = true;
        test::SimulatedRun run({}, options, 11 + static_cast<std::uint64_t>(k));
        run.cell.simulate_system_noise("P", Vector6{1, 0, 0, 0, 0, 0}, Vector6::Zero());
        run.cycle(done + 1);
        if (::write(ready[1], "r", 1) != 1) ::_exit(4);
        for (int n = done + 2;; ++n) run.cycle(n);
      } catch (...) {
        ::_exit(3);
      }
    }
    ::close(ready[1]);
    char byte = 0;
    const bool started = ::read(ready[0], &byte, 1) == 1;
    ::close(ready[0]);
    std::this_thread::sleep_for(std::chrono::microseconds(delays() % 20000));
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    INFO("kill " << k);
    REQUIRE(started);
    REQUIRE(WIFSIGNALED(status));  // killed, not failed (exit 3)
    // Whatever it was doing, the file is a whole model of this cell, and the run goes on from it.
    const LearnedModel model = read_learned_model_file(path);
    CHECK(model.program_cycles > last_cycles);  // it ran at least one cycle of its own
    last_cycles = model.program_cycles;
    InstalledTask task = test::line_task();
    StateTable states = test::line_states();
    test::FakeDevices devices;
    Engine engine(task, states, devices, nullptr);
    CHECK_NOTHROW(engine.restore(model));
  }
  CHECK(last_cycles >= 1 + kills);
  fs::remove_all(folder);
}

}  // namespace slp
