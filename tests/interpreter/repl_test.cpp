#include "interpreter/repl.hpp"

#include <signal.h>
#include <unistd.h>
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../language/scratch.hpp"
#include "interpreter/repl_line_editor.hpp"
#include "language/signal_stop.hpp"

namespace slp {

namespace {

DefinitionPaths layup() {
  const std::string folder = std::string(SLP_FIXTURES_DIR) + "/layup/";
  return {folder + "layup.itask", folder + "layup.states", folder + "layup.pos"};
}

// A session on the lay-up cell, with what it printed.
struct LayupRepl {
  std::ostringstream out;
  std::ostringstream err;
  std::istringstream in;
  ReplSession session{layup(), "stdin", out, err, in};

  LayupRepl() { REQUIRE(session.start() == 0); }

  void lines(std::initializer_list<std::string_view> lines) {
    for (const std::string_view line : lines) session.take_line(line);
  }
  // What was printed since the last call.
  std::string take_out() { return take(out); }
  std::string take_err() { return take(err); }

 private:
  static std::string take(std::ostringstream& s) {
    std::string text = s.str();
    s.str("");
    return text;
  }
};

bool contains(const std::string& text, std::string_view part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST_CASE("a statement runs as soon as its line is complete", "[repl]") {
  LayupRepl s;
  s.lines({"PRINT \"ply \", 1 + 2"});
  CHECK(s.take_out() == "ply 3\n");
  CHECK(s.session.status() == 0);
  s.lines({"LET x = 4", "PRINT x * 2"});
  CHECK(s.take_out() == "8\n");
  CHECK(s.take_err().empty());
}

TEST_CASE("a block collects its lines up to its END", "[repl]") {
  LayupRepl s;
  s.lines({"REPEAT 2 TIMES"});
  CHECK(s.session.collecting());
  s.lines({"  PRINT \"again\"", ""});
  CHECK(s.session.collecting());
  CHECK(s.take_out().empty());
  s.lines({"END REPEAT"});
  CHECK_FALSE(s.session.collecting());
  CHECK(s.take_out() == "again\nagain\n");
  s.lines({"IF 1 < 2 THEN PRINT \"one line\" END IF"});
  CHECK(s.take_out() == "one line\n");
}

TEST_CASE("blank and comment lines run nothing", "[repl]") {
  LayupRepl s;
  s.lines({"", "   ", "# a comment"});
  CHECK_FALSE(s.session.collecting());
  CHECK(s.take_out().empty());
  CHECK(s.take_err().empty());
}

TEST_CASE("an error is reported and the session goes on", "[repl]") {
  LayupRepl s;
  s.lines({"PRINT 1", "MOVE pumaa TO start"});
  CHECK(s.take_out() == "1\n");
  const std::string err = s.take_err();
  INFO(err);
  // The chunk that began on line 2 of the input, its line 1, column 6.
  CHECK(contains(err, "<stdin:2>:1:6: error: unknown actuator `pumaa`"));
  CHECK(contains(err, "MOVE pumaa TO start\n     ^~~~~\n"));
  CHECK(s.session.status() == 1);
  s.lines({"MOVE puma TO start", "PRINT 2"});
  CHECK(s.take_out() == "2\n");
  CHECK(s.session.status() == 0);
}

TEST_CASE("a task defined in one chunk is performed in another", "[repl]") {
  LayupRepl s;
  s.lines({"TASK greet", "  PRINT \"hello\"", "END TASK", "PERFORM greet", "PERFORM greet"});
  CHECK(s.take_out() == "hello\nhello\n");
  CHECK(s.take_err().empty());
}

TEST_CASE("the commands show the cell and its pairs", "[repl]") {
  LayupRepl s;
  s.lines({":states"});
  CHECK(s.take_out() ==
        "States: current estimate\n"
        "  (x, y, z mm; o, a, t degrees: turn o about z, then a about the new y, then t about the new z;\n"
        "   rpy: the same turn as roll, pitch, yaw degrees about the fixed x, then y, then z axis)\n"
        "  STACK  (500, -300, 100, 0, 0, 0)\n"
        "  SAFE   (400, 0, 400, 0, 0, 0)\n"
        "  START  (450, 0, 150, 0, 0, 0)\n"
        "  END    (950, 0, 150, 0, 0, 0)\n");
  s.lines({":sensors"});
  CHECK(s.take_out() ==
        "Sensors: mounting, attributes\n"
        "  camera  dynamic  btow, wtob\n"
        "  force   dynamic  angle\n");
  s.lines({":actuators"});
  CHECK(contains(s.take_out(), "  puma   not known yet\n"));
  s.lines({":pair start force"});
  CHECK(s.take_out() == "No servo or feed-forward has used state `START` with sensor `force` yet.\n");
  s.lines({"MOVE puma TO start ACHIEVING 30 IN angle OF force", ":pair start force"});
  const std::string pair = s.take_out();
  INFO(pair);
  CHECK(contains(pair, "Pair START force: 1 cycle (x, y, z mm; o, a, t degrees about x, y, z)\n"));
  CHECK(contains(pair, "\n  K   ("));
  CHECK(contains(pair, "\n  P   ("));
  CHECK(contains(pair, ")   gain\n  P   ("));
  CHECK(contains(pair, ")   system noise\n  v   ("));
  CHECK(contains(pair, ")   measurement noise\n  r\u0302   (0, 0, 0, 0, 0, 0)   mean system error\n"));
  CHECK(contains(pair, "\n  v   ("));
  CHECK(contains(pair, "\n  r\u0302   ("));
  s.lines({":actuators"});
  // The servo turned the arm about the pivot until the force angle was within START's tolerance.
  const std::string actuators = s.take_out();
  CHECK(contains(actuators, "  puma   ("));
  CHECK(contains(actuators, "), at START\n"));
  CHECK(s.take_err().empty());
}

TEST_CASE("a command with a mistake says what would be right", "[repl]") {
  LayupRepl s;
  s.lines({":frobnicate"});
  CHECK(s.take_err() == "error: unknown command `:frobnicate`; `:help` lists the commands\n");
  CHECK(s.session.status() == 1);
  s.lines({":stats"});
  CHECK(s.take_err() ==
        "error: unknown command `:stats` (did you mean `:states`?); `:help` lists the commands\n");
  s.lines({":s"});
  CHECK(s.take_err() == "error: `:s` could be :states, :sensors\n");
  s.lines({":pair start"});
  CHECK(s.take_err() == "error: `:pair` needs a state and a sensor: `:pair STATE SENSOR`\n");
  s.lines({":pair strat force"});
  CHECK(s.take_err() == "error: unknown state `strat`; did you mean `START`?\n");
  s.lines({":pair start forse"});
  CHECK(s.take_err() == "error: unknown sensor `forse`; did you mean `force`?\n");
  s.lines({":states now"});
  CHECK(s.take_err() == "error: `:states` takes no arguments\n");
  s.lines({":load"});
  CHECK(s.take_err() == "error: `:load` needs a file: `:load FILE`\n");
  s.lines({":load /no/such/file.slp"});
  CHECK(contains(s.take_err(), "/no/such/file.slp: error: cannot read: "));
  CHECK(s.session.status() == 1);
  s.lines({":help"});
  CHECK(contains(s.take_out(),
                 "  :pair STATE SENSOR  the Kalman pair of a state and a sensor: K, P, u, v, r\u0302\n"));
  CHECK(s.session.status() == 0);
}

TEST_CASE("a command in the middle of a block leaves the block alone", "[repl]") {
  LayupRepl s;
  s.lines({"REPEAT 2 TIMES", ":sensors"});
  CHECK(contains(s.take_out(), "Sensors"));
  CHECK(s.session.collecting());
  s.lines({"PRINT 5", "END REPEAT"});
  CHECK(s.take_out() == "5\n5\n");
}

TEST_CASE(":load runs a file in the session and :reset forgets it", "[repl]") {
  // Named by the process, so that two builds testing at once do not share it.
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("slp_repl_test_load_" + std::to_string(getpid()) + ".slp");
  {
    std::ofstream f(file);
    f << "LET loaded = 7\nTASK twice\n  PRINT loaded * 2\nEND TASK\n";
  }
  LayupRepl s;
  s.lines({":load " + file.string()});
  std::filesystem::remove(file);
  CHECK(s.take_err().empty());
  s.lines({"PERFORM twice", "PRINT loaded"});
  CHECK(s.take_out() == "14\n7\n");
  CHECK(s.session.names().tasks == std::vector<std::string>{"twice"});
  s.lines({"REPEAT 3 TIMES", ":reset"});
  CHECK_FALSE(s.session.collecting());  // the unfinished block went with the rest
  CHECK(contains(s.take_out(), "Session reset"));
  s.lines({"PRINT loaded"});
  CHECK(contains(s.take_err(), "loaded"));
  CHECK(s.session.status() == 1);
  s.lines({":states"});
  CHECK(contains(s.take_out(), "START"));  // the definitions stay
}

TEST_CASE("piped input runs to its end and exits with the last chunk's status", "[repl]") {
  std::ostringstream out;
  std::ostringstream err;
  std::istringstream unused;
  SECTION("the last chunk succeeded") {
    ReplSession session(layup(), "stdin", out, err, unused);
    REQUIRE(session.start() == 0);
    std::istringstream in("PRINT nothing\nPRINT 1\n");
    CHECK(read_to_end(session, in) == 0);
    CHECK(out.str() == "1\n");
    CHECK(contains(err.str(), "<stdin:1>:1:7: error:"));
  }
  SECTION("the last chunk failed") {
    ReplSession session(layup(), "stdin", out, err, unused);
    REQUIRE(session.start() == 0);
    std::istringstream in("PRINT 1\nMOVE puma TO nowhere\n");
    CHECK(read_to_end(session, in) == 1);
  }
  SECTION("a block left open at the end runs, and its missing END is reported") {
    ReplSession session(layup(), "stdin", out, err, unused);
    REQUIRE(session.start() == 0);
    std::istringstream in("PRINT 1\nREPEAT 2 TIMES\n  PRINT 2\n");
    CHECK(read_to_end(session, in) == 1);
    CHECK(out.str() == "1\n");
    CHECK(contains(err.str(), "<stdin:2>:"));
    CHECK(contains(err.str(), "END REPEAT"));
  }
  SECTION(":quit stops reading and keeps the status") {
    ReplSession session(layup(), "stdin", out, err, unused);
    REQUIRE(session.start() == 0);
    std::istringstream in("PRINT 1\n:quit\nPRINT 2\n");
    CHECK(read_to_end(session, in) == 0);
    CHECK(out.str() == "1\n");
  }
}

TEST_CASE("a session does not start on definitions it cannot read", "[repl]") {
  std::ostringstream out;
  std::ostringstream err;
  std::istringstream in;
  ReplSession session(DefinitionPaths{"/no/such.itask", std::nullopt, std::nullopt}, "stdin", out, err, in);
  CHECK(session.start() == 2);
  CHECK(contains(err.str(), "/no/such.itask: error: cannot read: "));
}

TEST_CASE("the session's names are what completion offers", "[repl]") {
  LayupRepl s;
  s.lines({"LET count = 1", "TASK Pick", "END TASK"});
  const SessionNames names = s.session.names();
  CHECK(names.actuators == std::vector<std::string>{"puma", "table"});
  CHECK(names.sensors == std::vector<std::string>{"camera", "force"});
  CHECK(names.attributes == std::vector<std::string>{"btow", "wtob", "angle"});
  CHECK(names.states == std::vector<std::string>{"STACK", "SAFE", "START", "END"});
  CHECK(names.variables == std::vector<std::string>{"count", "cycle"});
  CHECK(names.tasks == std::vector<std::string>{"Pick"});
  CHECK(complete_line("MOVE ", "pu", names).candidates == std::vector<std::string>{"puma"});
}

TEST_CASE("the history file is $SLP_HISTORY, else under XDG_STATE_HOME, else in HOME", "[repl]") {
  using std::filesystem::path;
  CHECK(history_file("/tmp/h", "/state", "/home/u") == path("/tmp/h"));
  CHECK(history_file("", "/state", "/home/u") == std::nullopt);  // set and empty: no file
  CHECK(history_file(nullptr, "/state", "/home/u") == path("/state/slp/history"));
  CHECK(history_file(nullptr, "relative", "/home/u") == path("/home/u/.slp_history"));
  CHECK(history_file(nullptr, "", "/home/u") == path("/home/u/.slp_history"));
  CHECK(history_file(nullptr, nullptr, "/home/u") == path("/home/u/.slp_history"));
  CHECK(history_file(nullptr, nullptr, nullptr) == std::nullopt);
}

TEST_CASE("a work limit ends a chunk that would run too long, and the session goes on", "[repl]") {
  // RunOptions::work_limit, which the REPL's fuzz target sets: each loop round, statement and
  // straight-line step counts one.
  std::ostringstream out;
  std::ostringstream err;
  std::istringstream in;
  ReplSession session(layup(), "stdin", out, err, in, 1000);
  REQUIRE(session.start() == 0);
  session.take_line("REPEAT 100000000 TIMES");
  session.take_line("END REPEAT");
  CHECK(contains(err.str(),
                 "<stdin:1>:1:1: error: more than 1000 statements, loop rounds and steps executed (the "
                 "work limit)"));
  CHECK(session.status() == 1);
  err.str("");
  session.take_line("MOVE puma STRAIGHT TO start IN 1000000 STEPS");  // the most a line may have
  CHECK(contains(err.str(), "<stdin:3>:1:1: error: more than 1000 statements"));
  session.take_line("REPEAT 3 TIMES PRINT \"again\" END REPEAT");
  CHECK(out.str() == "again\nagain\nagain\n");
  CHECK(session.status() == 0);
}

}  // namespace slp

namespace slp {

namespace {

// A program in a folder of its own whose USE paths are relative to that folder, as those of
// programs/ are to programs/.
std::filesystem::path program_with_relative_uses(const std::string& name) {
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / ("slp-repl-" + name) / "programs";
  std::filesystem::remove_all(folder.parent_path());
  std::filesystem::create_directories(folder.parent_path() / "cell");
  for (const char* file : {"layup.itask", "layup.states", "layup.pos"}) {
    std::filesystem::copy_file(std::string(SLP_FIXTURES_DIR) + "/layup/" + file,
                               folder.parent_path() / "cell" / file);
  }
  std::filesystem::create_directories(folder);
  std::ofstream(folder / "cycles.slp") << "USE TASK \"../cell/layup.itask\"\n"
                                          "USE STATES \"../cell/layup.states\"\n"
                                          "USE POSITIONS \"../cell/layup.pos\"\n"
                                          "MOVE puma TO start ACHIEVING 30 IN angle OF force\n"
                                          "PRINT \"cycle \", cycle\n";
  return folder / "cycles.slp";
}

}  // namespace

TEST_CASE(":load reads a program's USE files from the program's folder", "[repl]") {
  const std::filesystem::path file = program_with_relative_uses("load");
  std::ostringstream out, err;
  std::istringstream in;
  ReplSession session(DefinitionPaths{}, "stdin", out, err, in);
  REQUIRE(session.start() == 0);
  session.take_line(":load " + file.string());
  CHECK(err.str().empty());
  CHECK(out.str() == "cycle 1\n");
  CHECK(session.status() == 0);
  std::filesystem::remove_all(file.parent_path().parent_path());
}

TEST_CASE(":run N runs the loaded program N cycles on, and :report shows the report so far", "[repl]") {
  const std::filesystem::path file = program_with_relative_uses("run");
  std::ostringstream out, err;
  std::istringstream in;
  ReplSession session(DefinitionPaths{}, "stdin", out, err, in);
  REQUIRE(session.start() == 0);
  session.take_line(":run 2");
  CHECK(err.str() == "error: `:run` runs the program `:load` ran last, and no program has been loaded\n");
  err.str("");
  session.take_line(":load " + file.string());  // cycle 1
  CHECK(out.str() == "cycle 1\n");
  out.str("");
  session.take_line(":run 3");
  CHECK(err.str().empty());
  CHECK(out.str() == "cycle 2\ncycle 3\ncycle 4\nRan 3 cycles of " + file.string() +
                         "; 4 cycles completed in this session.\n");
  out.str("");
  session.take_line(":run 1");
  CHECK(out.str() == "cycle 5\nRan 1 cycle of " + file.string() + "; 5 cycles completed in this session.\n");
  out.str("");
  session.take_line("PRINT cycle");  // a statement typed runs in the cycle after the last completed
  CHECK(out.str() == "6\n");
  out.str("");
  session.take_line(":report");
  // The cell kept what it learned: the USE of the files in force restarted nothing.
  CHECK(contains(out.str(), ": 5 cycles, weighting adaptive"));
  CHECK(contains(out.str(), "(START, force): 5 cycles"));
  CHECK(contains(out.str(), "START"));
  for (const char* wrong : {":run", ":run 0", ":run 1001", ":run two", ":run 2x"}) {
    err.str("");
    session.take_line(wrong);
    CHECK(contains(err.str(), "error: `:run` needs a number of cycles from 1 to 1000: `:run N`"));
    CHECK(session.status() == 1);
  }
  std::filesystem::remove_all(file.parent_path().parent_path());
}

TEST_CASE("the poses the commands print are readable, with roll-pitch-yaw when they turn", "[repl]") {
  LayupRepl s;
  // A turn of 1 degree about x: Z-Y-Z angles (-90, 1, 90), roll-pitch-yaw (1, 0, 0).
  s.lines({"TEACH tilted AS (450, 0, 170, -90, 1, 90)", ":states"});
  const std::string states = s.take_out();
  INFO(states);
  CHECK(contains(states, "\n  tilted  (450, 0, 170, -90, 1, 90) rpy (1, 0, 0)\n"));
  CHECK(contains(states, "\n  SAFE    (400, 0, 400, 0, 0, 0)\n"));  // no rpy: it does not turn
  // A turn about z alone: where a is 0 the whole of it is in t.
  s.lines({"SHIFT stack BY (0, 0, 0, 0, 0, 90)", ":states"});
  CHECK(contains(s.take_out(), "\n  STACK   (500, -300, 100, 0, 0, 90) rpy (0, 0, 90)\n"));
  // A SHIFT's angles are a correction's, 90 degrees about x here; the residue of the arithmetic
  // (89.99999999999999) is shown as 90.
  s.lines({"SHIFT safe BY (0, 0, 0, 90, 0, 0)", ":verbose on", "MOVE puma TO safe"});
  CHECK(s.take_out() ==
        "Motions that succeed now say so.\nok: puma is at SAFE (400, 0, 400, -90, 90, 90) rpy (90, 0, 0)\n");
  s.lines({":actuators"});
  const std::string actuators = s.take_out();
  INFO(actuators);
  CHECK(contains(actuators, "Actuators: where the cell believes they are\n  (x, y, z mm; o, a, t degrees"));
  CHECK(contains(actuators, "  puma   (400, 0, 400, -90, 90, 90) rpy (90, 0, 0), at SAFE\n"));
  CHECK(!contains(actuators, "89.9999"));
}

TEST_CASE(":verbose on says where a motion that succeeded left its actuator", "[repl]") {
  LayupRepl s;
  s.lines({":verbose on"});
  CHECK(s.take_out() == "Motions that succeed now say so.\n");
  s.lines({"MOVE puma TO safe", "PRINT 1"});
  CHECK(s.take_out() == "ok: puma is at SAFE (400, 0, 400, 0, 0, 0)\n1\n");
  s.lines({"MOVE puma TO start ACHIEVING 30 IN angle OF force"});
  CHECK(contains(s.take_out(), ", 1 condition met\n"));
  s.lines({":verbose off", "MOVE puma TO safe"});
  CHECK(s.take_out() == "Motions that succeed no longer say so.\n");
  // A relative move before any motion to a state: it moved, from a place the cell does not know
  // (issue 24: it said `table is where it is not known`).
  s.lines({":verbose on", "MOVE table BY (0, 0, 0, 15, 0, 0)"});
  CHECK(
      s.take_out() ==
      "Motions that succeed now say so.\nok: table moved; where it stands is not known yet (it has not been "
      "to a state)\n");
  s.lines({":verbose loud"});
  CHECK(s.take_err() == "error: `:verbose` takes `on` or `off`, not `loud`\n");
}

TEST_CASE("PRINT in a session shows six significant digits", "[repl]") {
  LayupRepl s;
  s.lines({"PRINT 1 / 3, \" \", 0.1 + 0.2, \" \", 449.4958860759494, \" \", 1000000, \" \", -0"});
  CHECK(s.take_out() == "0.333333 0.3 449.496 1e+06 0\n");
}

TEST_CASE("the session takes the run options it is given: --seed, --iteration-limit", "[repl]") {
  const auto first_reading = [](std::uint64_t seed) {
    RunOptions options;
    options.definitions = layup();
    options.seed = seed;
    std::ostringstream out, err;
    std::istringstream in;
    ReplSession session(options, "stdin", out, err, in);
    REQUIRE(session.start() == 0);
    session.take_line("MOVE puma TO start");
    session.take_line("PRINT angle OF force");
    return out.str();
  };
  CHECK(first_reading(1) == first_reading(1));
  CHECK(first_reading(1) != first_reading(2));
  RunOptions options;
  options.definitions = layup();
  options.iteration_limit = 0;
  std::ostringstream out, err;
  std::istringstream in;
  ReplSession session(options, "stdin", out, err, in);
  REQUIRE(session.start() == 0);
  session.take_line("SIMULATE OFFSET OF start AS (3, 0, 0, 0, 0, 0)");
  session.take_line("MOVE puma TO start ACHIEVING 128 IN btow OF camera");
  // One reading, then the limit: the servo stops short of its confidence and says so.
  CHECK(contains(err.str(), "servo of START with camera reached its iteration limit 0 with "));
}

TEST_CASE("a history folder that $SLP_HISTORY names is never made", "[repl]") {
  const std::filesystem::path scratch = std::filesystem::temp_directory_path() / "slp-history-folder-test";
  std::filesystem::remove_all(scratch);
  std::filesystem::create_directories(scratch);
  const auto warning = prepare_history_folder(scratch / "missing" / "history", false);
  REQUIRE(warning);
  CHECK(*warning == "warning: the folder of the history file `" + (scratch / "missing" / "history").string() +
                        "` does not exist; history is kept for this session only");
  CHECK_FALSE(std::filesystem::exists(scratch / "missing"));
  CHECK_FALSE(prepare_history_folder(scratch / "history", false));
  // The XDG default's folder is made.
  CHECK_FALSE(prepare_history_folder(scratch / "state" / "slp" / "history", true));
  CHECK(std::filesystem::is_directory(scratch / "state" / "slp"));
  std::filesystem::remove_all(scratch);
}

}  // namespace slp

namespace slp {

TEST_CASE(":define asks its questions from the lines that follow and writes the file", "[repl][define]") {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("slp-repl-define-" + std::to_string(::getpid()) + ".act");
  std::filesystem::remove(file);
  std::ostringstream out;
  std::ostringstream err;
  std::istringstream in("gripper\n300\n");
  ReplSession session(layup(), "stdin", out, err, in);
  REQUIRE(session.start() == 0);
  // A script's wrong answer ends the dialogue: nothing is written, the session goes on.
  session.take_line(":define actuator " + file.string());
  CHECK(session.status() == 1);
  CHECK(contains(err.str(), "error: the bus address of actuator `gripper` is 300, outside 0 to 255"));
  CHECK_FALSE(std::filesystem::exists(file));
  in.clear();
  in.str("gripper\n85\n.5\n0\n.1\n0\n");
  session.take_line(":define actuator " + file.string());
  CHECK(session.status() == 0);
  CHECK(contains(out.str(), "wrote `" + file.string() + "`"));
  std::ifstream written(file);
  std::stringstream text;
  text << written.rdbuf();
  CHECK(text.str() == "gripper, 85\n.5, 0\n.1, 0\n");
  // An existing file is not written over, and a wrong kind is told.
  session.take_line(":define actuator " + file.string());
  CHECK(contains(err.str(), "error: `" + file.string() + "` exists already"));
  session.take_line(":define robot");
  CHECK(contains(err.str(),
                 "error: `:define` takes actuator [FILE], sensor [FILE], task [FILE], states PROGRAM or "
                 "positions PROGRAM"));
  std::filesystem::remove(file);
}

TEST_CASE("in the REPL a SIGINT stops the chunk and the session goes on, and a SIGTERM ends it, 143",
          "[signals][repl]") {
  std::ostringstream out, err;
  std::istringstream in;
  ReplSession session(DefinitionPaths{}, "stdin", out, err, in);
  REQUIRE(session.start() == 0);
  SignalStop stop;
  session.use_stop(&stop);
  ::raise(SIGINT);
  session.take_line("PRINT \"not printed\"");
  CHECK_THAT(err.str(), Catch::Contains("<stdin:1>:1:1: error: interrupted by SIGINT"));
  CHECK(session.status() == 1);
  CHECK_FALSE(session.quit_requested());
  CHECK(stop.requested() == 0);  // forgotten: the next chunk runs
  session.take_line("PRINT \"goes on\"");
  CHECK(out.str() == "goes on\n");
  ::raise(SIGTERM);
  session.take_line("PRINT 1");
  CHECK(session.quit_requested());
  CHECK(session.signal_status() == 143);
  CHECK(out.str() == "goes on\n");
}

TEST_CASE("a task checked against one cell and performed after a USE TASK of another uses that one's names",
          "[repl][names]") {
  // The checks bound `camera` and `btow` to the lay-up task's first sensor and attribute; the
  // area-camera task's first sensor is `areacam` (first attribute `xcofg`). Bound by index alone,
  // the task would read that one: the binding holds the stamp of the task it was made in.
  LayupRepl s;
  s.lines({"TASK show", "  PRINT btow OF camera", "END TASK", "PERFORM show"});
  CHECK_FALSE(s.take_out().empty());
  CHECK(s.take_err().empty());
  s.lines({"USE TASK \"" SLP_FIXTURES_DIR "/areacam/areacam.itask\"", "PERFORM show"});
  CHECK(s.take_out().empty());
  // Looked up in the area-camera task: no sensor `camera` there, so `OF` takes it for a state.
  CHECK(contains(s.take_err(), "2:17: error: unknown state `camera`"));
}

}  // namespace slp

namespace slp {

TEST_CASE("the states a REPL task teaches keep the slots they were given when its line was checked",
          "[repl][names]") {
  // One line reserves a slot for `b` and then one for `a` (the order of the walk); `a` is taught
  // first. Each use finds its own state, whichever was made first.
  LayupRepl s;
  s.lines({"TASK teach_b", "  TEACH b AS (450, 0, 250, 0, 0, 0)", "END TASK", "TASK teach_a",
           "  TEACH a AS (450, 0, 300, 0, 0, 0)", "END TASK"});
  CHECK(s.take_err().empty());
  s.lines({"PRINT z OF b"});  // reserved, not taught yet: still not a state
  CHECK(contains(s.take_err(), "error: unknown state `b`"));
  s.lines({"PERFORM teach_a", "PRINT z OF a", "PERFORM teach_b", "PRINT z OF b, \" \", z OF a"});
  CHECK(s.take_err().empty());
  CHECK(s.take_out() == "300\n250 300\n");
  s.lines({"MOVE puma TO b", "PRINT z OF puma"});
  CHECK(s.take_err().empty());
  CHECK(s.take_out() == "250\n");
}

TEST_CASE("a task checked against one state file and performed after a USE STATES of another uses that one's",
          "[repl][names]") {
  // The checks bound `start` to the lay-up states' third slot; in `reversed.states` the third is
  // `safe`. Bound by slot alone, the task would read that one.
  const Scratch scratch("repl_use_states");
  const std::string states =
      scratch.write("reversed.states",
                    "END ( -5.0 , 0.0 , 10.0 , 0.0 , 0.0 , 0.0 )\n( 1.0 , 1.0 , 1.0 , 0.0 , 0.0 , 0.0 )\n"
                    "( 0.0 , 0.0 , 0.0 , 0.0 , 0.0 , 0.0 )\n\n"
                    "START ( 0.0 , 0.0 , 20.0 , 0.0 , 0.0 , 0.0 )\n( 1.0 , 1.0 , 1.0 , 0.0 , 0.0 , 0.0 )\n"
                    "( 0.0 , 0.0 , 0.0 , 0.0 , 0.0 , 0.0 )\n\n"
                    "SAFE ( 0.0 , 0.0 , 0.0 , 0.0 , 0.0 , 0.0 )\n( 0.0 , 0.0 , 0.0 , 0.0 , 0.0 , 0.0 )\n"
                    "( 0.0 , 0.0 , 0.0 , 0.0 , 0.0 , 0.0 )\n\n"
                    "STACK ( 0.0 , 0.0 , 50.0 , 0.0 , 0.0 , 0.0 )\n( 0.0 , 0.0 , 0.0 , 0.0 , 0.0 , 0.0 )\n"
                    "( 0.0 , 0.0 , 0.0 , 0.0 , 0.0 , 0.0 )\n");
  LayupRepl s;
  s.lines({"TASK show", "  PRINT x OF start", "END TASK", "PERFORM show"});
  CHECK(s.take_err().empty());
  CHECK(s.take_out() == "450\n");
  s.lines({"USE STATES \"" + states + "\"", "PERFORM show"});
  CHECK(s.take_err().empty());
  CHECK(s.take_out() == "450\n");  // `start` of the positions file, not `safe` (400)
}

TEST_CASE(
    ":teach writes where the actuator stands as a state's taught position, and teaches it in the session",
    "[repl][teach]") {
  const Scratch scratch("repl_teach");
  const std::string folder = std::string(SLP_FIXTURES_DIR) + "/layup/";
  // `END` is not in this positions file; `START` is, spelled as the shipped file spells it.
  const std::string positions = scratch.write("cell.pos",
                                              "# taught by hand\n"
                                              "START ( 450.0 , 0.0 , 150.0 , 0.0 , 0.0 , 0.0 )\n"
                                              "SAFE  ( 400.0 , 0.0 , 400.0 , 0.0 , 0.0 , 0.0 )\n");
  std::ostringstream out, err;
  std::istringstream in;
  ReplSession session(DefinitionPaths{folder + "layup.itask", folder + "layup.states", positions}, "stdin",
                      out, err, in);
  REQUIRE(session.start() == 0);
  const auto file = [&] {
    std::ifstream f(positions);
    std::stringstream text;
    text << f.rdbuf();
    return text.str();
  };
  // Before a motion where the arm stands is not known; the cell has two actuators.
  session.take_line(":teach end puma");
  CHECK(contains(err.str(), "error: where `puma` stands is not known yet: move it first (MOVE)"));
  session.take_line(":teach end");
  CHECK(contains(err.str(),
                 "error: `:teach` needs the actuator when the cell has several: `:teach end "
                 "ACTUATOR` (puma, table)"));
  session.take_line(":teach nowhere puma");
  CHECK(contains(err.str(), "error: unknown state `nowhere`"));
  session.take_line(":teach end pumaa");
  CHECK(contains(err.str(), "error: unknown actuator `pumaa`; did you mean `puma`?"));
  CHECK(session.status() == 1);
  session.take_line("MOVE puma TO start");
  session.take_line("MOVE puma BY (500, 0, 0.125, 0, 0, 0)");
  err.str("");
  session.take_line(":teach end puma");
  CHECK(err.str().empty());
  CHECK(session.status() == 0);
  CHECK(
      contains(out.str(), "Taught `END` where puma stands, (950, 0, 150.125, 0, 0, 0); wrote `" + positions));
  // Added at the end; the other lines and the comment as they were.
  CHECK(file() ==
        "# taught by hand\n"
        "START ( 450.0 , 0.0 , 150.0 , 0.0 , 0.0 , 0.0 )\n"
        "SAFE  ( 400.0 , 0.0 , 400.0 , 0.0 , 0.0 , 0.0 )\n"
        "END (950, 0, 150.125, 0, 0, 0)\n");
  // The session's state is taught too.
  out.str("");
  session.take_line("PRINT z OF end");
  CHECK(out.str() == "150.125\n");
  // Taught again: its line is replaced, the file's spelling kept.
  session.take_line("MOVE puma TO safe");
  session.take_line(":teach start puma");
  CHECK(file() ==
        "# taught by hand\n"
        "START (400, 0, 400, 0, 0, 0)\n"
        "SAFE  ( 400.0 , 0.0 , 400.0 , 0.0 , 0.0 , 0.0 )\n"
        "END (950, 0, 150.125, 0, 0, 0)\n");
  // A state the state file lacks (taught by the session only) has no place in the positions file.
  session.take_line("TEACH above AS (450, 0, 300, 0, 0, 0)");
  err.str("");
  session.take_line(":teach above puma");
  CHECK(contains(err.str(), "error: `above` is not a state of the state file `"));
  CHECK(file().find("above") == std::string::npos);
}

TEST_CASE(":teach with no positions file in force says how to give one, and writes nothing",
          "[repl][teach]") {
  const std::string folder = std::string(SLP_FIXTURES_DIR) + "/layup/";
  std::ostringstream out, err;
  std::istringstream in;
  ReplSession session(DefinitionPaths{folder + "layup.itask", folder + "layup.states", std::nullopt}, "stdin",
                      out, err, in);
  REQUIRE(session.start() == 0);
  session.take_line("TEACH start AS (450, 0, 150, 0, 0, 0)");
  session.take_line("MOVE puma TO start");
  session.take_line(":teach start puma");
  CHECK(contains(err.str(), "error: no positions file is in force: start the session with --positions FILE"));
  CHECK(session.status() == 1);
}

}  // namespace slp
