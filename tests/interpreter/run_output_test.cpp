// The machine-readable outputs of `slp run` and `slp check` (cli.md), validated by parsing them,
// and the learned model carried between runs.

#include <fmt/format.h>
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include "../language/json_reader.hpp"
#include "../language/scratch.hpp"
#include "interpreter/check_command.hpp"
#include "interpreter/config_command.hpp"
#include "interpreter/run_report.hpp"
#include "interpreter/seed_study.hpp"
#include "language/session.hpp"
#include "runtime/learned_model.hpp"

namespace slp {

namespace {

const std::string definitions = std::string(SLP_SOURCE_DIR) + "/definitions/layup/";

const char* noisy_force_program = "USE TASK \"" SLP_SOURCE_DIR
                                  "/definitions/layup/layup.itask\"\n"
                                  "USE STATES \"" SLP_SOURCE_DIR
                                  "/definitions/layup/layup.states\"\n"
                                  "USE POSITIONS \"" SLP_SOURCE_DIR
                                  "/definitions/layup/layup.pos\"\n"
                                  "IF cycle = 1 THEN\n"
                                  "  SIMULATE MEASUREMENT NOISE OF force AS (0, 0, 0, 2, 0, 0)\n"
                                  "END IF\n"
                                  "MOVE puma TO start ACHIEVING 30 IN angle OF force\n"
                                  "MOVE puma TO end ACHIEVING 30 IN angle OF force\n";

struct RunResult {
  int status = 0;
  std::string out, err;
};

RunResult run(const std::string& file, RunOptions options) {
  options.reporter = print_run_report;  // as `slp run` prints it (cli.cpp)
  std::ostringstream out, err;
  std::istringstream in;
  Session session(std::move(options), out, err, in);
  RunResult result;
  result.status = session.run_file(file);
  result.out = out.str();
  result.err = err.str();
  return result;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

}  // namespace

TEST_CASE("the run summary is one JSON object with the fields of cli.md", "[run][summary]") {
  const Scratch scratch("summary");
  const std::string program = scratch.write("noisy.slp", noisy_force_program);
  RunOptions options;
  options.cycles = 5;
  options.seed = 7;
  options.summary_json = true;
  const RunResult result = run(program, options);
  REQUIRE(result.status == 0);
  const test::JsonValue summary = test::parse_json(result.out);
  CHECK(summary["program"].string() == program);
  CHECK(summary["cycles"].number() == 5);
  CHECK(summary["seeds"][0].number() == 7);
  CHECK(summary["seeds"][1].number() == 7);
  CHECK(summary["weighting"].string() == "adaptive");
  CHECK(summary["feedback"].string() == "default");
  const test::JsonArray& pairs = summary["pairs"].array();
  REQUIRE(pairs.size() == 2);
  CHECK(pairs[0]["state"].string() == "START");
  CHECK(pairs[0]["sensor"].string() == "force");
  CHECK(pairs[1]["state"].string() == "END");
  for (const test::JsonValue& pair : pairs) {
    CHECK(pair["cycles"].number() == 5);
    CHECK(pair["iterations"]["max"].number() >= pair["iterations"]["mean"].number());
    for (const char* field : {"K", "P", "v", "u"}) CHECK(pair[field].array().size() == 6);
    CHECK(pair["final_error"]["rms"].array().size() == 6);
    CHECK(pair["final_error"]["max_abs"][3].number() >= pair["final_error"]["rms"][3].number() * 0.999);
    // The force sensor measures the turn about x: its gain there is a real weight, in (0, 1].
    CHECK(pair["K"][3].number() > 0.0);
    CHECK(pair["K"][3].number() <= 1.0);
  }
  CHECK(summary["simulated_time_s"].number() > 0);
  CHECK(summary["wall_time_s"].number() >= 0);
  for (const test::JsonValue& alarm : summary["alarms"].array()) CHECK(!alarm["message"].string().empty());
}

TEST_CASE("the same seed gives the same summary, another seed another", "[run][summary]") {
  const Scratch scratch("seeds");
  const std::string program = scratch.write("noisy.slp", noisy_force_program);
  RunOptions options;
  options.cycles = 4;
  options.summary_json = true;
  const auto pairs_of = [&](std::uint64_t seed) {
    RunOptions o = options;
    o.seed = seed;
    const RunResult r = run(program, o);
    const test::JsonValue summary = test::parse_json(r.out);
    std::string text;
    for (const test::JsonValue& pair : summary["pairs"].array()) {
      for (const char* field : {"K", "P", "v", "u"}) {
        for (const test::JsonValue& x : pair[field].array()) text += std::to_string(x.number()) + " ";
      }
    }
    return text;
  };
  CHECK(pairs_of(3) == pairs_of(3));
  CHECK(pairs_of(3) != pairs_of(4));
}

TEST_CASE("the trace has the columns of cli.md and a row per servo cycle", "[run][trace]") {
  const Scratch scratch("trace");
  const std::string program = scratch.write("noisy.slp", noisy_force_program);
  RunOptions options;
  options.cycles = 3;
  options.seed = 11;
  options.trace = (scratch.folder / "trace.csv").string();
  REQUIRE(run(program, options).status == 0);
  std::ifstream in(*options.trace);
  std::stringstream text;
  text << in.rdbuf();
  const auto rows = lines_of(text.str());
  REQUIRE(rows.size() == 1 + 3 * 2);  // header, two pairs a cycle
  CHECK(rows[0].rfind(
            "seed,cycle,state,sensor,iterations,servo_time_s,speed_in,speed_out,K_x,P_x,v_x,u_x,r_x,error_x,"
            "K_y",
            0) == 0);
  CHECK(rows[0].find("error_t,readings,sd_x,sd_y,sd_z,sd_o,sd_a,sd_t,confidence,share_x") !=
        std::string::npos);
  CHECK(rows[1].rfind("11,1,START,force,", 0) == 0);
  CHECK(rows[2].rfind("11,1,END,force,", 0) == 0);
  CHECK(rows[6].rfind("11,3,END,force,", 0) == 0);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    // 8 leading columns, 6 per component, the readings, 6 standard deviations and the confidence.
    CHECK(std::count(rows[i].begin(), rows[i].end(), ',') == 8 + 6 * 6 + 1 + 6 + 1 + 6 - 1);
  }
}

TEST_CASE("check --format json is a JSON array of diagnostics with 1-based positions", "[check][json]") {
  const Scratch scratch("check-json");
  const std::string program = scratch.write("bad.slp", "USE TASK \"" SLP_SOURCE_DIR
                                                       "/definitions/layup/itask\"\n"
                                                       "MOVE pumo BY (1, 2, 3, 0, 0, 0)\n"
                                                       "PRINT \"quote \\\" inside\", nothing\n");
  CheckOptions options;
  options.files = {program};
  options.format = DiagnosticFormat::json;
  std::ostringstream out, err;
  CHECK(run_check(options, out, err) == 1);
  CHECK(err.str().empty());
  const test::JsonValue diagnostics = test::parse_json(out.str());
  REQUIRE(diagnostics.array().size() == 2);
  CHECK(diagnostics[0]["file"].string() == program);
  CHECK(diagnostics[0]["line"].number() == 2);
  CHECK(diagnostics[0]["column"].number() == 6);
  CHECK(diagnostics[0]["severity"].string() == "error");
  CHECK(diagnostics[0]["message"].string() == "unknown actuator `pumo`; did you mean `puma`?");
  CHECK(diagnostics[0]["notes"].array().empty());
  CHECK(diagnostics[1]["line"].number() == 3);
  CHECK(diagnostics[1]["column"].number() == 26);
}

TEST_CASE("a malformed USE file is reported at the USE statement with the file's own position", "[check]") {
  const Scratch scratch("bad-use");
  scratch.write("broken.pos", "START (1, 2, 3)\n");
  const std::string program = scratch.write("p.slp", "USE POSITIONS \"broken.pos\"\n");
  CheckOptions options;
  options.files = {program};
  options.format = DiagnosticFormat::json;
  std::ostringstream out, err;
  CHECK(run_check(options, out, err) == 1);
  const test::JsonValue diagnostics = test::parse_json(out.str());
  REQUIRE(diagnostics.array().size() == 1);
  CHECK(diagnostics[0]["line"].number() == 1);
  CHECK(diagnostics[0]["column"].number() == 15);
  CHECK(diagnostics[0]["message"].string() == "the taught positions file `broken.pos` has errors");
  const test::JsonArray& notes = diagnostics[0]["notes"].array();
  REQUIRE(notes.size() == 1);
  CHECK(notes[0]["file"].string() == (scratch.folder / "broken.pos").string());
  CHECK(notes[0]["line"].number() == 1);
  CHECK(notes[0]["severity"].string() == "note");
}

TEST_CASE("the learned model carries what a run learned into the next one", "[run][learned]") {
  const Scratch scratch("learned");
  const std::string program = scratch.write("noisy.slp", noisy_force_program);
  RunOptions options;
  options.cycles = 3;
  options.summary_json = true;
  options.learned = (scratch.folder / "model.learned").string();
  const RunResult fresh = run(program, options);
  REQUIRE(fresh.status == 0);
  {
    std::ifstream in(*options.learned);
    std::string first;
    std::getline(in, first);
    CHECK(first == fmt::format("SLP learned model, format {}", learned_model_format));
  }
  options.resume = true;
  const RunResult resumed = run(program, options);
  REQUIRE(resumed.status == 0);
  // Same program, same seed: only the model it started from differs, and so does what it ends with.
  const double fresh_P = test::parse_json(fresh.out)["pairs"][0]["P"][3].number();
  const double resumed_P = test::parse_json(resumed.out)["pairs"][0]["P"][3].number();
  CHECK(resumed_P != fresh_P);
  {
    // The pairs' cycles count on: three of the first run and three of the resumed one.
    std::ifstream in(*options.learned);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    CHECK_THAT(text, Catch::Contains("pair START puma force cycles 6 "));
  }

  // A model from another state set is refused with a message naming it.
  const std::string other = scratch.write("other.slp", "USE TASK \"" SLP_SOURCE_DIR
                                                       "/definitions/layup/layup.itask\"\n"
                                                       "USE STATES \"" SLP_SOURCE_DIR
                                                       "/definitions/layup/taskrt\"\n"
                                                       "MOVE puma TO safe\n");
  const RunResult refused = run(other, options);
  CHECK(refused.status == 1);
  CHECK(refused.err.find("model.learned") != std::string::npos);
}

TEST_CASE("config prints the lay-up cell's values of reference-values.md", "[config]") {
  DefinitionPaths paths;
  paths.task = definitions + "itask";
  paths.states = definitions + "taskrt";
  std::ostringstream out, err;
  REQUIRE(run_config(paths, out, err) == 0);
  const std::string text = out.str();
  const auto has = [&text](const std::string& s) { return text.find(s) != std::string::npos; };
  CHECK(
      has("  camera: dynamic, address 83, activation 10\n    attributes     btow, wtob\n"
          "    noise          (0.1, 0, 0, 0, 0, 0)"));
  CHECK(
      has("  force: dynamic, address 83, activation 20\n    attributes     angle\n"
          "    noise          (0, 0, 0, 1, 0, 0)"));
  CHECK(
      has("  puma: address 80\n    resolution     (0.2, 0.2, 0.2, 0.01, 0.01, 0.01)\n"
          "    repeatability  (0.1, 0.1, 0.1, 0.005, 0.005, 0.005)\n"
          "    noise          (0.00667, 0.00667, 0.00667, 1.67e-05, 1.67e-05, 1.67e-05)"));
  CHECK(
      has("  START\n    departure      (0, 0, 20, 0, 0, 0)\n    system noise   (1, 1, 1, 0, 0, 0)\n"
          "    tolerance      (0.1, 1, 1, 1, 1, 1)\n    sensitivity    (0.909, 0.5, 0.5, 0.5, 0.5, 0.5)"));
  CHECK(has("  END\n    departure      (-5, 0, 10, 0, 0, 0)"));
  CHECK(has("  table force: not applicable"));
}

TEST_CASE("config without definitions is bad usage", "[config]") {
  std::ostringstream out, err;
  CHECK(run_config({}, out, err) == 2);
  CHECK(err.str() == "slp config: give the definitions with --task, --states and/or --positions\n");
}

}  // namespace slp

namespace slp {

TEST_CASE("a seed study runs once per seed and summarises over them, reproducibly", "[run][seeds]") {
  const Scratch scratch("seed-study");
  const std::string program = scratch.write("noisy.slp", noisy_force_program);
  RunOptions options;
  options.cycles = 3;
  options.summary_json = true;
  options.trace = (scratch.folder / "trace.csv").string();
  // The published estimator, which raises the noise alarms this test looks at (the state filter,
  // the default, does not feed §11's alarms yet: docs/model.md, "The state filter").
  options.estimator = Estimator::published;
  const auto study = [&](SeedRange seeds) {
    std::ostringstream out, err;
    REQUIRE(run_seed_study(program, options, seeds, out, err) == 0);
    return out.str();
  };
  const std::string text = study({4, 6});
  const test::JsonValue summary = test::parse_json(text);
  CHECK(summary["seeds"][0].number() == 4);
  CHECK(summary["seeds"][1].number() == 6);
  REQUIRE(summary["pairs"].array().size() == 2);
  const test::JsonValue& start = summary["pairs"][0];
  CHECK(start["state"].string() == "START");
  CHECK(start["cycles"].number() == 9);  // 3 cycles × 3 seeds
  CHECK(start["final_error"]["rms_spread_over_seeds"].array().size() == 6);
  CHECK(start["final_error"]["rms_spread_over_seeds"][3].number() > 0);  // the seeds differ
  // Alarms are objects as in a single run's summary, with their seed (they were bare strings).
  REQUIRE_FALSE(summary["alarms"].array().empty());
  for (const test::JsonValue& alarm : summary["alarms"].array()) {
    CHECK(alarm["seed"].number() >= 4);
    CHECK(alarm["seed"].number() <= 6);
    CHECK(!alarm["name"].string().empty());
    CHECK(!alarm["message"].string().empty());
  }

  // The trace: a header, then every seed's rows tagged with it.
  std::ifstream in(*options.trace);
  std::stringstream trace;
  trace << in.rdbuf();
  const auto rows = lines_of(trace.str());
  REQUIRE(rows.size() == 1 + 3 * 3 * 2);
  CHECK(rows[1].rfind("4,1,START,force,", 0) == 0);
  CHECK(rows[7].rfind("5,1,START,force,", 0) == 0);
  CHECK(rows[18].rfind("6,3,END,force,", 0) == 0);

  // Same seeds, same numbers (the wall time aside).
  const auto without_wall_time = [](const std::string& s) { return s.substr(0, s.find("\"wall_time_s\"")); };
  CHECK(without_wall_time(study({4, 6})) == without_wall_time(text));
  CHECK(without_wall_time(study({5, 7})) != without_wall_time(text));
}

TEST_CASE("a seed range is A-B with A <= B, or one seed", "[run][seeds]") {
  CHECK(parse_seed_range("1-200")->first == 1);
  CHECK(parse_seed_range("1-200")->last == 200);
  CHECK(parse_seed_range("7")->last == 7);
  CHECK_FALSE(parse_seed_range("5-1"));
  CHECK_FALSE(parse_seed_range("a-b"));
  CHECK_FALSE(parse_seed_range("1-"));
  CHECK_FALSE(parse_seed_range(""));
}

}  // namespace slp

namespace slp {

TEST_CASE("a run resumes a learned model that names a state the program taught", "[run][learned]") {
  // The state file lacks `above`: the model written by the first run names it, and the resumed run
  // must make it again rather than refuse the model (bug: "names state `above`, which is not
  // defined").
  const Scratch scratch("learned-taught");
  const std::string program =
      scratch.write("taught.slp", "USE TASK \"" SLP_SOURCE_DIR
                                  "/definitions/layup/layup.itask\"\n"
                                  "USE STATES \"" SLP_SOURCE_DIR
                                  "/definitions/layup/layup.states\"\n"
                                  "USE POSITIONS \"" SLP_SOURCE_DIR
                                  "/definitions/layup/layup.pos\"\n"
                                  "TEACH above AS (450, 0, 300, 0, 0, 0)\n"
                                  "MOVE puma TO above\n"
                                  "MOVE puma TO start ACHIEVING 128 IN btow OF camera\n");
  RunOptions options;
  options.cycles = 2;
  options.learned = (scratch.folder / "model.learned").string();
  const RunResult fresh = run(program, options);
  REQUIRE(fresh.status == 0);
  options.resume = true;
  const RunResult resumed = run(program, options);
  INFO(resumed.err);
  CHECK(resumed.status == 0);
  std::ifstream in(*options.learned);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK_THAT(text, Catch::Contains("\nstate above estimate 450 0 300 0 0 0 "));
  CHECK_THAT(text, Catch::Contains("\npair START puma camera cycles 4 "));
}

}  // namespace slp

namespace slp {

TEST_CASE("with --summary json standard output is the JSON document alone, PRINT goes to standard error",
          "[run][summary]") {
  const Scratch scratch("summary-print");
  const std::string program =
      scratch.write("print.slp", std::string(noisy_force_program) + "PRINT \"ply \", cycle, \" laid\"\n");
  RunOptions options;
  options.cycles = 2;
  options.summary_json = true;
  options.verbose = true;  // the device tap's lines, too
  const RunResult result = run(program, options);
  REQUIRE(result.status == 0);
  const test::JsonValue summary = test::parse_json(result.out);  // throws on anything but one document
  CHECK(summary["cycles"].number() == 2);
  CHECK(result.out.find("ply") == std::string::npos);
  CHECK(result.err.find("\nply 1 laid\n") != std::string::npos);
  CHECK(result.err.find("\nply 2 laid\n") != std::string::npos);
  CHECK(result.err.find("puma (address 80): 1 (set speed) 100 -> 99\n") != std::string::npos);
}

TEST_CASE("a runtime error says its cycle and seed, and the report of the cycles before it follows",
          "[run][errors]") {
  const Scratch scratch("runtime-error-cycle");
  const std::string program =
      scratch.write("torn.slp", std::string(noisy_force_program) +
                                    "IF cycle = 3 THEN\n  ABORT \"the ply is torn\"\nEND IF\n");
  RunOptions options;
  options.cycles = 5;
  options.seed = 7;
  const RunResult result = run(program, options);
  CHECK(result.status == 1);
  CHECK(result.err.find(program + ":10:3: error: ABORT: the ply is torn") != std::string::npos);
  CHECK(result.err.find(
            program + ": the run stopped in cycle 3 of 5 (seed 7); the report counts the 2 program cycles "
                      "completed before it (its pairs, their servos up to the stop)\n") != std::string::npos);
  CHECK(result.out.rfind(program + ": 2 cycles, weighting adaptive", 0) == 0);
  CHECK(result.out.find("(START, force): ") != std::string::npos);

  // The summary, too, covers what ran: the cycles completed.
  options.summary_json = true;
  const RunResult summary = run(program, options);
  CHECK(summary.status == 1);
  CHECK(test::parse_json(summary.out)["cycles"].number() == 2);
}

TEST_CASE("a program without statements runs, does nothing and says so", "[run]") {
  const Scratch scratch("empty-program");
  const std::string program = scratch.write("empty.slp", "# only a comment\n\n");
  const RunResult result = run(program, RunOptions{});
  CHECK(result.status == 0);
  CHECK(result.err == program + ": warning: the program has no statements: nothing runs\n");
}

TEST_CASE("a --resume of a learned model that does not exist is refused before anything moves, status 2",
          "[run][learned]") {
  const Scratch scratch("resume-missing");
  const std::string program = scratch.write("noisy.slp", noisy_force_program);
  RunOptions options;
  options.learned = (scratch.folder / "none.model").string();
  options.resume = true;
  options.verbose = true;
  const RunResult result = run(program, options);
  CHECK(result.status == 2);
  CHECK(result.err ==
        *options.learned + ": error: --resume: cannot read the learned model: No such file or directory\n");
  CHECK(result.out.empty());  // no command was sent
}

TEST_CASE("a USE file that cannot be read is an unreadable file: status 2, for check and run",
          "[check][run]") {
  const Scratch scratch("missing-use");
  const std::string program = scratch.write("p.slp", "USE TASK \"no/such.itask\"\nPRINT 1\n");
  CheckOptions check;
  check.files = {program};
  std::ostringstream out, err;
  CHECK(run_check(check, out, err) == 2);
  CHECK(err.str().find("error: cannot read the installed task file `no/such.itask`") != std::string::npos);
  CHECK(run(program, RunOptions{}).status == 2);
}

TEST_CASE("check --format json reports a file it cannot read in the array, not as no problems",
          "[check][json]") {
  CheckOptions options;
  options.files = {"/no/such/program.slp"};
  options.format = DiagnosticFormat::json;
  std::ostringstream out, err;
  CHECK(run_check(options, out, err) == 2);
  CHECK(err.str().empty());
  const test::JsonValue diagnostics = test::parse_json(out.str());
  REQUIRE(diagnostics.array().size() == 1);
  CHECK(diagnostics[0]["file"].string() == "/no/such/program.slp");
  CHECK(diagnostics[0]["line"].number() == 1);
  CHECK(diagnostics[0]["severity"].string() == "error");
  CHECK(diagnostics[0]["message"].string() == "cannot read: No such file or directory");
}

TEST_CASE("check warns when a program names the cell but loads no definitions to check it against",
          "[check]") {
  const Scratch scratch("no-definitions");
  const auto check = [](const std::string& file) {
    CheckOptions options;
    options.files = {file};
    std::ostringstream out, err;
    const int status = run_check(options, out, err);
    return std::pair(status, err.str());
  };
  const auto [status, err] =
      check(scratch.write("typo.slp", "LET n = 2\nMOVE puma TO strat\nMOVE puma TO end\n"));
  CHECK(status == 0);  // a warning
  CHECK(
      err.find("typo.slp:2:6: warning: `puma` and the program's other actuators, sensors and states are not "
               "checked: it loads no definition files") != std::string::npos);
  CHECK(err.find("warning", err.find("warning") + 1) == std::string::npos);  // once
  // In an expression too (a reading in a PRINT).
  CHECK(
      check(scratch.write("of.slp", "PRINT angle OF force\n")).second.find("of.slp:1:16: warning: `force`") !=
      std::string::npos);
  // No cell named: nothing to say; definitions loaded: the names are checked, no warning.
  CHECK(check(scratch.write("plain.slp", "LET n = 2\nPRINT n\n")).second.empty());
  const auto checked = check(scratch.write(
      "use.slp", "USE TASK \"" SLP_SOURCE_DIR "/definitions/layup/layup.itask\"\nMOVE puma BY (1, 0, 0, "
                 "0, 0, 0)\n"));
  CHECK(checked.first == 0);
  CHECK(checked.second.empty());
}

TEST_CASE("programs/typo.slp, README's example, gives the two errors README shows", "[check]") {
  CheckOptions options;
  options.files = {std::string(SLP_SOURCE_DIR) + "/programs/typo.slp"};
  std::ostringstream out, err;
  CHECK(run_check(options, out, err) == 1);
  CHECK(err.str().find("typo.slp:6:14: error: unknown state `strat`; did you mean `START`?") !=
        std::string::npos);
  CHECK(err.str().find("typo.slp:6:45: error: unknown sensor `camra`; did you mean `camera`?") !=
        std::string::npos);
}

}  // namespace slp
