// The simulator's side channel as one call (runtime/simulation_control.hpp): the typed calls and
// SimulatedCell::call give what the cell's own methods give, so that a slave handing the same
// call to its cell carries it out as the in-process cell does.
#include <catch2/catch.hpp>

#include "runtime/simulated_cell.hpp"
#include "tests/runtime/layup_cell.hpp"

using namespace slp;

TEST_CASE("a call through the one entry does what the cell's own method does", "[simulation]") {
  const InstalledTask task = test::layup_task();
  const StateTable states = test::layup_states();
  SimulatedCell direct(task, states, 3);
  SimulatedCell called(task, states, 3);
  SimulationControl& control = called;

  Vector6 variance;
  variance << 0.09, 0.01, 0.01, 0.04, 0.0, 0.0;
  direct.simulate_system_noise("START", variance, Vector6::Zero());
  control.simulate_system_noise("START", variance, Vector6::Zero());
  direct.working_at("puma", "START");
  direct.new_cycle("START");
  control.arrived("puma", "START");  // the same two, in one call
  CHECK(control.true_location("START") == direct.true_location("START"));
  CHECK(control.true_error("puma", "START") == direct.true_error("puma", "START"));
  direct.set_point("camera", "btow", 128);
  control.set_point("camera", "btow", 128);
  const SensorRequest camera{83, 10};
  CHECK(called.read(camera).values == direct.read(camera).values);
  control.wait(1.5);
  direct.wait(1.5);
  CHECK(control.time_s() == direct.time_s());
  const TrueNoise a = control.true_noise("START", "camera", "puma");
  const TrueNoise b = direct.true_noise("START", "camera", "puma");
  CHECK(a.system_variance == b.system_variance);
  CHECK(a.measurement == b.measurement);
  CHECK(a.actuator == b.actuator);
}

TEST_CASE("a call the cell cannot carry out is refused in words", "[simulation]") {
  const InstalledTask task = test::layup_task();
  const StateTable states = test::layup_states();
  SimulatedCell cell(task, states, 1);
  SimulationCall start;
  start.operation = SimulationOperation::start;
  CHECK_THROWS_WITH(cell.call(start), "simulated cell: operation 1 (start) is not one it carries out");
  SimulationCall unknown;
  unknown.operation = static_cast<SimulationOperation>(99);
  CHECK_THROWS_AS(cell.call(unknown), std::invalid_argument);
  CHECK_THROWS_AS(cell.call(SimulationCall::new_cycle("nowhere")), std::invalid_argument);
}

TEST_CASE("DEFINE STATE's command anchors the simulated truth: no call needed", "[simulation]") {
  const InstalledTask task = test::layup_task();
  const StateTable states = test::layup_states();
  SimulatedCell cell(task, states, 1);
  const ActuatorReply here = cell.command(ActuatorRequest::define_state(80, "HERE"));
  REQUIRE(here.code == device_success);
  CHECK(cell.true_location("HERE") == here.pose);
}

TEST_CASE("an operation's words name it in messages", "[simulation]") {
  CHECK(to_string(SimulationOperation::arrived) == "arrived");
  CHECK(to_string(SimulationOperation::simulate_offset) == "SIMULATE OFFSET");
  CHECK(to_string(static_cast<SimulationOperation>(0)) == "call");
}
