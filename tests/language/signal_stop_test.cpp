// Signals turned into a stop (signal_stop.hpp): what the handler records, the handlers put back,
// the interruptible line read of the `--step` prompt, and a run stopped from outside in the middle
// of a cycle (halted, the model of the cycles completed kept, the report so far, 128 + the signal).

#include <fmt/format.h>
#include <catch2/catch.hpp>

#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "language/session.hpp"
#include "language/signal_stop.hpp"
#include "runtime/learned_model.hpp"
#include "scratch.hpp"

namespace slp {

namespace {

// A stop that comes once `after` questions have been answered "go on" (after < 0: never); counts
// the questions either way.
class StopAfter final : public StopRequest {
 public:
  int after = -1;
  mutable int asked = 0;

  int requested() const noexcept override {
    ++asked;
    return after >= 0 && asked > after ? SIGTERM : 0;
  }
  bool emergency() const noexcept override { return false; }
  std::string reason() const override { return "interrupted by SIGTERM"; }
};

const std::string two_moves = "USE TASK \"" SLP_SOURCE_DIR
                              "/definitions/layup/layup.itask\"\n"
                              "USE STATES \"" SLP_SOURCE_DIR
                              "/definitions/layup/layup.states\"\n"
                              "USE POSITIONS \"" SLP_SOURCE_DIR
                              "/definitions/layup/layup.pos\"\n"
                              "MOVE puma TO start ACHIEVING 128 IN btow OF camera\n"
                              "MOVE puma TO end\n";

struct Run {
  int status = 0;
  std::string out, err;
};

Run run(const std::string& program, RunOptions options) {
  std::ostringstream out, err;
  std::istringstream in;
  Session session(std::move(options), out, err, in);
  Run result;
  result.status = session.run_file(program);
  result.out = out.str();
  result.err = err.str();
  return result;
}

}  // namespace

TEST_CASE(
    "a signal is only recorded: the first names the stop and its status, a second makes it an emergency",
    "[signals]") {
  const SignalStop stop;
  CHECK(stop.requested() == 0);
  ::raise(SIGTERM);
  CHECK(stop.requested() == SIGTERM);
  CHECK(stop.exit_status() == 143);
  CHECK(stop.reason() == "interrupted by SIGTERM");
  CHECK_FALSE(stop.emergency());
  ::raise(SIGINT);
  CHECK(stop.requested() == SIGTERM);
  CHECK(stop.emergency());
  const_cast<SignalStop&>(stop).clear();
  CHECK(stop.requested() == 0);
  CHECK_FALSE(stop.emergency());
  ::raise(SIGHUP);
  CHECK(stop.exit_status() == 129);
  CHECK(signal_name(SIGINT) == "SIGINT");
  CHECK(signal_name(SIGUSR1) == fmt::format("signal {}", SIGUSR1));
}

TEST_CASE("the handlers do not restart an interrupted read, and the old ones come back", "[signals]") {
  struct sigaction before {};
  before.sa_handler = SIG_IGN;
  struct sigaction saved {};
  sigaction(SIGHUP, &before, &saved);
  {
    const SignalStop stop;
    struct sigaction now {};
    sigaction(SIGHUP, nullptr, &now);
    CHECK(now.sa_handler != SIG_IGN);
    CHECK((now.sa_flags & SA_RESTART) == 0);  // a blocking read returns EINTR
  }
  struct sigaction after {};
  sigaction(SIGHUP, nullptr, &after);
  CHECK(after.sa_handler == SIG_IGN);
  sigaction(SIGHUP, &saved, nullptr);
}

TEST_CASE("the step prompt's read takes one line at a time and ends at a signal", "[signals]") {
  const SignalStop stop;
  int ends[2];
  REQUIRE(::pipe(ends) == 0);
  const std::string text = "first\nsecond\r\nlast";
  REQUIRE(::write(ends[1], text.data(), text.size()) == static_cast<ssize_t>(text.size()));
  std::string line;
  CHECK(read_line_until_stop(ends[0], line) == LineRead::line);
  CHECK(line == "first");
  CHECK(read_line_until_stop(ends[0], line) == LineRead::line);
  CHECK(line == "second");
  // A signal recorded before the wait is not lost: the wait ends at once, nothing read.
  ::raise(SIGINT);
  CHECK(read_line_until_stop(ends[0], line) == LineRead::stopped);
  const_cast<SignalStop&>(stop).clear();
  ::close(ends[1]);
  CHECK(read_line_until_stop(ends[0], line) == LineRead::line);  // the unfinished last line
  CHECK(line == "last");
  CHECK(read_line_until_stop(ends[0], line) == LineRead::end);
  ::close(ends[0]);
}

TEST_CASE("a run stopped in its second cycle is halted, keeps the first cycle's model and reports it",
          "[signals]") {
  const Scratch scratch("signal-run");
  const std::string program = (scratch.folder / "two.slp").string();
  std::ofstream(program) << two_moves;
  const std::string model = (scratch.folder / "two.model").string();

  // How many times one cycle asks whether to stop.
  StopAfter counting;
  RunOptions one;
  one.stop = &counting;
  REQUIRE(run(program, one).status == 0);
  const int per_cycle = counting.asked;
  REQUIRE(per_cycle > 10);

  StopAfter stop;
  stop.after = per_cycle + 6;  // in the second cycle's first motion
  RunOptions options;
  options.cycles = 3;
  options.verbose = true;
  options.learned = model;
  options.stop = &stop;
  // The report is the front end's (interpreter/run_report.hpp): a reporter of the cycles it is given.
  options.reporter = [](std::ostream& out, const RunDescription& run, const Engine&, bool) {
    out << run.program << ": " << run.cycles << " cycle" << (run.cycles == 1 ? "" : "s") << ", ";
  };
  const Run stopped = run(program, options);
  CHECK(stopped.status == 128 + SIGTERM);
  CHECK_THAT(stopped.err, Catch::Contains("two.slp:4:1: error: interrupted by SIGTERM"));
  // The last commands are the halts (12) of both actuators; then the report of one cycle.
  CHECK_THAT(stopped.out, Catch::Contains("puma (address 80): 12 (halt) -> 99\n"
                                          "table (address 82): 12 (halt) -> 99\n" +
                                          program + ": 1 cycle, "));
  CHECK(read_learned_model_file(model).program_cycles == 1);
  for (const auto& entry : std::filesystem::directory_iterator(scratch.folder)) {
    CHECK(entry.path().filename().string().find(".tmp-") == std::string::npos);
  }
}

TEST_CASE("a stop at the step prompt, by end of input or `q`, sends nothing more and ends with status 1",
          "[signals][step]") {
  const Scratch scratch("step-stop");
  const std::string program = (scratch.folder / "two.slp").string();
  std::ofstream(program) << two_moves;
  for (const std::string& answers : {std::string("\n"), std::string("\n  q \n\n")}) {
    std::ostringstream out, err;
    std::istringstream in(answers);
    RunOptions options;
    options.step = true;
    options.verbose = true;
    Session session(options, out, err, in);
    CHECK(session.run_file(program) == 1);
    CHECK(session.stop_status() == 1);
    // One motion was confirmed and sent, the next one was not: the halts follow.
    CHECK_THAT(out.str(), Catch::Contains("3 (move to a state) (450, 0, 170, 0, 0, 0) -> 99\n"
                                          "puma (address 80): 1 (set speed) 50 -> 99\n"
                                          "puma (address 80): 12 (halt) -> 99\n"));
    CHECK_THAT(err.str(),
               Catch::Contains(answers == "\n" ? "error: stopped at the --step prompt: standard input ended"
                                               : "error: stopped at the --step prompt (`q`)"));
  }
}

}  // namespace slp
