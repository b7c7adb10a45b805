#include "runtime/simulated_cell.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <catch2/catch.hpp>

#include "layup_cell.hpp"
#include "runtime/world_correction.hpp"

namespace slp {
namespace {

constexpr int puma_address = 80;
const SensorRequest camera_request{83, 10};
const SensorRequest force_request{83, 20};

double max_abs(const Vector6& v) { return v.cwiseAbs().maxCoeff(); }

Eigen::Isometry3d rotation_about_x(double degrees) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(degrees * radians_per_degree, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return X;
}

// A cell whose truth is exactly the taught values and whose devices are noise-free.
void make_noiseless(SimulatedCell& cell, const InstalledTask& task, const StateTable& states) {
  for (const Sensor& sensor : task.sensors()) cell.simulate_measurement_noise(sensor.name(), Vector6::Zero());
  for (const Actuator& actuator : task.actuators())
    cell.simulate_actuator_noise(actuator.name(), Vector6::Zero());
  for (const State& state : states)
    cell.simulate_system_noise(state.name(), Vector6::Zero(), Vector6::Zero());
}

void move_to(SimulatedCell& cell, std::string_view state, const Pose& X) {
  REQUIRE(cell.command(ActuatorRequest::move_to(puma_address, state, X)).code == device_success);
}

// One condition of a servo: attribute `attribute` of `sensor` should read `desired`.
struct Condition {
  const Sensor* sensor;
  std::size_t attribute;
  double desired;
};

// model.md §5 and §6 with K = 1, for pairwise orthogonal conditions: read every condition's sensor,
// turn each error into a world correction (model.md §2, runtime/world_correction.hpp), move by
// their sum; stop when every condition reads its set-point (within `met`) or when the move is
// below the actuator's resolution in every component. Returns the number of moves.
int servo(SimulatedCell& cell, const InstalledTask& task, const std::vector<Condition>& conditions,
          double met = 1e-9, int limit = 50) {
  const Actuator& puma = *task.find_actuator("puma");
  const Vector6 resolution = puma.resolution().six();
  for (const Condition& c : conditions) {
    cell.set_point(c.sensor->name(), c.sensor->attribute(c.attribute).name, c.desired);
  }
  for (int moves = 0; moves <= limit; ++moves) {
    const ActuatorReply where = cell.command(ActuatorRequest::report_pose(puma_address));
    REQUIRE(where.code == device_success);
    const Eigen::Isometry3d X_world_actuator = where.pose.transform();
    Vector6 move = Vector6::Zero();
    bool all_met = true;
    for (const Condition& c : conditions) {
      const SensorReply reply = cell.read(SensorRequest{c.sensor->address(), c.sensor->activation()});
      check_sensor_reply(reply, {c.sensor->name(), c.sensor->address(), c.sensor->activation()},
                         c.sensor->attributes().size());
      const double reading = reply.values[c.attribute];
      all_met = all_met && std::abs(c.desired - reading) <= met;
      const auto X_world_sensor = task.sensor_to_world("puma", c.sensor->name(), X_world_actuator);
      REQUIRE(X_world_sensor);
      move += attribute_world_correction(*c.sensor, c.attribute, c.desired, reading, *X_world_sensor,
                                         X_world_actuator.translation())
                  .vector();
    }
    if (all_met) return moves;
    if (((move.cwiseAbs() - resolution).array() < 0.0).all()) return moves;
    REQUIRE(cell.command(ActuatorRequest::move_by(puma_address, Correction(move))).code == device_success);
  }
  FAIL("the servo did not converge");
  return -1;
}

// The lay-up cell's geometry (its puma→camera and puma→force transforms) with sensors that read
// exact values (no size function, no range) and an exact puma, so that convergence is exact.
InstalledTask exact_layup_task() {
  InstalledTask task;
  task.add_sensor(Sensor("camera", SensorMounting::dynamic_sensor, 83, 10, 2, {"btow", "wtob"},
                         {{Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero()},
                          {Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d::Zero()}},
                         Vector6{0.1, 0, 0, 0, 0, 0}));
  task.add_sensor(Sensor("force", SensorMounting::dynamic_sensor, 83, 20, 1, {"angle"},
                         {{Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0)}}, Vector6{0, 0, 0, 1.0, 0, 0}));
  task.add_actuator(Actuator("puma", 80, {0, 0}, {0.1, 0.005}));
  task.add_relationship("puma", "camera", test::puma_camera_matrix());
  task.add_relationship("puma", "force", test::puma_force_matrix());
  return task;
}

// A static overhead camera 1 m above the table, looking down (its x along world x, its y along
// world −y, its z along world −z), seeing a part's centroid and its turn about the camera's axis.
InstalledTask overhead_camera_task(double resolution_mm, double resolution_deg) {
  InstalledTask task;
  task.add_sensor(Sensor("overhead", SensorMounting::static_sensor, 100, 20, 3, {"xcofg", "ycofg", "turn"},
                         {{Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero()},
                          {Eigen::Vector3d(0, 1, 0), Eigen::Vector3d::Zero()},
                          {Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 1)}},
                         Vector6{0.1, 0.1, 0, 0, 0, 0.5}));
  task.find_sensor("overhead");
  task.add_actuator(Actuator("puma", 80, {resolution_mm, resolution_deg}, {0.1, 0.005}));
  Eigen::Matrix4d M;
  M << 1, 0, 0, 500,   //
      0, -1, 0, 0,     //
      0, 0, -1, 1000,  //
      0, 0, 0, 1;
  task.add_relationship("world", "overhead", M);
  return task;
}

// The noise-free lay-up cell working at START, the camera's `btow` set to 128 (the truth
// still at the taught START until a test offsets it).
struct CameraAtStart {
  InstalledTask task = test::layup_task();
  StateTable states = test::layup_states();
  SimulatedCell cell{task, states};
  CameraAtStart() {
    make_noiseless(cell, task, states);
    cell.working_at("puma", "START");
    cell.set_point("camera", "btow", 128);
  }
};

}  // namespace

// ---------------------------------------------------------------------------------------------
// Readings

TEST_CASE("zero error reads as the set-point", "[simulated_cell]") {
  const InstalledTask task = test::layup_task();
  const StateTable states = test::layup_states();
  SimulatedCell cell(task, states);
  make_noiseless(cell, task, states);
  move_to(cell, "START", Pose(450, 0, 150, 0, 0, 0));
  cell.working_at("puma", "START");
  cell.set_point("camera", "btow", 128);
  cell.set_point("camera", "WTOB", 100);
  cell.set_point("force", "angle", 30);
  const SensorReply camera = cell.read(camera_request);
  CHECK(camera.terminator == device_success);
  REQUIRE(camera.count == 2);
  CHECK(camera.values[0] == 128.0);
  CHECK(camera.values[1] == 100.0);
  const SensorReply force = cell.read(force_request);
  REQUIRE(force.count == 1);
  CHECK(force.values[0] == 30.0);
}

TEST_CASE("a ranged attribute without a set-point reads the middle of its range at the true location",
          "[simulated_cell]") {
  // `MOVE puma TO start` then `PRINT angle OF force`: no condition has used the force sensor, and
  // a reading centred on 0 fell outside its range 0 to 60 on the first negative noise draw.
  const InstalledTask task = test::layup_task();
  const StateTable states = test::layup_states();
  {
    SimulatedCell cell(task, states);
    make_noiseless(cell, task, states);
    move_to(cell, "START", Pose(450, 0, 150, 0, 0, 0));
    cell.working_at("puma", "START");
    const SensorReply camera = cell.read(camera_request);
    REQUIRE(camera.count == 2);
    CHECK(camera.values[0] == 128.0);  // range 1 to 255
    CHECK(camera.values[1] == 128.0);
    CHECK(cell.read(force_request).values[0] == 30.0);  // range 0 to 60
    // Off the true location the reading moves from the nominal one as from a set-point.
    cell.simulate_offset("START", Vector6{1, 0, 0, 0, 0, 0});
    CHECK(cell.read(camera_request).values[0] == 118.0);
    // Once a condition has used the attribute, its set-point is the centre.
    cell.simulate_offset("START", Vector6::Zero());
    cell.set_point("force", "angle", 20);
    CHECK(cell.read(force_request).values[0] == 20.0);
    CHECK(cell.read(camera_request).values[0] == 128.0);
  }
  // With the defined noises (force 1 deg², so 2 counts; the state's scatter, the puma's
  // repeatability) every seed reads within range, around 30.
  double sum = 0;
  int n = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    SimulatedCell cell(task, states, seed);
    cell.new_cycle("START");
    move_to(cell, "START", Pose(450, 0, 150, 0, 0, 0));
    cell.working_at("puma", "START");
    for (int i = 0; i < 10; ++i) {
      const double angle = cell.read(force_request).values[0];
      INFO("seed " << seed << " reading " << i);
      CHECK(angle >= 0.0);
      CHECK(angle <= 60.0);
      sum += angle, ++n;
    }
  }
  CHECK(std::abs(sum / n - 30.0) < 2.0);
}

TEST_CASE("an attribute without a range or a set-point is centred on 0, without a state on zero error",
          "[simulated_cell]") {
  const InstalledTask task = exact_layup_task();
  const StateTable states = test::layup_states();
  SimulatedCell cell(task, states);
  make_noiseless(cell, task, states);
  move_to(cell, "", Pose(0, 0, 0, 0, 0, 0));  // far from every state
  const SensorReply reply = cell.read(camera_request);
  CHECK(reply.values[0] == 0.0);
  cell.working_at("puma", "START");
  CHECK(cell.read(camera_request).values[0] == -450.0);  // START is 450 mm along x: btow reads −450
  cell.working_at("puma", "");
  CHECK(cell.read(camera_request).values[0] == 0.0);
}

TEST_CASE("the sign of a reading makes the servo move towards the true location", "[simulated_cell]") {
  // The true START is 1 mm further along world x (= the camera's x) than taught. btow increases as
  // the camera moves along +x, so it reads below its set-point, by size⁻¹(1 mm) = 10 units; wtob,
  // whose correction is −x, reads above.
  const InstalledTask task = test::layup_task();
  const StateTable states = test::layup_states();
  SimulatedCell cell(task, states);
  make_noiseless(cell, task, states);
  cell.simulate_offset("START", Vector6{1, 0, 0, 0, 0, 0});
  move_to(cell, "START", Pose(450, 0, 150, 0, 0, 0));
  cell.working_at("puma", "START");
  cell.set_point("camera", "btow", 128);
  cell.set_point("camera", "wtob", 128);
  const SensorReply reply = cell.read(camera_request);
  CHECK(reply.values[0] == 118.0);
  CHECK(reply.values[1] == 138.0);
  // model.md §2: e = 128 − 118 = 10, m = 1, a move of +1 mm along the camera's x.
  const Correction c = attribute_world_correction(
      *task.find_sensor("camera"), 0, 128, reply.values[0],
      *task.sensor_to_world("puma", "camera", Pose(450, 0, 150, 0, 0, 0).transform()),
      Eigen::Vector3d(450, 0, 150));
  CHECK(max_abs(c.vector() - Vector6{1, 0, 0, 0, 0, 0}) < 1e-12);
}

TEST_CASE("a ranged attribute reads whole units, and low - 1 once the part leaves the view",
          "[simulated_cell]") {
  CameraAtStart at_start;
  SimulatedCell& cell = at_start.cell;
  cell.simulate_offset("START", Vector6{0.26, 0, 0, 0, 0, 0});  // 2.6 units
  move_to(cell, "START", Pose(450, 0, 150, 0, 0, 0));
  CHECK(cell.read(camera_request).values[0] == 125.0);  // 125.4
  cell.simulate_offset("START", Vector6{12.7, 0, 0, 0, 0, 0});
  CHECK(cell.read(camera_request).values[0] == 1.0);
  cell.simulate_offset("START", Vector6{12.8, 0, 0, 0, 0, 0});
  CHECK(cell.read(camera_request).values[0] == 0.0);  // range 1 to 255: low − 1
  CHECK_THROWS_WITH(
      check_reading_range({"camera", 83, 10}, "btow", cell.read(camera_request).values[0], 1, 255),
      "sensor `camera` (address 83, activation 10): attribute `btow` read 0, outside its permitted "
      "range 1 to 255");
}

TEST_CASE("a part lost beyond the range reads in range again once the actuator is near it",
          "[simulated_cell]") {
  // language.md, *SEARCH*: what makes a search find the part is the reading of the truth.
  CameraAtStart at_start;
  SimulatedCell& cell = at_start.cell;
  cell.simulate_offset("START", Vector6{20, 0, 0, 0, 0, 0});  // 200 units off: beyond 1 to 255
  move_to(cell, "START", Pose(450, 0, 150, 0, 0, 0));
  CHECK(cell.read(camera_request).values[0] == 0.0);  // lost
  move_to(cell, "", Pose(460, 0, 150, 0, 0, 0));      // half way there: 100 units off
  CHECK(cell.read(camera_request).values[0] == 28.0);
  move_to(cell, "", Pose(470, 5, 150, 0, 0, 0));  // at the part (y is not what btow sees)
  CHECK(cell.read(camera_request).values[0] == 128.0);
  move_to(cell, "", Pose(440, 0, 150, 0, 0, 0));  // the other way: further off
  CHECK(cell.read(camera_request).values[0] == 0.0);
}

TEST_CASE("a contact reads how far the sensor has pressed past the surface, 0 before it",
          "[simulated_cell]") {
  const InstalledTask task = test::layup_task();
  const StateTable states = test::layup_states();
  SimulatedCell cell(task, states);
  make_noiseless(cell, task, states);
  cell.working_at("puma", "SAFE");  // the contact does not depend on the statement's state
  cell.simulate_contact("camera", "BTOW", "START");
  move_to(cell, "", Pose(451, 0, 150, 0, 0, 0));  // short of START along the attribute's axis
  CHECK(cell.read(camera_request).values[0] == 0.0);
  move_to(cell, "", Pose(449, 0, 150, 0, 0, 0));  // 1 mm past it: 10 units of 0.1 mm
  CHECK(cell.read(camera_request).values[0] == 10.0);
  move_to(cell, "", Pose(447, 0, 150, 0, 0, 0));  // on the puma's 0.2 mm grid
  CHECK(cell.read(camera_request).values[0] == 30.0);
  // The surface moves with the state's truth.
  cell.simulate_offset("START", Vector6{-3.5, 0, 0, 0, 0, 0});
  CHECK(cell.read(camera_request).values[0] == 0.0);
  CHECK_THROWS_AS(cell.simulate_contact("camera", "nothing", "START"), std::invalid_argument);
  CHECK_THROWS_AS(cell.simulate_contact("camera", "btow", "NOWHERE"), std::invalid_argument);
}

TEST_CASE("a failed sensor answers with an error terminator until it recovers", "[simulated_cell]") {
  SimulatedCell cell(test::layup_task(), test::layup_states());
  cell.simulate_failure("camera", true);
  const SensorReply failed = cell.read(camera_request);
  CHECK(failed.terminator == device_code::sensor_failure);
  CHECK(failed.count == 0);
  CHECK_THROWS_WITH(
      check_sensor_reply(failed, {"camera", 83, 10}, 2),
      "sensor `camera` (address 83, activation 10) answered terminator 2 (sensor failure) instead "
      "of 99");
  CHECK(cell.read(force_request).terminator == device_success);  // the other sensor on the address
  cell.simulate_failure("Camera", false);
  const SensorReply recovered = cell.read(camera_request);
  CHECK(recovered.terminator == device_success);
  CHECK(recovered.count == 2);
}

TEST_CASE("nothing answers at an unknown address or activation", "[simulated_cell]") {
  SimulatedCell cell(test::layup_task(), test::layup_states());
  CHECK(cell.read(SensorRequest{83, 30}).terminator == device_code::no_such_device);
  CHECK(cell.read(SensorRequest{84, 10}).terminator == device_code::no_such_device);
  CHECK(cell.command(ActuatorRequest::report_pose(81)).code == device_code::no_such_device);
  CHECK(cell.command(ActuatorRequest::report_pose(300)).code == device_code::no_such_device);
}

TEST_CASE("measurement noise has the simulated variance, projected on each attribute", "[simulated_cell]") {
  const InstalledTask task = exact_layup_task();  // camera: no size function, no range
  const StateTable states = test::layup_states();
  SimulatedCell cell(task, states, 99);
  make_noiseless(cell, task, states);
  cell.simulate_measurement_noise("camera", Vector6{0.25, 0, 0, 0, 0, 0});
  move_to(cell, "START", Pose(450, 0, 150, 0, 0, 0));
  cell.working_at("puma", "START");
  const int n = 20000;
  double sum = 0.0, sum_squares = 0.0;
  bool mirrored = true;
  for (int i = 0; i < n; ++i) {
    const SensorReply reply = cell.read(camera_request);
    sum += reply.values[0];
    sum_squares += reply.values[0] * reply.values[0];
    // btow and wtob look along +x and −x: one draw of the x component, seen with both signs.
    mirrored = mirrored && reply.values[1] == -reply.values[0];
  }
  CHECK(sum / n == Approx(0.0).margin(4 * 0.5 / std::sqrt(n)));
  CHECK(sum_squares / n == Approx(0.25).epsilon(0.04));
  CHECK(mirrored);
}

TEST_CASE("measurement noise is turned into sensor units by the size function", "[simulated_cell]") {
  const InstalledTask task = test::layup_task();  // camera: error / 10, range 1 to 255
  const StateTable states = test::layup_states();
  SimulatedCell cell(task, states, 5);
  make_noiseless(cell, task, states);
  cell.simulate_measurement_noise("camera", Vector6{0.1, 0, 0, 0, 0, 0});  // 0.1 mm² = 10 units²
  move_to(cell, "START", Pose(450, 0, 150, 0, 0, 0));
  cell.working_at("puma", "START");
  cell.set_point("camera", "btow", 128);
  const int n = 20000;
  double sum = 0.0, sum_squares = 0.0;
  bool whole = true;
  for (int i = 0; i < n; ++i) {
    const double z = cell.read(camera_request).values[0];
    whole = whole && z == std::round(z);
    sum += z - 128;
    sum_squares += (z - 128) * (z - 128);
  }
  CHECK(whole);
  CHECK(sum / n == Approx(0.0).margin(0.1));
  CHECK(sum_squares / n == Approx(10.0 + 1.0 / 12).epsilon(0.04));  // plus the rounding to whole units
}

TEST_CASE("the same seed gives the same readings, another seed others", "[simulated_cell]") {
  const auto readings = [](std::uint64_t seed) {
    SimulatedCell cell(test::layup_task(), test::layup_states(), seed);
    cell.working_at("puma", "START");
    cell.set_point("camera", "btow", 128);
    std::vector<double> values;
    for (int cycle = 0; cycle < 20; ++cycle) {
      cell.command(ActuatorRequest::move_to(puma_address, "START", Pose(450, 0, 150, 0, 0, 0)));
      cell.new_cycle("START");
      values.push_back(cell.read(camera_request).values[0]);
      values.push_back(cell.true_pose("puma").vector()[1]);
    }
    return values;
  };
  CHECK(readings(3) == readings(3));
  CHECK(readings(3) != readings(4));
}

// ---------------------------------------------------------------------------------------------
// Closing the loop: read → model.md §2 correction → move → read converges onto the truth.

TEST_CASE("servoing a dynamic camera converges onto the true location", "[simulated_cell][closed_loop]") {
  const InstalledTask task = exact_layup_task();
  const StateTable states = test::layup_states();
  SimulatedCell cell(task, states);
  make_noiseless(cell, task, states);
  cell.simulate_offset("START", Vector6{3.7, 0, 0, 0, 0, 0});
  move_to(cell, "START", Pose(450, 0, 150, 0, 0, 0));
  cell.working_at("puma", "START");
  const Sensor& camera = *task.find_sensor("camera");

  SECTION("on btow (+x)") { CHECK(servo(cell, task, {{&camera, 0, 128}}) == 1); }
  SECTION("on wtob (−x)") { CHECK(servo(cell, task, {{&camera, 1, 40}}) == 1); }
  CHECK(max_abs(cell.true_error("puma", "START")) < 1e-9);
}

TEST_CASE("servoing the lay-up camera converges to within the resolution", "[simulated_cell][closed_loop]") {
  // The real definitions: error / 10, whole units in 1 to 255, a puma with 0.2 mm resolution.
  const InstalledTask task = test::layup_task();
  const StateTable states = test::layup_states();
  SimulatedCell cell(task, states);
  make_noiseless(cell, task, states);
  cell.simulate_offset("START", Vector6{-4.33, 0, 0, 0, 0, 0});
  move_to(cell, "START", Pose(450, 0, 150, 0, 0, 0));
  cell.working_at("puma", "START");
  CHECK(servo(cell, task, {{task.find_sensor("camera"), 0, 128}}, 0.0) <= 3);
  // The servo stops when its move is below the 0.2 mm resolution: within half of it, plus the
  // half unit (0.05 mm) a reading is rounded by.
  CHECK(std::abs(cell.true_error("puma", "START")[0]) <= 0.15 + 1e-9);
}

TEST_CASE("servoing the wrist force sensor converges in its turn", "[simulated_cell][closed_loop]") {
  // The force sensor turns about its x axis, which is the puma's −x through a point 15 mm down the
  // tool. The part is tilted 2° about world x at START; the sensor sees −2° about its own axis.
  const InstalledTask task = exact_layup_task();
  const StateTable states = test::layup_states();
  SimulatedCell cell(task, states);
  make_noiseless(cell, task, states);
  cell.simulate_offset("START", Vector6{0, 0, 0, 2, 0, 0});
  move_to(cell, "START", Pose(450, 0, 150, 0, 0, 0));
  cell.working_at("puma", "START");
  cell.set_point("force", "angle", 30);
  CHECK(cell.read(force_request).values[0] == Approx(32.0).epsilon(1e-12));

  CHECK(servo(cell, task, {{task.find_sensor("force"), 0, 30}}) == 1);
  const Vector6 error = cell.true_error("puma", "START");
  CHECK(error.tail<3>().cwiseAbs().maxCoeff() < 1e-9);
  // The turn was about the sensor's axis, 15 mm from the tool's origin, so the tool swung by
  // 15 mm · sin 2° sideways: a force sensor cannot see that, the camera can.
  const Eigen::Vector3d swing =
      (rotation_about_x(2.0) * Eigen::Vector3d(0, 0, 15)) - Eigen::Vector3d(0, 0, 15);
  CHECK((error.head<3>() - swing).norm() < 1e-9);
}

TEST_CASE("the lay-up force sensor converges to within its reading's unit", "[simulated_cell][closed_loop]") {
  // error * 0.5 and whole units in 0 to 60: the reading resolves 0.5°, so the servo stops within
  // a quarter degree (its met band is one unit's rounding) or below the puma's resolution.
  const InstalledTask task = test::layup_task();
  const StateTable states = test::layup_states();
  SimulatedCell cell(task, states);
  make_noiseless(cell, task, states);
  cell.simulate_offset("START", Vector6{0, 0, 0, -3.3, 0, 0});
  move_to(cell, "START", Pose(450, 0, 150, 0, 0, 0));
  cell.working_at("puma", "START");
  servo(cell, task, {{task.find_sensor("force"), 0, 30}}, 0.0);
  CHECK(std::abs(cell.true_error("puma", "START")[3]) <= 0.25 + 0.01);
}

TEST_CASE("servoing a static camera on three conditions converges", "[simulated_cell][closed_loop]") {
  // x and y of the centroid and the part's turn about the camera's axis. Errors are seen as the
  // motion that would bring the sensor frame onto the part, referred to the camera's origin (the
  // inverse of model.md §2), so a part turned about its own centre, 50 mm off the camera's axis,
  // also reads as a shift: the swing of that turn about the camera's axis.
  const InstalledTask task = overhead_camera_task(0, 0);
  const StateTable states = test::layup_states();
  SimulatedCell cell(task, states);
  make_noiseless(cell, task, states);
  move_to(cell, "START", Pose(450, 0, 150, 0, 0, 0));
  cell.working_at("puma", "START");
  const SensorRequest overhead_request{100, 20};

  cell.simulate_offset("START", Vector6{2, -1.5, 0, 0, 0, 0});
  SensorReply reply = cell.read(overhead_request);
  CHECK(reply.values[0] == Approx(-2.0));  // along the camera's x = world x: reads below 0
  CHECK(reply.values[1] == Approx(-1.5));  // the camera's y is world −y
  CHECK(reply.values[2] == Approx(0.0).margin(1e-12));

  cell.simulate_offset("START", Vector6{0, 0, 0, 0, 0, 3});
  reply = cell.read(overhead_request);
  const double angle = 3 * radians_per_degree;
  CHECK(reply.values[0] == Approx(50 * (1 - std::cos(angle))));
  CHECK(reply.values[1] == Approx(50 * std::sin(angle)));
  CHECK(reply.values[2] == Approx(3.0));  // the camera's z is world −z

  cell.simulate_offset("START", Vector6{2, -1.5, 0, 0, 0, 3});
  const Sensor& overhead = *task.find_sensor("overhead");
  // Orthogonal conditions (model.md §6): one motion, the sum of the three corrections, is the
  // whole error.
  CHECK(servo(cell, task, {{&overhead, 0, 0}, {&overhead, 1, 0}, {&overhead, 2, 0}}) == 1);
  CHECK(max_abs(cell.true_error("puma", "START")) < 1e-9);
}

TEST_CASE("a static camera servo stops below the resolution of the puma", "[simulated_cell][closed_loop]") {
  const InstalledTask task = overhead_camera_task(0.2, 0.01);
  const StateTable states = test::layup_states();
  SimulatedCell cell(task, states);
  make_noiseless(cell, task, states);
  cell.simulate_offset("START", Vector6{2.33, -1.51, 0, 0, 0, 0});
  move_to(cell, "START", Pose(450, 0, 150, 0, 0, 0));
  cell.working_at("puma", "START");
  const Sensor& overhead = *task.find_sensor("overhead");
  servo(cell, task, {{&overhead, 0, 0}, {&overhead, 1, 0}});
  const Vector6 error = cell.true_error("puma", "START");
  CHECK(std::abs(error[0]) <= 0.1 + 1e-9);
  CHECK(std::abs(error[1]) <= 0.1 + 1e-9);
}

// ---------------------------------------------------------------------------------------------
// The truth

TEST_CASE("the true location is taught + offset + drift + this cycle's deviation", "[simulated_cell]") {
  const InstalledTask task = test::layup_task();
  const StateTable states = test::layup_states();
  SimulatedCell cell(task, states, 7);
  CHECK(cell.true_location("START") == Pose(450, 0, 150, 0, 0, 0));
  cell.simulate_offset("START", Vector6{1, 0, 0, 0, 0, 0});
  cell.simulate_system_noise("START", Vector6::Zero(), Vector6{0.1, 0, 0, 0, 0, 0});
  std::vector<double> x;
  for (int cycle = 0; cycle < 4; ++cycle) {
    cell.new_cycle("START");
    x.push_back(cell.true_location("START").vector()[0]);
  }
  // The first cycle is where the state was put; the drift is a step between cycles.
  CHECK(x[0] == Approx(451.0));
  CHECK(x[1] == Approx(451.1));
  CHECK(x[2] == Approx(451.2));
  CHECK(x[3] == Approx(451.3));
}

TEST_CASE("system-noise deviations are fresh every cycle and do not accumulate", "[simulated_cell]") {
  SimulatedCell cell(test::layup_task(), test::layup_states(), 12);
  // The default is the state's defined system noise: START has (1, 1, 1, 0, 0, 0).
  const TrueNoise truth = cell.true_noise("START", "camera", "puma");
  CHECK(truth.system_variance == Vector6{1, 1, 1, 0, 0, 0});
  cell.simulate_system_noise("START", Vector6{0.5, 0, 2.0, 0, 0, 0}, Vector6::Zero());
  const int n = 20000;
  Vector6 sum = Vector6::Zero(), sum_squares = Vector6::Zero();
  for (int i = 0; i < n; ++i) {
    cell.new_cycle("START");
    const Vector6 d = cell.true_location("START").vector() - Vector6{450, 0, 150, 0, 0, 0};
    sum += d;
    sum_squares += d.cwiseProduct(d);
  }
  CHECK(max_abs(sum / n) < 0.05);
  CHECK(sum_squares[0] / n == Approx(0.5).epsilon(0.04));
  CHECK(sum_squares[1] / n == 0.0);
  CHECK(sum_squares[2] / n == Approx(2.0).epsilon(0.04));
}

TEST_CASE("teaching re-anchors the truth, and defining a state takes the controller's pose",
          "[simulated_cell]") {
  const InstalledTask task = test::layup_task();
  const StateTable states = test::layup_states();
  SimulatedCell cell(task, states);
  cell.simulate_offset("END", Vector6{0, 2, 0, 0, 0, 0});
  cell.teach("END", Pose(900, 0, 150, 0, 0, 0));
  CHECK(cell.true_location("END").vector()[0] == Approx(900.0));
  CHECK(cell.true_location("END").vector()[1] == Approx(2.0));
  cell.teach("NEW", Pose(1, 2, 3, 0, 0, 0));  // a state the cell did not know
  CHECK(cell.true_location("new") == Pose(1, 2, 3, 0, 0, 0));

  make_noiseless(cell, task, states);
  move_to(cell, "", Pose(300.13, 10, 20, 0, 0, 0));
  const ActuatorReply defined = cell.command(ActuatorRequest::define_state(puma_address, "HERE"));
  CHECK(defined.code == device_success);
  CHECK(defined.pose.vector()[0] == Approx(300.2));  // on the puma's 0.2 mm grid
  CHECK(cell.true_location("HERE").vector()[0] == Approx(300.2));
  const ActuatorReply stored = cell.command(ActuatorRequest::report_state(puma_address, "here"));
  CHECK(stored.code == device_success);
  CHECK(stored.pose == defined.pose);
}

TEST_CASE("indexing moves the truth by the index state's true value", "[simulated_cell]") {
  StateTable states = test::layup_states();
  states.add(State("PITCH", Correction(), Vector6::Zero(), Vector6::Ones()));
  states.teach("PITCH", Pose(0, 25, 0, 0, 0, 0));
  SimulatedCell cell(test::layup_task(), states);
  cell.simulate_offset("PITCH", Vector6{0, 0.1, 0, 0, 0, 0});  // a mistaught pitch
  cell.advance_working_copy("STACK", "PITCH");
  cell.advance_working_copy("STACK", "PITCH");
  CHECK(cell.true_location("STACK").vector()[1] == Approx(-300 + 2 * 25.1));
  cell.end_indexing("STACK");
  CHECK(cell.true_location("STACK").vector()[1] == Approx(-300));
  cell.index("STACK", "PITCH");
  cell.end_indexing("STACK");  // INDEX is not a working copy: it stays
  CHECK(cell.true_location("STACK").vector()[1] == Approx(-274.9));
}

TEST_CASE("the true error is the actuator's true pose minus the true location", "[simulated_cell]") {
  const InstalledTask task = test::layup_task();
  const StateTable states = test::layup_states();
  SimulatedCell cell(task, states);
  make_noiseless(cell, task, states);
  cell.simulate_offset("START", Vector6{0.4, 0, -0.6, 0, 0, 1.5});
  move_to(cell, "START", Pose(450, 0, 150, 0, 0, 0));
  const Vector6 error = cell.true_error("puma", "START");
  CHECK(max_abs(error - Vector6{-0.4, 0, 0.6, 0, 0, -1.5}) < 1e-9);
  // The definition of the columns: X_location + error = X_actuator.
  const Pose rebuilt = cell.true_location("START") + Correction(error);
  CHECK(rebuilt.transform().isApprox(cell.true_pose("puma").transform(), 1e-12));
}

TEST_CASE("the true noises are the simulated ones, defaulting to the definitions", "[simulated_cell]") {
  SimulatedCell cell(test::layup_task(), test::layup_states());
  TrueNoise truth = cell.true_noise("START", "force", "puma");
  CHECK(truth.measurement == Vector6{0, 0, 0, 1.0, 0, 0});
  CHECK(truth.actuator == Actuator("puma", 80, {0.2, 0.01}, {0.1, 0.005}).initial_noise());
  CHECK(truth.system_mean == Vector6::Zero());
  cell.simulate_measurement_noise("force", Vector6{0, 0, 0, 2, 0, 0});
  cell.simulate_actuator_noise("puma", Vector6::Constant(0.5));
  cell.simulate_system_noise("START", Vector6::Constant(3), Vector6::Constant(0.1));
  truth = cell.true_noise("start", "FORCE", "Puma");
  CHECK(truth.measurement == Vector6{0, 0, 0, 2, 0, 0});
  CHECK(truth.actuator == Vector6::Constant(0.5));
  CHECK(truth.system_variance == Vector6::Constant(3));
  CHECK(truth.system_mean == Vector6::Constant(0.1));
}

TEST_CASE("unknown names and invalid simulation values are the caller's error", "[simulated_cell]") {
  SimulatedCell cell(test::layup_task(), test::layup_states());
  CHECK_THROWS_WITH(cell.working_at("puma", "NOWHERE"), "simulated cell: no state `NOWHERE`");
  CHECK_THROWS_WITH(cell.set_point("camera", "angle", 1),
                    "simulated cell: sensor `camera` has no attribute `angle`");
  CHECK_THROWS_WITH(cell.simulate_failure("laser", true), "simulated cell: no sensor `laser`");
  CHECK_THROWS_WITH(cell.true_pose("robot"), "simulated cell: no actuator `robot`");
  CHECK_THROWS_AS(cell.simulate_measurement_noise("camera", Vector6::Constant(-1)), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Commands and time

TEST_CASE("actuator commands are acknowledged with 99 or an error code", "[simulated_cell]") {
  const InstalledTask task = test::layup_task();
  const StateTable states = test::layup_states();
  SimulatedCell cell(task, states);
  make_noiseless(cell, task, states);
  CHECK(cell.command(ActuatorRequest::set_speed(puma_address, 101)).code == device_code::bad_argument);
  CHECK(cell.command(ActuatorRequest::set_acceleration(puma_address, -1)).code == device_code::bad_argument);
  CHECK(cell.command(ActuatorRequest::set_acceleration(puma_address, 50)).code == device_success);

  move_to(cell, "START", Pose(450.13, 0, 150, 0, 0, 0));
  const ActuatorReply pose = cell.command(ActuatorRequest::report_pose(puma_address));
  CHECK(pose.code == device_success);
  CHECK(pose.pose.vector()[0] == Approx(450.2));  // rounded to the resolution
  // The controller keeps the coordinates it was sent under the state's name, and shifts them.
  CHECK(cell.command(ActuatorRequest::report_state(puma_address, "START")).pose ==
        Pose(450.13, 0, 150, 0, 0, 0));
  CHECK(
      cell.command(ActuatorRequest::shift_state(puma_address, "START", Correction(Vector6{1, 0, 0, 0, 0, 0})))
          .code == device_success);
  CHECK(cell.command(ActuatorRequest::report_state(puma_address, "START")).pose.vector()[0] ==
        Approx(451.13));
  CHECK(cell.command(ActuatorRequest::report_state(puma_address, "END")).code == device_code::unknown_state);
  CHECK(cell.command(ActuatorRequest::shift_state(puma_address, "END", Correction())).code ==
        device_code::unknown_state);

  CHECK(cell.command(ActuatorRequest::simple(puma_address, ActuatorCommand::emergency_stop)).code ==
        device_success);
  CHECK(cell.command(ActuatorRequest::move_by(puma_address, Correction())).code == device_code::stopped);
  CHECK(cell.command(ActuatorRequest::move_to(puma_address, "END", Pose())).code == device_code::stopped);
  CHECK(cell.command(ActuatorRequest::simple(puma_address, ActuatorCommand::initialise)).code ==
        device_success);
  CHECK(cell.command(ActuatorRequest::move_by(puma_address, Correction())).code == device_success);
  CHECK(cell.command(ActuatorRequest::simple(puma_address, ActuatorCommand::halt)).code == device_success);

  CHECK(cell.command(ActuatorRequest::set_speed(puma_address, 0)).code == device_success);
  CHECK(cell.command(ActuatorRequest::move_to(puma_address, "END", Pose())).code == device_code::zero_speed);
  ActuatorRequest unknown = ActuatorRequest::report_pose(puma_address);
  unknown.command = static_cast<ActuatorCommand>(42);
  CHECK(cell.command(unknown).code == device_code::unknown_command);
  CHECK(cell.command(ActuatorRequest::move_by(puma_address, Correction(Vector6::Constant(NAN)))).code ==
        device_code::bad_argument);
}

TEST_CASE("the simulated clock charges readings, moves and motions at the speed in force",
          "[simulated_cell]") {
  const InstalledTask task = exact_layup_task();
  const StateTable states = test::layup_states();
  SimulatedCell cell(task, states);
  make_noiseless(cell, task, states);
  CHECK(cell.time_s() == 0.0);
  move_to(cell, "", Pose(500, 0, 0, 0, 0, 0));  // 500 mm at 100 %
  CHECK(cell.time_s() == Approx(1.0));
  cell.command(ActuatorRequest::set_speed(puma_address, 50));
  move_to(cell, "", Pose(500, 0, 250, 0, 0, 0));  // 250 mm at 50 %
  CHECK(cell.time_s() == Approx(2.0));
  move_to(cell, "", Pose(500, 0, 250, 0, 0, 0));  // nowhere
  CHECK(cell.time_s() == Approx(2.0));
  move_to(cell, "", Pose(510, 0, 250, 90, 0, 0));  // 10 mm and 90° at 50 %: the turn is slower
  CHECK(cell.time_s() == Approx(4.0));
  cell.read(camera_request);
  CHECK(cell.time_s() == Approx(4.1));
  cell.command(ActuatorRequest::move_by(puma_address, Correction(Vector6{100, 0, 0, 0, 0, 0})));
  CHECK(cell.time_s() == Approx(4.4));  // a relative move costs the move time, whatever its size
  cell.wait(1.5);
  CHECK(cell.time_s() == Approx(5.9));

  SimulatedCell slow(task, states, 1, ClockCosts{0.5, 1.0, 100.0, 10.0});
  slow.read(camera_request);
  slow.command(ActuatorRequest::move_by(puma_address, Correction()));
  slow.command(ActuatorRequest::move_to(puma_address, "", Pose(100, 0, 0, 0, 0, 0)));
  CHECK(slow.time_s() == Approx(2.5));
}

}  // namespace slp
