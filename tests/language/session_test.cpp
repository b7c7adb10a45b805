// Running programs (language/session.hpp): counts beyond their limits, estimates that would not be
// finite and states without a taught position stop the run where the program caused them, after
// every actuator is halted, and nothing that is not finite reaches a device.

#include "language/session.hpp"
#include "scratch.hpp"
#include "verbose_run.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace slp {
namespace {

const std::string layup = std::string(SLP_SOURCE_DIR) + "/definitions/layup/";

using RunResult = test::VerboseRun;

// Runs `program` (after the lay-up cell's USE lines, unless `positions` names another file) with
// --verbose, so that every command sent is in `out`.
// `program` after the lay-up cell's USE lines (`positions` for its positions file if given), as
// the file p.slp of `scratch`.
std::string layup_program(const Scratch& scratch, const std::string& program,
                          const std::string& positions = "") {
  const std::string text = "USE TASK \"" + layup + "layup.itask\"\nUSE STATES \"" + layup +
                           "layup.states\"\nUSE POSITIONS \"" +
                           (positions.empty() ? layup + "layup.pos" : positions) + "\"\n" + program;
  return scratch.write("p.slp", text);
}

RunResult run(const Scratch& scratch, const std::string& program, const std::string& positions = "") {
  return test::run_verbose(layup_program(scratch, program, positions));
}

}  // namespace

TEST_CASE("a computed count beyond its limit stops the run at the expression, with the value computed",
          "[interpreter][counts]") {
  const Scratch scratch("counts");
  RunResult r = run(scratch, "LET n = 1e19\nREPEAT n TIMES\n  PRINT \"never\"\nEND REPEAT\n");
  CHECK(r.status == 1);
  CHECK_THAT(r.err, Catch::Contains("p.slp:5:8: error: a loop count must be at most 1000000000, not 1e+19"));
  CHECK(r.out.find("never") == std::string::npos);

  r = run(scratch, "LET top = 1e300\nFOR i FROM 0 TO top\n  PRINT \"never\"\nEND FOR\n");
  CHECK(r.status == 1);
  CHECK_THAT(r.err,
             Catch::Contains("p.slp:5:12: error: a `FOR` loop goes round at most 1000000000 times; this "
                             "one would go round 1e+300 times (from 0 to 1e+300 in steps of 1)"));
  r = run(scratch, "LET tiny = 1e-300\nFOR i FROM 0 TO 1 STEP tiny\nEND FOR\n");
  CHECK_THAT(r.err,
             Catch::Contains("p.slp:5:12: error: a `FOR` loop goes round at most 1000000000 times; this "
                             "one would go round 1e+300 times (from 0 to 1 in steps of 1e-300)"));
  // Bounds whose difference overflows: too many rounds one way, none the other.
  r = run(scratch, "LET big = 1e308\nFOR i FROM -big TO big\nEND FOR\n");
  CHECK_THAT(r.err,
             Catch::Contains(
                 "this one would go round infinitely many times (from -1e+308 to 1e+308 in steps of 1)"));
  r = run(scratch, "LET big = 1e308\nFOR i FROM big TO -big\n  PRINT \"never\"\nEND FOR\nPRINT \"done\"\n");
  CHECK(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("done"));
  CHECK(r.out.find("never") == std::string::npos);
  // The largest REPEAT count is accepted (the body is empty: nothing to wait for but the count).
  r = run(scratch, "LET n = 3\nREPEAT n TIMES\n  PRINT \"round\"\nEND REPEAT\n");
  CHECK(r.status == 0);

  for (const char* steps : {"4294967297", "2147483648", "1000001"}) {
    r = run(scratch, std::string("LET n = ") + steps + "\nMOVE puma STRAIGHT TO end IN n STEPS\n");
    CHECK(r.status == 1);
    CHECK_THAT(r.err, Catch::Contains(std::string("p.slp:5:30: error: the number of steps must be at most "
                                                  "1000000, not ") +
                                      steps));
    CHECK(r.out.find("move to a state in a straight line") == std::string::npos);
  }
}

TEST_CASE("a SHIFT that would make an estimate not finite stops the run there, and nothing infinite is sent",
          "[interpreter][finite]") {
  const Scratch scratch("shift");
  const RunResult r = run(scratch,
                          "MOVE puma TO start\n"
                          "SHIFT start BY (1e308, 0, 0, 0, 0, 0)\n"
                          "SHIFT start BY (1e308, 0, 0, 0, 0, 0)\n"
                          "MOVE puma TO safe\n"
                          "MOVE puma TO start\n");
  CHECK(r.status == 1);
  CHECK_THAT(r.err,
             Catch::Contains("p.slp:6:1: error: state `START`: the shift by (1e+308, 0, 0, 0, 0, 0) makes "
                             "its estimate (inf, 0, 150, 0, 0, 0), which is not finite"));
  CHECK(r.out.find("inf") == std::string::npos);
  CHECK(r.out.find("nan") == std::string::npos);
  CHECK_THAT(r.out, Catch::Contains("12 (halt)"));
  CHECK(r.out.find("SAFE") == std::string::npos);  // no later statement ran
}

TEST_CASE("a state without a taught position stops the run at its first motion, unless taught before it",
          "[interpreter][positions]") {
  const Scratch scratch("positions");
  const std::string positions = scratch.write("no_end.pos",
                                              "STACK ( 500.0 , -300.0 , 100.0 , 0.0 , 0.0 , 0.0 )\n"
                                              "SAFE  ( 400.0 , 0.0 , 400.0 , 0.0 , 0.0 , 0.0 )\n"
                                              "START ( 450.0 , 0.0 , 150.0 , 0.0 , 0.0 , 0.0 )\n");
  // In an IF the motion may not run: the run starts, and stops at it.
  RunResult r = run(scratch, "MOVE puma TO start\nIF cycle = 1 THEN\nMOVE puma TO end\nEND IF\n", positions);
  CHECK(r.status == 1);
  // (The file's name is the path given, which a message may cut.)
  CHECK_THAT(r.err,
             Catch::Contains("p.slp:6:1: error: state `END` has no taught position: the positions file `"));
  CHECK_THAT(r.err,
             Catch::Contains("` gives none, and nothing has taught it (TEACH or DEFINE) before this motion"));
  CHECK_THAT(r.err, Catch::Contains("p.slp:6:1: warning: state `END` has no taught position"));
  CHECK_THAT(r.out, Catch::Contains("START"));
  CHECK(r.out.find("END") == std::string::npos);  // nothing was sent towards it
  CHECK_THAT(r.out, Catch::Contains("12 (halt)"));

  // Every run reaches it: the run does not start, nothing is sent (issue 24).
  r = run(scratch, "MOVE puma TO start\nMOVE puma TO end\n", positions);
  CHECK(r.status == 1);
  CHECK_THAT(r.err, Catch::Contains("p.slp:5:1: error: state `END` has no taught position"));
  CHECK_THAT(r.err, Catch::Contains("so the run does not start (nothing has moved)"));
  CHECK(r.err.find("warning") == std::string::npos);  // the warning became the error
  CHECK(r.out.find("START") == std::string::npos);

  r = run(scratch, "IF cycle = 1 THEN\nMOVE puma STRAIGHT TO end IN 2 STEPS\nEND IF\n", positions);
  CHECK_THAT(r.err, Catch::Contains("p.slp:5:1: error: state `END` has no taught position"));

  r = run(scratch, "TEACH end AS (950, 0, 150, 0, 0, 0)\nMOVE puma TO end\nPRINT \"there\"\n", positions);
  CHECK(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("there"));
}

}  // namespace slp

namespace slp {
namespace {

// How many times a name was searched for: the installed task's actuators, sensors and I/O
// channels, the states, the variables and the tasks.
std::size_t name_lookups(const Session& session) { return session.name_lookups(); }

// Runs `program` (a whole program, `text`; else after the lay-up cell's USE lines) for `cycles`
// program cycles; the searches by name it made.
std::size_t lookups_running(const Scratch& scratch, const std::string& program, int cycles,
                            bool text = false) {
  const std::string file = text ? scratch.write("p.slp", program) : layup_program(scratch, program);
  RunOptions options;
  options.report = false;
  options.cycles = cycles;
  std::ostringstream out, err;
  std::istringstream in;
  Session session(options, out, err, in);
  REQUIRE(session.run_file(file) == 0);
  INFO(err.str());
  return name_lookups(session);
}

}  // namespace

TEST_CASE("a checked program runs without looking a sensor or an actuator up by name",
          "[interpreter][names]") {
  const Scratch scratch("bound_names");
  // Servoed motion (a servo cycle per increment reads the sensor), a sensor's attribute read in an
  // expression, the statements that name an actuator.
  const std::string program =
      "SET SPEED OF puma TO 50\n"
      "SET ACCELERATION OF puma TO 50\n"
      "REPEAT 3 TIMES\n"
      "  MOVE puma TO start ACHIEVING 128 IN btow OF camera\n"
      "  PRINT btow OF camera\n"
      "  MOVE puma TO end\n"
      "END REPEAT\n"
      "HALT puma\n";
  // The checks look every name up once; running the program more cycles, and every statement more
  // times, looks nothing up again.
  const std::size_t once = lookups_running(scratch, program, 1);
  CHECK(once > 0);  // the checks did look the names up (the counter counts)
  CHECK(lookups_running(scratch, program, 4) == once);
  CHECK(lookups_running(scratch, "REPEAT 20 TIMES\n" + program + "END REPEAT\n", 1) ==
        lookups_running(scratch, "REPEAT 2 TIMES\n" + program + "END REPEAT\n", 1));
}

TEST_CASE("a checked program runs without looking a state, an I/O channel, a variable or a task up by name",
          "[interpreter][names]") {
  const Scratch scratch("bound_slots");
  const std::string pegs = std::string(SLP_SOURCE_DIR) + "/definitions/pegs/";
  const std::string cell = "USE TASK \"" + pegs + "pegs.itask\"\nUSE STATES \"" + pegs +
                           "pegs.states\"\nUSE POSITIONS \"" + pegs + "pegs.pos\"\n";
  // States moved to, indexed, taught and defined by the program, read (`x OF`), searched around and
  // fed forward to; outputs set, inputs simulated, waited for and read, an I/O device failed and
  // recovered; variables of LET and FOR, a task's parameter, a PERFORM; an actuator's pose.
  const std::string body =
      "SIMULATE CONTACT OF zerror OF ircc AT hole\n"
      "TEACH above AS (0, 0, 60, 0, 0, 0)\n"
      "LET total = 0\n"
      "FOR peg FROM 1 TO 2\n"
      "  MOVE puma TO above\n"
      "  DEFINE here AS POSITION OF puma\n"
      "  MOVE puma TO peg INDEXED BY peg_index\n"
      "  SET valve OF gripper TO ON\n"
      "  SIMULATE INPUT present OF partswitch AS ON AFTER 0.1 SECONDS\n"
      "  WAIT FOR present OF partswitch WITHIN 1 SECONDS\n"
      "  PERFORM place(peg)\n"
      "  LET total = total + x OF hole + z OF puma + x OF above + z OF here + present OF partswitch\n"
      "  SET valve OF gripper TO OFF\n"
      "  SIMULATE FAILURE OF partswitch\n"
      "  SIMULATE RECOVERY OF partswitch\n"
      "END FOR\n"
      "END INDEXING peg\n"
      "PRINT total\n"
      "TASK place(n)\n"
      "  MOVE puma TO hole\n"
      "  SEARCH puma AROUND hole IN SPIRAL WITHIN 4 MM STEP 4 MM FOR xerror OF ircc, yerror OF ircc\n"
      "  FEED-FORWARD ERROR BETWEEN xerror OF ircc AND 0 TO hole\n"
      "  INDEX hole BY hole_index\n"
      "  LET total = total + n\n"
      "END TASK\n";
  const std::size_t once = lookups_running(scratch, cell + body, 1, true);
  CHECK(once > 0);  // the checks did look the names up (the counter counts)
  CHECK(lookups_running(scratch, cell + body, 4, true) == once);
  // The loop's body 2 or 20 times.
  std::string twenty = body;
  twenty.replace(twenty.find("TO 2\n"), 5, "TO 20\n");
  CHECK(lookups_running(scratch, cell + twenty, 1, true) == once);
}

}  // namespace slp

namespace slp {
namespace {

// A stop asked for by the test: SIGINT (2) once `asked` is set.
struct TestStop final : StopRequest {
  bool asked = false;
  int requested() const noexcept override { return asked ? 2 : 0; }
  bool emergency() const noexcept override { return false; }
  std::string reason() const override { return "interrupted by SIGINT"; }
};

}  // namespace

TEST_CASE("a stop between two cycles is reported as that, not at the program's first line",
          "[interpreter][stop]") {
  // Issue 24: a SIGINT while the learned model was written after a cycle was reported at line 1,
  // the `USE TASK` line, which never runs. The stop is asked for after the last statement of the
  // first cycle has run, so it is first seen between the cycles.
  const Scratch scratch("stop-between");
  const std::string file = layup_program(scratch, "MOVE puma TO start\nPRINT \"cycle \", cycle\n");
  TestStop stop;
  RunOptions options;
  options.report = false;
  options.cycles = 3;
  options.stop = &stop;
  std::ostringstream out, err;
  std::istringstream in;
  Session session(options, out, err, in);
  session.after_each_statement([&](const Statement& s) {
    if (std::holds_alternative<PrintStatement>(s.node)) stop.asked = true;
  });
  CHECK(session.run_file(file) == 130);
  CHECK(out.str() == "cycle 1\n");
  CHECK(session.cycles_completed() == 1);
  INFO(err.str());
  CHECK(err.str() ==
        file + ": error: interrupted by SIGINT between cycles 1 and 2: no statement was running\n");
  CHECK(err.str().find("p.slp:1:") == std::string::npos);
}

}  // namespace slp
