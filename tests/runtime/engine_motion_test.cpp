// The engine's motions on scripted devices: transfers in three phases with their speeds (model.md
// §4), several conditions (§6), feed-forward (§7), indexing (§12) and straight-line moves.

#include <catch2/catch.hpp>

#include <array>
#include <span>
#include <string>

#include "runtime/engine.hpp"
#include "tests/runtime/engine_test_support.hpp"

namespace slp {
namespace {

using test::FakeDevices;

struct MotionCell {
  InstalledTask task;
  StateTable states;
  FakeDevices devices;
  test::Recorder recorder;
  Engine engine;

  explicit MotionCell(EngineOptions options = {}, const test::LineCellOptions& cell = {})
      : task(test::line_task(cell)),
        states(test::line_states(cell)),
        engine(task, states, devices, nullptr, std::move(options)) {
    engine.set_observer(&recorder);
  }
  const Actuator& arm() const { return *task.find_actuator("arm"); }
  const Sensor& cam() const { return *task.find_sensor("cam"); }
  const Sensor& probe() const { return *task.find_sensor("probe"); }
  State& state(std::string_view name) { return *states.find(name); }

  FakeDevices::Attribute& see_edge_at(double x) {
    FakeDevices::Attribute edge;
    edge.target = Eigen::Vector3d(x, 0, 0);
    devices.attributes.push_back(edge);
    return devices.attributes.back();
  }
  // The probe's two attributes (mm, exact), satisfied at x = px and y = py.
  void see_probe_at(double px, double py) {
    FakeDevices::Attribute x;
    x.address = 11;
    x.set_point = 0;
    x.target = Eigen::Vector3d(px, 0, 0);
    x.units_per_mm = 1;
    x.quantised = false;
    FakeDevices::Attribute y = x;
    y.index = 1;
    y.target = Eigen::Vector3d(0, py, 0);
    y.direction = Eigen::Vector3d(0, 1, 0);
    devices.attributes.push_back(x);
    devices.attributes.push_back(y);
  }
};

struct Sent {
  ActuatorCommand command;
  double value;  // speed for 1, x of the pose for 3 and 10
  std::string state;
};

std::vector<Sent> sent(const FakeDevices& devices, std::size_t from = 0) {
  std::vector<Sent> list;
  for (std::size_t i = from; i < devices.commands.size(); ++i) {
    const ActuatorRequest& r = devices.commands[i];
    const double value = r.command == ActuatorCommand::set_speed ? r.value : r.pose.vector()[0];
    list.push_back({r.command, value, devices.command_states[i]});
  }
  return list;
}

void check_sent(const std::vector<Sent>& got, const std::vector<Sent>& expected) {
  REQUIRE(got.size() == expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    INFO("command " << i);
    CHECK(got[i].command == expected[i].command);
    CHECK(got[i].value == Approx(expected[i].value));
    CHECK(got[i].state == expected[i].state);
  }
}

// s(Q) with Q's departure (−5, 0, 10) and tolerance (0.1, 1, ...), never servoed (model.md §3):
// N = (1 − 1/1.1, ·, 1/2, ...), s = 100 |N ⊙ d| / |d|.
const double speed_Q = 100 * std::hypot(5 * (1 - 1 / 1.1), 10 * 0.5) / std::hypot(5.0, 10.0);

}  // namespace

TEST_CASE("a transfer leaves, moves grossly and approaches, sending speeds only when they change",
          "[engine][transfer]") {
  MotionCell cell;
  using C = ActuatorCommand;
  // The first move of a run starts at the gross phase: to P.INT at the preset speed, then the
  // approach at s(P) = 100 · 0.5 (z tolerance 1, departure along z).
  cell.engine.move_to(cell.arm(), cell.state("P"));
  check_sent(sent(cell.devices), {{C::set_speed, 100, ""},
                                  {C::move_to_state, 100, ""},
                                  {C::set_speed, 50, ""},
                                  {C::move_to_state_line, 100, "P"}});
  CHECK(cell.devices.commands[1].pose.vector()[2] == 70);  // P.INT = P + (0, 0, 20)
  // From P to Q: the leave runs at s(P) = 50, already in force, so no command 1 before it.
  std::size_t from = cell.devices.commands.size();
  cell.engine.move_to(cell.arm(), cell.state("Q"));
  check_sent(sent(cell.devices, from), {{C::move_to_state_line, 100, ""},
                                        {C::set_speed, 100, ""},
                                        {C::move_to_state, 295, ""},
                                        {C::set_speed, speed_Q, ""},
                                        {C::move_to_state_line, 300, "Q"}});
  // A state with no departure vector has no fine phases: PITCH is reached by the gross motion.
  from = cell.devices.commands.size();
  cell.engine.move_to(cell.arm(), cell.state("PITCH"));
  check_sent(sent(cell.devices, from),
             {{C::move_to_state_line, 295, ""}, {C::set_speed, 100, ""}, {C::move_to_state, 0, "PITCH"}});
  // SET SPEED is sent at once, and becomes the gross-motion speed.
  from = cell.devices.commands.size();
  cell.engine.set_speed(cell.arm(), 40);
  cell.engine.move_to(cell.arm(), cell.state("P"));
  check_sent(sent(cell.devices, from), {{C::set_speed, 40, ""},
                                        {C::move_to_state, 100, ""},
                                        {C::set_speed, 50, ""},
                                        {C::move_to_state_line, 100, "P"}});
}

TEST_CASE("a move after MOVE BY has no leave phase", "[engine][transfer]") {
  MotionCell cell;
  cell.engine.move_to(cell.arm(), cell.state("P"));
  cell.engine.move_by(cell.arm(), Correction(Vector6{0, 0, 5, 0, 0, 0}));
  CHECK(cell.engine.pose(cell.arm())->vector()[2] == 55);
  const std::size_t from = cell.devices.commands.size();
  cell.engine.move_to(cell.arm(), cell.state("Q"));
  CHECK(sent(cell.devices, from).front().command == ActuatorCommand::set_speed);
  CHECK(sent(cell.devices, from)[1].command == ActuatorCommand::move_to_state);
}

TEST_CASE("the approach slows down as the state's confidence falls", "[engine][transfer]") {
  test::LineCellOptions noisy_z;
  noisy_z.system_noise = Vector6{1, 1, 1, 0, 0, 0};
  // The published equations: P of a component no sensor sees grows by u every cycle. The state
  // filter (the default) keeps it bounded (estimation.md point 4): the next test.
  EngineOptions options;
  options.estimator = Estimator::published;
  MotionCell cell(options, noisy_z);
  cell.see_edge_at(100.5);
  const ServoCondition edge{&cell.cam(), 0, 128};
  cell.engine.move_to(cell.arm(), cell.state("P"), std::span(&edge, 1));
  const ServoRecord& first = cell.recorder.records.back();
  CHECK(first.speed_in == 50);
  // P_z of the (P, cam) pair grows (the camera cannot see z): T_z = 1 / (1 + P_z).
  CHECK(first.speed_out == Approx(50 / (1 + first.covariance[2])));
  CHECK(first.speed_out < 50);
  cell.engine.move_to(cell.arm(), cell.state("Q"));
  CHECK(cell.devices.commands[cell.devices.commands.size() - 6].value == Approx(first.speed_out));
}

TEST_CASE("with the state filter the approach keeps its speed when no sensor sees a component",
          "[engine][transfer]") {
  test::LineCellOptions noisy_z;
  noisy_z.system_noise = Vector6{1, 1, 1, 0, 0, 0};
  MotionCell cell({}, noisy_z);
  cell.see_edge_at(100.5);
  const ServoCondition edge{&cell.cam(), 0, 128};
  for (int n = 0; n < 3; ++n) cell.engine.move_to(cell.arm(), cell.state("P"), std::span(&edge, 1));
  const ServoRecord& last = cell.recorder.records.back();
  CHECK(last.covariance[2] == 0.0);  // the pair claims nothing about z
  CHECK(last.speed_out == 50);
}

TEST_CASE("orthogonal conditions are met together in one motion per iteration", "[engine][conditions]") {
  EngineOptions options;
  options.weighting = Weighting::unity;
  MotionCell cell(options);
  cell.see_probe_at(100.4, 1.5);  // P's tolerance in y is 1
  cell.see_edge_at(100.4);
  const ServoCondition conditions[] = {{&cell.cam(), 0, 128}, {&cell.probe(), 1, 0}};
  cell.engine.move_to(cell.arm(), cell.state("P"), conditions);
  REQUIRE(cell.devices.count(ActuatorCommand::move_by) == 1);
  const Correction& move = cell.devices.commands.back().correction;
  CHECK(move.translation.x() == Approx(0.4));
  CHECK(move.translation.y() == Approx(1.5));
  // One cycle of each pair, each with the part of the move it measures.
  REQUIRE(cell.recorder.records.size() == 2);
  CHECK(cell.recorder.records[0].sensor == &cell.cam());
  CHECK(cell.recorder.records[1].sensor == &cell.probe());
  // r̂ after one cycle: M̂ / Y' with Y' = λ + 1 (model.md §9.4), in the component the probe measured.
  const Vector6 r_probe = cell.engine.find_pair(cell.state("P"), cell.probe())->filter.mean_system_error();
  CHECK(r_probe[1] == Approx(1.5 / (forgetting_factor + 1)));
  CHECK(r_probe[0] == 0);
}

TEST_CASE("non-orthogonal conditions that overlap within tolerance end at the midpoint",
          "[engine][conditions]") {
  for (const Weighting weighting : {Weighting::unity, Weighting::adaptive}) {
    EngineOptions options;
    options.weighting = weighting;
    MotionCell cell(options);
    cell.see_edge_at(100.5).quantised = false;
    cell.see_probe_at(100.65, 0);
    // Both see x: the camera wants 100.5, the probe 100.65; P's tolerance in x is 0.1.
    const ServoCondition conditions[] = {{&cell.cam(), 0, 128}, {&cell.probe(), 0, 0}};
    cell.engine.move_to(cell.arm(), cell.state("P"), conditions);
    const double x = cell.engine.pose(cell.arm())->vector()[0];
    if (weighting == Weighting::unity) {
      CHECK(x == Approx(100.575).epsilon(1e-12));
      CHECK(cell.devices.count(ActuatorCommand::move_by) == 1);
    } else {
      // K < 1: the steps shrink towards the midpoint until the next is within tolerance.
      CHECK(x == Approx(100.575).margin(0.1));
    }
  }
}

TEST_CASE("non-orthogonal conditions whose tolerance boxes do not meet are a runtime error",
          "[engine][conditions]") {
  EngineOptions options;
  options.weighting = Weighting::unity;
  MotionCell cell(options);
  cell.see_edge_at(100.5);
  cell.see_probe_at(100.8, 0);
  const ServoCondition conditions[] = {{&cell.cam(), 0, 128}, {&cell.probe(), 0, 0}};
  try {
    cell.engine.move_to(cell.arm(), cell.state("P"), conditions);
    FAIL("no error");
  } catch (const ServoError& error) {
    CHECK(error.kind() == ServoError::Kind::conflicting_conditions);
    CHECK(std::string(error.what()) ==
          "the conditions 128 IN edge OF cam and 0 IN px OF probe cannot be met together within tolerance at "
          "state "
          "`P`: in x they ask for places 0.3 apart, more than twice the tolerance 0.1");
  }
  CHECK(cell.devices.count(ActuatorCommand::move_by) == 0);
  const auto last = cell.devices.last_commands(2);
  CHECK(last ==
        std::vector<ActuatorCommand>{ActuatorCommand::emergency_stop, ActuatorCommand::emergency_stop});
}

TEST_CASE("a servo before any state belongs to the (actuator, sensor) pair", "[engine]") {
  MotionCell cell;
  cell.see_edge_at(3);
  const ServoCondition edge{&cell.cam(), 0, 128};
  cell.engine.servo(cell.arm(), std::span(&edge, 1));
  CHECK(cell.devices.commands.front().command == ActuatorCommand::report_pose);  // where is it?
  const ServoPair* pair = cell.engine.find_pair(cell.arm(), cell.cam());
  REQUIRE(pair != nullptr);
  CHECK(pair->state == nullptr);
  CHECK(cell.engine.find_pair(cell.state("P"), cell.cam()) == nullptr);
  // Its system noise started at the actuator's noise u = 0.1²/3 + 0.2²/12 (model.md §5), so the
  // first gain is 2u / (2u + v) with v = the camera's 0.1 plus u plus the rounding to its whole
  // pixels (0.1² / 12, the state filter's): the pair barely trusts the camera yet. The readings
  // contradict that prior (3 mm against its 0.12 mm), so the servo goes by the readings, moves to
  // the edge and stops when it is there with the confidence asked (docs/model.md, "Stopping by
  // confidence").
  const double u = 0.01 / 3 + 0.04 / 12;
  CHECK(cell.recorder.records.back().state == nullptr);
  CHECK(cell.recorder.records.back().gain[0] == Approx(2 * u / (2 * u + 0.1 + u + 0.01 / 12)));
  const double x = cell.engine.pose(cell.arm())->vector()[0];
  CHECK(x == Approx(3).margin(0.1));
  CHECK(!cell.recorder.records.back().confidence);  // no state: no tolerance to be confident of
}

TEST_CASE("a servo without a target state belongs to the state last reached", "[engine]") {
  MotionCell cell;
  cell.see_edge_at(100.5);
  const ServoCondition edge{&cell.cam(), 0, 128};
  // One finding of 0.5 mm is within P's part scatter (u = 1 mm²): the taught value stands until
  // the findings show an offset (docs/model.md, "The state filter"); four exact ones do.
  for (int n = 0; n < 4; ++n) {
    cell.engine.move_to(cell.arm(), cell.state("P"));
    cell.engine.servo(cell.arm(), std::span(&edge, 1));
  }
  REQUIRE(cell.engine.find_pair(cell.state("P"), cell.cam()) != nullptr);
  CHECK(cell.engine.last_state(cell.arm()) == &cell.state("P"));
  // Long-term feedback moved P's estimate to where the servo found it.
  CHECK(cell.state("P").estimate().vector()[0] == Approx(100.5).margin(0.11));
}

TEST_CASE("feed-forward with the state filter: two readings, the state to the posterior, no move",
          "[engine][feed-forward]") {
  MotionCell cell;
  cell.see_edge_at(300.5);
  cell.engine.move_to(cell.arm(), cell.state("Q"));
  const std::size_t commands = cell.devices.commands.size();
  const int reads = cell.devices.reads;
  cell.engine.feed_forward(cell.cam(), 0, 128, cell.state("Q"));
  CHECK(cell.devices.commands.size() == commands);  // nothing moved
  // Readings in place until the estimate is within Q's tolerance with 95 % confidence (at least two).
  const ServoRecord& record = cell.recorder.records.back();
  CHECK(cell.devices.reads - reads == record.readings);
  CHECK(record.readings >= 2);
  CHECK(*record.confidence >= 0.95);
  // This part: the posterior between the taught value (with Q's part scatter) and the two readings.
  const double first = cell.state("Q").estimate().vector()[0];
  CHECK(first > 300.4);
  CHECK(first < 300.5);
  // More parts in the same place: the offset is found (the taught value gives way) and kept.
  for (int n = 0; n < 4; ++n) {
    cell.engine.move_to(cell.arm(), cell.state("Q"));
    cell.engine.feed_forward(cell.cam(), 0, 128, cell.state("Q"));
  }
  // (To within half a pixel, 0.05 mm: the camera reads whole pixels of 0.1 mm.)
  CHECK(cell.state("Q").estimate().vector()[0] == Approx(300.5).margin(0.05));
  // A part 0.3 mm further: the posterior of this cycle (between the level, 300.5, and the reading).
  cell.see_edge_at(300.8);
  cell.engine.move_to(cell.arm(), cell.state("Q"));
  cell.engine.feed_forward(cell.cam(), 0, 128, cell.state("Q"));
  const double x = cell.state("Q").estimate().vector()[0];
  CHECK(x > 300.5);
  CHECK(x <= 300.8 + 0.05);
  const ServoPair* pair = cell.engine.find_pair(cell.state("Q"), cell.cam());
  REQUIRE(pair != nullptr);
  CHECK(pair->statistics.cycles == 6);
}

TEST_CASE("feed-forward as published corrects the state's estimate by K c without moving",
          "[engine][feed-forward]") {
  EngineOptions options;
  options.estimator = Estimator::published;
  MotionCell cell(options);
  cell.see_edge_at(300.5);
  cell.engine.move_to(cell.arm(), cell.state("Q"));
  const std::size_t commands = cell.devices.commands.size();
  cell.engine.feed_forward(cell.cam(), 0, 128, cell.state("Q"));
  CHECK(cell.devices.commands.size() == commands);  // nothing moved
  // K of a new (Q, cam) pair: P⁻ = 2u = 2, v = 0.1 + the arm's 0.1²/3 + 0.2²/12 (model.md §8).
  const double v = 0.1 + 0.01 / 3 + 0.04 / 12;
  CHECK(cell.state("Q").estimate().vector()[0] == Approx(300 + 2 / (2 + v) * 0.5));
  CHECK(cell.state("Q").taught().vector()[0] == 300);
  const ServoPair* pair = cell.engine.find_pair(cell.state("Q"), cell.cam());
  REQUIRE(pair != nullptr);
  CHECK(pair->statistics.cycles == 1);
  // §7.5: a feed-forward leaves the noises and r̂ as they were (one move is no sample of them).
  CHECK(pair->filter.mean_system_error()[0] == 0.0);
  CHECK(pair->filter.measurement_noise()[0] == Approx(v));
  CHECK(pair->filter.system_noise()[0] == Approx(1.0));
}

TEST_CASE("an indexed move goes to the working copy and steps it on after the move", "[engine][indexing]") {
  MotionCell cell;
  State& P = cell.state("P");
  const State& pitch = cell.state("PITCH");  // (0, 25, 0)
  std::vector<double> y;
  for (int n = 0; n < 3; ++n) {
    cell.engine.move_to(cell.arm(), P, {}, &pitch);
    y.push_back(cell.engine.pose(cell.arm())->vector()[1]);
  }
  CHECK(y == std::vector<double>{0, 25, 50});
  CHECK(P.estimate().vector()[1] == 0);  // the estimate and the taught value are kept
  CHECK(P.taught().vector()[1] == 0);
  cell.engine.end_indexing(P);
  cell.engine.move_to(cell.arm(), P, {}, &pitch);
  CHECK(cell.engine.pose(cell.arm())->vector()[1] == 0);
}

TEST_CASE("feedback at an indexed state acts on the working copy", "[engine][indexing]") {
  MotionCell cell;
  // An offset of 4 mm against P's part scatter u = 1 mm²: taken up within three findings (while
  // the definitions' noises count as a cycle of evidence, two findings of 4 mm may still be the
  // part's scatter: docs/model.md, "The tests' statistic is Student's t").
  cell.see_edge_at(104);
  State& P = cell.state("P");
  const ServoCondition edge{&cell.cam(), 0, 128};
  for (int n = 0; n < 3; ++n) cell.engine.move_to(cell.arm(), P, std::span(&edge, 1), &cell.state("PITCH"));
  // The offset the indexed places share is learned into the estimate the next round starts from
  // (docs/model.md, "Indexed places learn"); the taught value stays.
  CHECK(P.estimate().vector()[0] == Approx(104.0).margin(0.05));
  CHECK(P.estimate().vector()[1] == 0);
  CHECK(P.taught().vector()[0] == 100);
  CHECK(P.current().vector()[0] == Approx(104.0).margin(0.05));  // the mean of three rounded findings
  CHECK(P.current().vector()[1] == 75);                          // and stepped on each time
}

TEST_CASE("a straight move runs in equal segments, servoing at every node", "[engine][straight]") {
  EngineOptions options;
  options.weighting = Weighting::unity;
  MotionCell cell(options);
  State& Q = cell.state("Q");
  cell.engine.teach(Q, Pose(100, 100, 50, 0, 0, 0));
  cell.engine.move_to(cell.arm(), cell.state("P"));
  std::size_t from = cell.devices.commands.size();
  cell.engine.move_straight(cell.arm(), Q, 4);
  std::vector<double> ys;
  for (std::size_t i = from; i < cell.devices.commands.size(); ++i) {
    if (cell.devices.commands[i].command == ActuatorCommand::move_to_state_line) {
      ys.push_back(cell.devices.commands[i].pose.vector()[1]);
    }
  }
  CHECK(ys == std::vector<double>{25, 50, 75, 100});
  CHECK(cell.devices.command_states.back() == "Q");
  CHECK(cell.devices.command_states[cell.devices.command_states.size() - 2].empty());

  // Along the same line with the edge 0.5 mm off in x: the first node's servo finds it, and the
  // later nodes carry the correction on.
  cell.see_edge_at(100.5);
  cell.engine.move_to(cell.arm(), cell.state("P"));
  from = cell.devices.commands.size();
  const ServoCondition edge{&cell.cam(), 0, 128};
  cell.engine.move_straight(cell.arm(), Q, 4, std::span(&edge, 1));
  std::vector<double> xs;
  int moves = 0;
  for (std::size_t i = from; i < cell.devices.commands.size(); ++i) {
    if (cell.devices.commands[i].command == ActuatorCommand::move_to_state_line) {
      xs.push_back(cell.devices.commands[i].pose.vector()[0]);
    }
    moves += cell.devices.commands[i].command == ActuatorCommand::move_by ? 1 : 0;
  }
  CHECK(xs == std::vector<double>{100, 100.5, 100.5, 100.5});
  CHECK(moves == 1);
  CHECK(cell.recorder.records.size() == 4);  // a servo cycle at every node
  CHECK(cell.engine.last_state(cell.arm()) == &Q);
}

TEST_CASE("DEFINE records the actuator's pose, and SHIFT and INDEX move the estimate", "[engine]") {
  MotionCell cell;
  State& Q = cell.state("Q");
  cell.engine.move_to(cell.arm(), cell.state("P"));
  cell.engine.define_state(Q, cell.arm());
  CHECK(cell.devices.commands.back().command == ActuatorCommand::define_state);
  CHECK(Q.taught() == Pose(100, 0, 50, 0, 0, 0));
  cell.engine.shift(Q, Correction(Vector6{1, 2, 3, 0, 0, 0}));
  CHECK(Q.estimate() == Pose(101, 2, 53, 0, 0, 0));
  cell.engine.index(Q, cell.state("PITCH"));
  CHECK(Q.estimate() == Pose(101, 27, 53, 0, 0, 0));
}

TEST_CASE("a straight line's node errors are against the node, not the line's end", "[engine][straight]") {
  // From P (y 0) to Q taught at y 200 in 4 steps, servoing on the edge (x) at every node on the
  // simulated cell: each node's error in y is its own, a few tenths of a millimetre, where against
  // Q the first node would be 150 mm off. (The line runs across the edge: the simulated camera
  // reads against the line's end, which in x is where every node is.)
  test::SimulatedRun run;
  run.engine.teach(run.Q(), Pose(100, 200, 50, 0, 0, 0));
  run.engine.begin_program_cycle(1);
  run.engine.move_to(run.arm(), run.P());
  const ServoCondition edge = run.edge();
  run.engine.move_straight(run.arm(), run.Q(), 4, std::span(&edge, 1));
  run.engine.end_program_cycle();
  REQUIRE(run.recorder.records.size() == 4);
  for (const ServoRecord& record : run.recorder.records) {
    REQUIRE(record.error);
    INFO("node error " << record.error->transpose());
    CHECK(std::abs((*record.error)[1]) < 5.0);
  }
}

}  // namespace slp

namespace slp {
namespace {

// The probe's two attributes in one feed-forward at Q (300, 0, 50), the part at (300.5, 0.3).
// Q with a part scatter in y too, so that the probe's py has a gain there.
test::LineCellOptions scatter_in_x_and_y() {
  test::LineCellOptions options;
  options.system_noise = Vector6{1, 1, 0, 0, 0, 0};
  return options;
}

std::array<ServoCondition, 2> probe_components(const MotionCell& cell) {
  return {ServoCondition{&cell.probe(), 0, 0}, ServoCondition{&cell.probe(), 1, 0}};
}

}  // namespace

TEST_CASE("a feed-forward of several attributes is one reading and one cycle correcting every component",
          "[engine][feed-forward]") {
  MotionCell cell({}, scatter_in_x_and_y());
  cell.see_probe_at(300.5, 0.3);
  cell.engine.move_to(cell.arm(), cell.state("Q"));
  const std::size_t commands = cell.devices.commands.size();
  const int reads = cell.devices.reads;
  const std::array<ServoCondition, 2> components = probe_components(cell);
  cell.engine.feed_forward(components, cell.state("Q"));
  CHECK(cell.devices.commands.size() == commands);  // nothing moved
  // As for one attribute: readings until both are within tolerance with the confidence asked.
  CHECK(cell.devices.reads - reads == cell.recorder.records.back().readings);
  CHECK(*cell.recorder.records.back().confidence >= 0.95);
  const Vector6 joint = cell.state("Q").estimate().vector();
  CHECK(joint[0] > 300.0);
  CHECK(joint[0] < 300.5);
  CHECK(joint[1] > 0.0);
  CHECK(joint[1] < 0.3);
  const ServoPair* pair = cell.engine.find_pair(cell.state("Q"), cell.probe());
  REQUIRE(pair != nullptr);
  CHECK(pair->statistics.cycles == 1);
  CHECK(pair->filter.measurement_matrix()[0] == 1.0);  // the report shows x and y
  CHECK(pair->filter.measurement_matrix()[1] == 1.0);
  REQUIRE(cell.recorder.records.size() == 1);
  CHECK(cell.recorder.records.back().iterations == 1);  // one correction of the state

  // Each channel finds what it alone would have: the same x as a feed-forward of px alone.
  MotionCell alone({}, scatter_in_x_and_y());
  alone.see_probe_at(300.5, 0.3);
  alone.engine.move_to(alone.arm(), alone.state("Q"));
  alone.engine.feed_forward(alone.probe(), 0, 0, alone.state("Q"));
  CHECK(alone.state("Q").estimate().vector()[0] == Approx(joint[0]));
  CHECK(alone.state("Q").estimate().vector()[1] == 0.0);
}

TEST_CASE("two feed-forwards of one pair are two cycles, the second of its attribute alone",
          "[engine][feed-forward]") {
  MotionCell cell({}, scatter_in_x_and_y());
  cell.see_probe_at(300.5, 0.3);
  cell.engine.move_to(cell.arm(), cell.state("Q"));
  const int reads = cell.devices.reads;
  cell.engine.feed_forward(cell.probe(), 0, 0, cell.state("Q"));
  cell.engine.feed_forward(cell.probe(), 1, 0, cell.state("Q"));
  CHECK(cell.devices.reads - reads == cell.recorder.records[0].readings + cell.recorder.records[1].readings);
  CHECK(cell.recorder.records[1].readings >= 2);
  const ServoPair* pair = cell.engine.find_pair(cell.state("Q"), cell.probe());
  REQUIRE(pair != nullptr);
  CHECK(pair->statistics.cycles == 2);
  CHECK(pair->filter.measurement_matrix()[0] == 0.0);  // only the last cycle's component
  CHECK(pair->filter.measurement_matrix()[1] == 1.0);
}

TEST_CASE("a feed-forward of several attributes as published: one reading, X += K (c1 + c2)",
          "[engine][feed-forward]") {
  EngineOptions options;
  options.estimator = Estimator::published;
  MotionCell cell(options, scatter_in_x_and_y());
  cell.see_probe_at(300.5, 0.3);
  cell.engine.move_to(cell.arm(), cell.state("Q"));
  const int reads = cell.devices.reads;
  const std::array<ServoCondition, 2> components = probe_components(cell);
  cell.engine.feed_forward(components, cell.state("Q"));
  CHECK(cell.devices.reads == reads + 1);
  const ServoPair* pair = cell.engine.find_pair(cell.state("Q"), cell.probe());
  REQUIRE(pair != nullptr);
  CHECK(pair->statistics.cycles == 1);
  const Vector6 K = pair->filter.gain();
  CHECK(K[0] > 0.0);
  CHECK(K[1] > 0.0);
  CHECK(cell.state("Q").estimate().vector()[0] == Approx(300 + K[0] * 0.5));
  CHECK(cell.state("Q").estimate().vector()[1] == Approx(K[1] * 0.3));
}

TEST_CASE("a feed-forward refuses two sensors, an attribute twice and dependent attributes before reading",
          "[engine][feed-forward]") {
  // A third sensor whose two attributes both see x (`b` along x and y): not independent.
  InstalledTask task = test::line_task();
  Sensor slant("slant", SensorMounting::dynamic_sensor, 12, 1, 2, {"a", "b"},
               {{Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero()},
                {Eigen::Vector3d(1, 1, 0).normalized(), Eigen::Vector3d::Zero()}},
               Vector6{0.1, 0.1, 0, 0, 0, 0});
  task.add_sensor(std::move(slant));
  task.add_relationship("arm", "slant", Eigen::Matrix4d::Identity());
  StateTable states = test::line_states();
  FakeDevices devices;
  Engine engine(task, states, devices, nullptr);
  const Sensor& probe = *task.find_sensor("probe");
  const Sensor& cam = *task.find_sensor("cam");
  const Sensor& dependent = *task.find_sensor("slant");
  State& Q = *states.find("Q");
  engine.move_to(*task.find_actuator("arm"), Q);
  const int reads = devices.reads;
  const auto refused = [&](std::span<const ServoCondition> components, ServoError::Kind kind,
                           const std::string& message) {
    try {
      engine.feed_forward(components, Q);
      FAIL("no error");
    } catch (const ServoError& error) {
      CHECK(error.kind() == kind);
      CHECK(std::string(error.what()) == message);
    }
  };
  const ServoCondition two_sensors[] = {{&probe, 0, 0}, {&cam, 0, 128}};
  refused(two_sensors, ServoError::Kind::invalid_request,
          "a feed-forward reads one sensor, not `probe` and `cam`");
  const ServoCondition twice[] = {{&probe, 1, 0}, {&probe, 1, 2}};
  refused(twice, ServoError::Kind::invalid_request,
          "attribute `py` of sensor `probe` is twice in one feed-forward");
  const ServoCondition along_one_line[] = {{&dependent, 0, 0}, {&dependent, 1, 0}};
  refused(along_one_line, ServoError::Kind::conflicting_conditions,
          "feed-forward to state `Q`: the attributes `a` and `b` of sensor `slant` correct the state along "
          "directions that are not independent, so one cycle cannot tell their errors apart; feed them "
          "forward in two statements");
  refused({}, ServoError::Kind::invalid_request, "a feed-forward names no attribute");
  CHECK(devices.reads == reads);  // nothing was read
  CHECK(engine.find_pair(Q, dependent) == nullptr);
  CHECK(Q.estimate().vector()[0] == 300.0);
}

}  // namespace slp
