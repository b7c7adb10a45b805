#include "runtime/compound_sensor.hpp"

#include <cmath>
#include <stdexcept>

#include <catch2/catch.hpp>

#include "layup_cell.hpp"
#include "runtime/definition_error.hpp"
#include "runtime/engine.hpp"
#include "runtime/simulated_cell.hpp"

namespace slp {
namespace {

// The lay-up cell with `width OF edges = btow OF camera - wtob OF camera`, translating along x,
// `size width: error / 20` and a range: docs/definitions.md, "Compound sensors".
InstalledTask task_with_width(double factor_b = 1.0, double factor_w = -1.0) {
  InstalledTask task = test::layup_task();
  const Sensor& camera = *task.find_sensor("camera");
  CompoundFormula width{{{camera.slot(), 0, factor_b}, {camera.slot(), 1, factor_w}}, 0.0};
  Sensor edges =
      Sensor::compound("edges", SensorMounting::dynamic_sensor, {"width"},
                       {{Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero()}}, {width}, Vector6::Zero());
  edges.set_size_function("width", [](double e) { return e / 20; });
  edges.set_range("width", -254, 254);
  edges.set_noise(compound_noise(edges, task.sensors(),
                                 [&](std::size_t part) { return task.sensors().at(part).noise(); }));
  task.add_compound(std::move(edges));
  return task;
}

}  // namespace

TEST_CASE("a compound of two anti-correlated edges has the camera's own noise, not half of it",
          "[compound]") {
  const InstalledTask task = task_with_width();
  const Sensor& edges = *task.find_sensor("edges");
  // w = (1/0.1)(+x) − (1/0.1)(−x) = 20 px/mm in x: 400 · 0.1 = 40 px², plus 2/12 px² of the two
  // ranged edges' rounding; times (1/20)² mm²/px².
  CHECK(edges.noise()[0] == Approx((40.0 + 2.0 / 12.0) / 400.0));
  for (int i = 1; i < 6; ++i) CHECK(edges.noise()[i] == 0.0);
}

TEST_CASE("the sum of two edges cancels the camera's noise but for the rounding", "[compound]") {
  const InstalledTask task = task_with_width(1.0, 1.0);
  CHECK(task.find_sensor("edges")->noise()[0] == Approx((2.0 / 12.0) / 400.0));
}

TEST_CASE("a compound takes its first part's mounting and relationship blocks", "[compound]") {
  const InstalledTask task = task_with_width();
  const Sensor& edges = *task.find_sensor("edges");
  CHECK(edges.is_compound());
  CHECK_FALSE(task.find_sensor("camera")->is_compound());
  CHECK(edges.parts() == std::vector<std::size_t>{task.find_sensor("camera")->slot()});
  CHECK(task.can_servo("puma", "edges"));
  CHECK_FALSE(task.can_servo("table", "edges"));
  CHECK(task.X_actuator_sensor("puma", "edges")->isApprox(*task.X_actuator_sensor("puma", "camera")));
}

TEST_CASE("a compound mounted otherwise than its first part is refused", "[compound]") {
  InstalledTask task = test::layup_task();
  const std::size_t camera = task.find_sensor("camera")->slot();
  Sensor wrong = Sensor::compound("edges", SensorMounting::static_sensor, {"width"},
                                  {{Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero()}},
                                  {CompoundFormula{{{camera, 0, 1.0}}, 0.0}}, Vector6::Zero());
  CHECK_THROWS_WITH(task.add_compound(std::move(wrong)),
                    "compound sensor `edges` is mounted as its first part `camera` is (dynamic)");
}

TEST_CASE("a compound's formula without terms is refused", "[compound]") {
  CHECK_THROWS_AS(Sensor::compound("edges", SensorMounting::dynamic_sensor, {"width"},
                                   {{Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero()}},
                                   {CompoundFormula{{}, 3.0}}, Vector6::Zero()),
                  DefinitionError);
}

TEST_CASE("a compound's reading is its formula of its parts' readings, each part range-checked",
          "[compound]") {
  const InstalledTask task = task_with_width();
  const Sensor& edges = *task.find_sensor("edges");
  SensorReply camera;
  camera.count = 2;
  camera.values[0] = 134;
  camera.values[1] = 122;
  SensorReply out;
  combine_reading(
      edges, task.sensors(), [&](std::size_t) -> const SensorReply& { return camera; }, out);
  CHECK(out.count == 1);
  CHECK(out.values[0] == 12.0);
  camera.values[0] = 0;  // out of view
  CHECK_THROWS_WITH(
      combine_reading(
          edges, task.sensors(), [&](std::size_t) -> const SensorReply& { return camera; }, out),
      "sensor `camera` (address 83, activation 10): attribute `btow` read 0, outside its permitted range 1 "
      "to 255");
}

TEST_CASE("the engine reads a compound from one reading of its part", "[compound]") {
  const InstalledTask task = task_with_width();
  StateTable states = test::layup_states();
  SimulatedCell cell(task, states, 7);
  Engine engine(task, states, cell, &cell);
  engine.move_to(*task.find_actuator("puma"), *states.find("START"));
  SensorReply width;
  engine.read(*task.find_sensor("edges"), width);
  // Zero error reads the parts' nominal 128 each: the difference reads 0 and the noise of one
  // camera draw, twice over, in whole pixels of each edge (an even number).
  CHECK(width.count == 1);
  CHECK(std::fmod(width.values[0], 2.0) == 0.0);
}

TEST_CASE("the simulated cell centres a compound's set-point by moving its parts'", "[compound]") {
  const InstalledTask task = task_with_width();
  StateTable states = test::layup_states();
  SimulatedCell cell(task, states, 7);
  cell.call(SimulationCall::set_point("edges", "width", 10.0));
  const TrueNoise t = cell.call(SimulationCall::true_noise("START", "edges", "puma")).true_noise();
  CHECK(t.measurement[0] == Approx((40.0 + 2.0 / 12.0) / 400.0));
  cell.call(SimulationCall::simulate_measurement_noise("camera", Vector6{0.4, 0, 0, 0, 0, 0}));
  const TrueNoise now = cell.call(SimulationCall::true_noise("START", "edges", "puma")).true_noise();
  CHECK(now.measurement[0] == Approx((160.0 + 2.0 / 12.0) / 400.0));
  CHECK_THROWS_AS(cell.call(SimulationCall::simulate_failure("edges", true)), std::invalid_argument);
}

}  // namespace slp
