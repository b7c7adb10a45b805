// The reading scope of a statement (language/reading_scope.hpp, language.md *Expressions*): one
// reading per sensor until the scope is cleared, nothing kept of a reading that failed, and no
// allocation once made; in a run, the requests each kind of statement sends (counted in the lines
// --verbose prints for every request).

#include "language/reading_scope.hpp"

#include <catch2/catch.hpp>

#include <span>
#include <sstream>
#include <stdexcept>
#include <string>

#include "language/session.hpp"
#include "scratch.hpp"
#include "verbose_run.hpp"

namespace slp {
namespace {

Sensor two_attribute_sensor(const std::string& name, int address) {
  return Sensor(name, SensorMounting::dynamic_sensor, address, 1, 2, {"a", "b"},
                {{Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero()},
                 {Eigen::Vector3d(0, 1, 0), Eigen::Vector3d::Zero()}},
                Vector6::Zero());
}

// A slave whose every reading differs from the last: (n, 10 n) for the n-th request.
struct CountingSlave {
  int requests = 0;
  void operator()(SensorReply& reply) {
    ++requests;
    reply.count = 2;
    reply.values[0] = requests;
    reply.values[1] = 10.0 * requests;
  }
};

}  // namespace

TEST_CASE("a reading scope reads each sensor once, every attribute from that one reply", "[reading_scope]") {
  const Sensor first = two_attribute_sensor("first", 1);
  const Sensor second = two_attribute_sensor("second", 2);
  ReadingScope scope(2);
  CountingSlave slave;
  const SensorReply& a = scope.reading(first, slave);
  CHECK(a.values[0] == 1);
  const SensorReply& b = scope.reading(first, slave);
  CHECK(slave.requests == 1);  // the same reading: attribute a and b are of one moment
  CHECK(b.values[0] == 1);
  CHECK(b.values[1] == 10);
  CHECK(scope.reading(second, slave).values[0] == 2);  // another sensor: a request of its own
  CHECK(scope.reading(first, slave).values[1] == 10);
  CHECK(slave.requests == 2);
  CHECK(scope.size() == 2);

  scope.clear();  // the next statement: read anew
  CHECK(scope.size() == 0);
  CHECK(scope.reading(first, slave).values[0] == 3);
  CHECK(scope.reading(first, slave).values[0] == 3);
  CHECK(slave.requests == 3);
}

TEST_CASE("a reading that fails is not kept: the next use of the sensor asks again", "[reading_scope]") {
  const Sensor sensor = two_attribute_sensor("s", 1);
  ReadingScope scope(1);
  int requests = 0;
  const auto failing = [&](SensorReply&) {
    ++requests;
    throw std::runtime_error("terminator 2");
  };
  CHECK_THROWS_AS(scope.reading(sensor, failing), std::runtime_error);
  CHECK(scope.size() == 0);
  CountingSlave slave;
  CHECK(scope.reading(sensor, slave).values[0] == 1);
  CHECK(requests == 1);
  CHECK(slave.requests == 1);
}

TEST_CASE("a reading scope keeps its storage: no allocation once made for the task's sensors",
          "[reading_scope]") {
  const Sensor first = two_attribute_sensor("first", 1);
  const Sensor second = two_attribute_sensor("second", 2);
  ReadingScope scope(2);
  CountingSlave slave;
  // The capacity reserved is never exceeded: every statement's scope, however many sensors of
  // the task it reads, fits in it (a cleared vector keeps its storage).
  const SensorReply* kept = &scope.reading(first, slave);
  scope.reading(second, slave);
  CHECK(&scope.reading(first, slave) == kept);  // not moved: no reallocation
  bool same_storage = true;
  for (int n = 0; n < 1000; ++n) {
    scope.clear();
    same_storage = same_storage && &scope.reading(second, slave) == kept;  // the first entry's place
    scope.reading(first, slave);
  }
  CHECK(same_storage);
  CHECK(slave.requests == 2 + 2000);
}

}  // namespace slp

// --- The scope in a run: device requests counted in --verbose's lines ---------------------------

namespace slp {
namespace {

const std::string pegs = std::string(SLP_SOURCE_DIR) + "/definitions/pegs/";

struct Counted {
  int status = 0;
  int ircc_requests = 0;  // after the marker PRINT "--"
  std::string out, err;
};

// Runs `program` on the pegs cell with --verbose and counts the requests to `ircc` printed after
// the line `--` the program prints first.
Counted count_requests(const std::string& program) {
  const Scratch scratch("reading-scope");
  const std::string text = "USE TASK \"" + pegs + "pegs.itask\"\nUSE STATES \"" + pegs +
                           "pegs.states\"\nUSE POSITIONS \"" + pegs + "pegs.pos\"\n" +
                           "SIMULATE CONTACT OF zerror OF ircc AT hole\nMOVE puma TO hole\nPRINT \"--\"\n" +
                           program;
  const test::VerboseRun run = test::run_verbose(scratch.write("p.slp", text));
  Counted counted;
  counted.status = run.status;
  counted.out = run.out;
  counted.err = run.err;
  const auto marker = counted.out.find("--\n");
  std::istringstream lines(marker == std::string::npos ? std::string() : counted.out.substr(marker));
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("ircc (address 90, activation 20): reading", 0) == 0) ++counted.ircc_requests;
  }
  return counted;
}

struct RequestCase {
  const char* program;
  int requests;  // to ircc after the marker
  int status = 0;
};

// Runs each case's program and checks its status and its count of requests to `ircc`.
void check_request_counts(std::span<const RequestCase> cases) {
  for (const RequestCase& c : cases) {
    INFO(c.program);
    const Counted counted = count_requests(c.program);
    INFO(counted.out);
    INFO(counted.err);
    CHECK(counted.status == c.status);
    CHECK(counted.ircc_requests == c.requests);
  }
}

}  // namespace

TEST_CASE("within one statement every attribute of a sensor comes from one request", "[reading_scope][run]") {
  const RequestCase cases[] = {
      {"PRINT xerror OF ircc, yerror OF ircc, zerror OF ircc\n", 1},
      {"LET d = xerror OF ircc - xerror OF ircc\nPRINT d\n", 1},
      {"PRINT xerror OF ircc\nPRINT yerror OF ircc\n", 2},  // two statements, two readings
      {"IF xerror OF ircc > 900 THEN\n  PRINT 1\nELSE IF yerror OF ircc > 900 OR zerror OF ircc > 900 THEN\n"
       "  PRINT 2\nEND IF\n",
       1},                                                                    // the chain is one reading
      {"IF xerror OF ircc < 900 THEN\n  PRINT yerror OF ircc\nEND IF\n", 2},  // the branch reads anew
      {"LET n = 0\nWHILE n < 3 AND xerror OF ircc + yerror OF ircc < 900\n  LET n = n + 1\nEND WHILE\n",
       3},  // each evaluation that reads: three that hold (the fourth is decided by `n < 3`)
      // An empty body too: round past the iteration limit (status 1), 101 tests, each read.
      {"LET n = 0\nWHILE n < 3 AND xerror OF ircc < 900\nEND WHILE\n", 101, 1},
      // A guarded motion of 3 increments: checked before the first and after each, the UNTIL
      // test and the SAFETY WHEN test around it on one reading per check.
      // (Not met at the end: a fault, handled.)
      {"TRY\n  SAFETY WHEN zerror OF ircc > 900\n    MOVE puma BY (0, 0, 3, 0, 0, 0) UNTIL zerror OF ircc > "
       "900 "
       "OR xerror OF ircc > 900\n  END SAFETY\nON GUARD\n  PRINT FAULT KIND\nEND TRY\n",
       4},
      // The set-points of one FEED-FORWARD are evaluated in one scope (one request more); its own
      // readings (the state filter's, until the estimate is within HOLE's 0.1 mm with 95 %
      // confidence: 42 on the default seed) are the cycle's.
      {"FEED-FORWARD ERROR BETWEEN xerror OF ircc AND 0, yerror OF ircc AND 0 TO hole\n", 42},
      {"FEED-FORWARD ERROR BETWEEN xerror OF ircc AND 0 * yerror OF ircc, yerror OF ircc AND 0 * xerror OF "
       "ircc TO hole\n",
       43},
  };
  check_request_counts(cases);
}

TEST_CASE("a SEARCH reads each sensor once per point, its UNTIL test on the point's reading",
          "[reading_scope][run]") {
  const RequestCase cases[] = {
      // Found at the first point (the state itself, where the compliance reads in range).
      {"SEARCH puma AROUND hole IN SPIRAL WITHIN 1 STEP 1 FOR xerror OF ircc\n", 1},
      {"SEARCH puma AROUND hole IN SPIRAL WITHIN 1 STEP 1 FOR xerror OF ircc UNTIL abs(yerror OF ircc) < "
       "900\n",
       1},
      {"SEARCH puma AROUND hole IN SPIRAL WITHIN 1 STEP 1 FOR xerror OF ircc, yerror OF ircc UNTIL xerror OF "
       "ircc + zerror OF ircc < 900\n",
       1},
      // Not found at any of the 9 points: one request at each, the UNTIL test asked at each.
      {"SIMULATE OFFSET OF hole AS (60, 0, 0, 0, 0, 0)\nTRY\n  SEARCH puma AROUND hole IN SPIRAL WITHIN 1 "
       "STEP 1 FOR "
       "xerror OF ircc\nON SEARCH\nEND TRY\n",
       9},
      {"TRY\n  SEARCH puma AROUND hole IN SPIRAL WITHIN 1 STEP 1 FOR xerror OF ircc UNTIL zerror OF ircc > "
       "900\nON SEARCH\n  PRINT FAULT KIND\nEND TRY\n",
       9},
  };
  check_request_counts(cases);
}

TEST_CASE("attributes of one statement are of one reading: the same attribute twice is the same number",
          "[reading_scope][run]") {
  // Measurement noise on: two readings would differ; one reading gives 0 exactly, every time.
  const Counted counted = count_requests(
      "SIMULATE MEASUREMENT NOISE OF ircc AS (1, 1, 1, 0, 0, 0)\nREPEAT 20 TIMES\n"
      "  PRINT \"difference \", xerror OF ircc - xerror OF ircc, \" \", yerror OF ircc - yerror OF ircc\n"
      "END REPEAT\n");
  CHECK(counted.status == 0);
  CHECK(counted.ircc_requests == 20);
  std::istringstream lines(counted.out);
  int differences = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("difference ", 0) != 0) continue;
    ++differences;
    CHECK(line == "difference 0 0");
  }
  CHECK(differences == 20);
}

}  // namespace slp
