// Every example cell's files load as they are (fixtures README), with the values they hold.
#include <array>
#include <fstream>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "grammar/definition_parse.hpp"
#include "test_support.hpp"

namespace slp {
namespace {

SourceFile fixture(const std::string& relative) {
  const std::string path = std::string(SLP_FIXTURES_DIR) + "/" + relative;
  std::ifstream in(path, std::ios::binary);
  REQUIRE(in);
  std::ostringstream text;
  text << in.rdbuf();
  return SourceFile(relative, text.str());
}

using test::loaded;

using Six = std::array<double, 6>;
using Three = std::array<double, 3>;

const SensorRecord& sensor(const InstalledTaskRecord& task, const std::string& key) {
  for (const SensorRecord& s : task.sensors) {
    if (s.name.key == key) return s;
  }
  FAIL("no sensor " << key);
  throw;
}

const RelationshipRecord& relationship(const InstalledTaskRecord& task, const std::string& first,
                                       const std::string& second) {
  for (const RelationshipRecord& r : task.relationships) {
    if (r.first.key == first && r.second.key == second) return r;
  }
  FAIL("no relationship " << first << " " << second);
  throw;
}

}  // namespace

TEST_CASE("the layup camera and force sensor files load", "[definitions][fixtures]") {
  const SourceFile camera_file = fixture("layup/camera.sen");
  const SensorRecord& camera = loaded(parse_sensor_file(camera_file));
  CHECK(camera.name.spelling == "camera");
  CHECK(camera.kind == SensorKind::unspecified);
  CHECK(camera.address == 83);
  CHECK(camera.activation == 10);
  CHECK(camera.attribute_count == 2);
  REQUIRE(camera.attributes.size() == 2);
  CHECK(camera.attributes[0].name.key == "btow");
  CHECK(camera.attributes[0].translation.values == Three{1, 0, 0});
  CHECK(camera.attributes[1].name.key == "wtob");
  CHECK(camera.attributes[1].translation.values == Three{-1, 0, 0});
  CHECK(camera.attributes[1].rotation_axis.values == Three{0, 0, 0});
  CHECK(camera.noise.values == Six{0.1, 0, 0, 0, 0, 0});
  CHECK(camera.size_functions.empty());
  CHECK(camera.ranges.empty());

  const SourceFile force_file = fixture("layup/force.sen");
  const SensorRecord& force = loaded(parse_sensor_file(force_file));
  CHECK(force.address == 83);
  CHECK(force.activation == 20);
  REQUIRE(force.attributes.size() == 1);
  CHECK(force.attributes[0].name.spelling == "angle");
  CHECK(force.attributes[0].rotation_axis.values == Three{1, 0, 0});
  CHECK(force.noise.values == Six{0, 0, 0, 1, 0, 0});
}

TEST_CASE("the layup actuator files load, numbers written `.2`", "[definitions][fixtures]") {
  const SourceFile puma_file = fixture("layup/puma.act");
  const ActuatorRecord& puma = loaded(parse_actuator_file(puma_file));
  CHECK(puma.name.spelling == "puma");
  CHECK(puma.address == 80);
  CHECK(puma.resolution.translational == 0.2);
  CHECK(puma.resolution.rotational == 0.01);
  CHECK(puma.repeatability.translational == 0.1);
  CHECK(puma.repeatability.rotational == 0.005);
  CHECK(puma.resolution.range.begin.line == 2);

  const SourceFile table_file = fixture("layup/table.act");
  const ActuatorRecord& table = loaded(parse_actuator_file(table_file));
  CHECK(table.address == 82);
  CHECK(table.resolution.translational == 0);
  CHECK(table.resolution.rotational == 0.1);
  CHECK(table.repeatability.rotational == 0.01);
}

TEST_CASE("an actuator's reach lines load, one an axis, in any case", "[definitions][fixtures]") {
  const SourceFile file(
      "puma.act", "puma, 80\n.2, .01\n.1, .005\nreach x: -800 to 800\nREACH Z: -1.5 to 1e3  # the floor\n");
  const ActuatorRecord& puma = loaded(parse_actuator_file(file));
  REQUIRE(puma.reach.size() == 2);
  CHECK(puma.reach[0].axis.key == "x");
  CHECK(puma.reach[0].low == -800);
  CHECK(puma.reach[0].high == 800);
  CHECK(puma.reach[1].axis.key == "z");
  CHECK(puma.reach[1].low == -1.5);
  CHECK(puma.reach[1].high == 1000);
  CHECK(puma.reach[1].range.begin.line == 5);
}

TEST_CASE("the layup installed task loads with kinds, actuators and frames", "[definitions][fixtures]") {
  const SourceFile file = fixture("layup/itask");
  const InstalledTaskRecord& task = loaded(parse_installed_task(file));
  REQUIRE(task.sensors.size() == 2);
  const SensorRecord& camera = sensor(task, "camera");
  CHECK(camera.kind == SensorKind::dynamic_sensor);
  CHECK(camera.kind_range.begin.line == 3);
  CHECK(camera.address == 83);
  REQUIRE(camera.attributes.size() == 2);
  CHECK(camera.attributes[0].name.spelling == "btow");
  CHECK(camera.attributes[1].name.spelling == "wtob");
  CHECK(camera.noise.values == Six{0.1, 0, 0, 0, 0, 0});
  CHECK(camera.noise.range.begin.line == 9);
  const SensorRecord& force = sensor(task, "force");
  CHECK(force.kind == SensorKind::dynamic_sensor);
  CHECK(force.activation == 20);

  REQUIRE(task.actuators.size() == 2);
  CHECK(task.actuators[0].name.key == "puma");
  CHECK(task.actuators[0].resolution.translational == 0.2);
  CHECK(task.actuators[0].resolution.rotational == 0.01);
  CHECK(task.actuators[0].repeatability.translational == 0.1);
  CHECK(task.actuators[0].repeatability.rotational == 0.005);
  CHECK(task.actuators[1].name.key == "table");
  CHECK(task.actuators[1].resolution.rotational == 0.1);

  REQUIRE(task.relationships.size() == 2);
  const RelationshipRecord& puma_camera = relationship(task, "puma", "camera");
  CHECK_FALSE(puma_camera.to_world);
  CHECK(puma_camera.matrix[1] == std::array<double, 4>{0, -1, 0, 0});
  const RelationshipRecord& puma_force = relationship(task, "puma", "force");
  CHECK(puma_force.matrix[0] == std::array<double, 4>{-1, 0, 0, 0});
  CHECK(puma_force.matrix[2] == std::array<double, 4>{0, -1, 0, -15});
  CHECK(puma_force.matrix[3] == std::array<double, 4>{0, 0, 0, 1});
  CHECK(puma_force.header_range.begin.line == 28);
  CHECK(puma_force.header_range.begin.column == 1);
  CHECK(puma_force.header_range.end.column == 11);
  CHECK(puma_force.matrix_range.begin.line == 29);
  CHECK(puma_force.matrix_range.end.line == 32);
}

TEST_CASE("the layup state and position files load", "[definitions][fixtures]") {
  const SourceFile states_file = fixture("layup/taskrt");
  const StateFileRecord& states = loaded(parse_state_file(states_file));
  REQUIRE(states.states.size() == 4);
  CHECK(states.states[0].name.spelling == "STACK");
  CHECK(states.states[0].departure.values == Six{0, 0, 50, 0, 0, 0});
  CHECK(states.states[2].name.key == "start");
  CHECK(states.states[2].departure.values == Six{0, 0, 20, 0, 0, 0});
  CHECK(states.states[2].system_noise.values == Six{1, 1, 1, 0, 0, 0});
  CHECK(states.states[2].tolerance.values == Six{0.1, 1, 1, 1, 1, 1});
  CHECK(states.states[3].name.spelling == "END");
  CHECK(states.states[3].departure.values == Six{-5, 0, 10, 0, 0, 0});
  CHECK(states.states[3].departure.range.begin.line == 13);
  CHECK(states.states[3].departure.range.begin.column == 5);

  const SourceFile positions_file = fixture("layup/layup.pos");
  const PositionsFileRecord& positions = loaded(parse_positions_file(positions_file));
  REQUIRE(positions.positions.size() == 4);
  CHECK(positions.positions[1].name.spelling == "SAFE");
  CHECK(positions.positions[1].pose.values == Six{400, 0, 400, 0, 0, 0});
  CHECK(positions.positions[3].pose.values == Six{950, 0, 150, 0, 0, 0});
}

TEST_CASE("the pegs cell loads", "[definitions][fixtures]") {
  const SourceFile ircc_file = fixture("pegs/ircc.sen");
  const SensorRecord& ircc = loaded(parse_sensor_file(ircc_file));
  REQUIRE(ircc.attributes.size() == 3);
  CHECK(ircc.attributes[2].name.spelling == "zerror");
  CHECK(ircc.attributes[2].translation.values == Three{0, 0, 1});

  const SourceFile tactile_file = fixture("pegs/tactile.sen");
  const SensorRecord& tactile = loaded(parse_sensor_file(tactile_file));
  CHECK(tactile.address == 95);
  CHECK(tactile.noise.values == Six{0.5, 0, 0, 1, 0, 0});

  for (const char* name : {"pegs/puma.act", "pegs/gripper.act"}) {
    const SourceFile file = fixture(name);
    loaded(parse_actuator_file(file));
  }
  const SourceFile gripper_file = fixture("pegs/gripper.act");
  CHECK(loaded(parse_actuator_file(gripper_file)).resolution.translational == 0.5);

  const SourceFile task_file = fixture("pegs/itask");
  const InstalledTaskRecord& task = loaded(parse_installed_task(task_file));
  CHECK(task.sensors.size() == 2);
  CHECK(sensor(task, "tactile").attributes[1].rotation_axis.values == Three{1, 0, 0});
  REQUIRE(task.actuators.size() == 2);
  CHECK(task.actuators[1].address == 85);
  CHECK(relationship(task, "gripper", "tactile").matrix[2] == std::array<double, 4>{0, 0, 1, 0});

  const SourceFile states_file = fixture("pegs/states");
  const StateFileRecord& states = loaded(parse_state_file(states_file));
  REQUIRE(states.states.size() == 5);
  CHECK(states.states[4].name.spelling == "OPEN");
  CHECK(states.states[4].system_noise.values == Six{0, 0, 0, 0, 0, 0});

  const SourceFile positions_file = fixture("pegs/pegs.pos");
  const PositionsFileRecord& positions = loaded(parse_positions_file(positions_file));
  REQUIRE(positions.positions.size() == 5);
  CHECK(positions.positions[0].pose.values == Six{300, -200, 50, 0, 0, 0});
  CHECK(positions.positions[2].name.spelling == "PEG_INDEX");
  CHECK(positions.positions[2].pose.values == Six{40, 0, 0, 0, 0, 0});
}

TEST_CASE("the areacam cell loads, with a static sensor related to the world", "[definitions][fixtures]") {
  const SourceFile sensor_file = fixture("areacam/areacam.sen");
  const SensorRecord& areacam = loaded(parse_sensor_file(sensor_file));
  CHECK(areacam.address == 100);
  CHECK(areacam.attributes[1].name.spelling == "ycofg");

  const SourceFile task_file = fixture("areacam/itask");
  const InstalledTaskRecord& task = loaded(parse_installed_task(task_file));
  CHECK(sensor(task, "areacam").kind == SensorKind::static_sensor);
  CHECK(sensor(task, "force").kind == SensorKind::dynamic_sensor);
  CHECK(sensor(task, "force").address == 84);
  REQUIRE(task.actuators.size() == 1);
  const RelationshipRecord& world = relationship(task, "world", "areacam");
  CHECK(world.to_world);
  CHECK(world.matrix[0] == std::array<double, 4>{1, 0, 0, 0});
  CHECK(relationship(task, "puma", "force").matrix[2] == std::array<double, 4>{1, 0, 0, 0});

  const SourceFile states_file = fixture("areacam/taskrt");
  const StateFileRecord& states = loaded(parse_state_file(states_file));
  REQUIRE(states.states.size() == 2);
  CHECK(states.states[1].departure.values == Six{0, 10, 0, 0, 0, 0});
  CHECK(states.states[1].tolerance.values == Six{0.1, 0.1, 0.1, 0.01, 0.01, 0.01});
}

TEST_CASE("the project's installed tasks add size functions and ranges to the fixtures",
          "[definitions][fixtures]") {
  const SourceFile layup_file = fixture("layup/layup.itask");
  const InstalledTaskRecord layup = loaded(parse_installed_task(layup_file));
  const SourceFile original_file = fixture("layup/itask");
  const InstalledTaskRecord original = loaded(parse_installed_task(original_file));
  REQUIRE(layup.sensors.size() == original.sensors.size());
  CHECK(layup.sensors[0].noise.values == original.sensors[0].noise.values);
  CHECK(layup.relationships.size() == original.relationships.size());
  const SensorRecord& camera = sensor(layup, "camera");
  REQUIRE(camera.size_functions.size() == 1);
  CHECK_FALSE(camera.size_functions[0].attribute);
  CHECK(camera.size_functions[0].expression_text == "error / 10");
  REQUIRE(camera.ranges.size() == 2);
  CHECK(camera.ranges[0].attribute.key == "btow");
  CHECK(camera.ranges[0].low == 1);
  CHECK(camera.ranges[1].attribute.key == "wtob");
  CHECK(camera.ranges[1].high == 255);
  const SensorRecord& force = sensor(layup, "force");
  REQUIRE(force.size_functions.size() == 1);
  CHECK(force.size_functions[0].expression_text == "error * 0.5");
  REQUIRE(force.ranges.size() == 1);
  CHECK(force.ranges[0].high == 60);

  const SourceFile pegs_file = fixture("pegs/pegs.itask");
  const InstalledTaskRecord pegs = loaded(parse_installed_task(pegs_file));
  const SensorRecord& tactile = sensor(pegs, "tactile");
  REQUIRE(tactile.size_functions.size() == 2);
  CHECK(tactile.size_functions[1].attribute->key == "angle");
  CHECK(tactile.size_functions[1].expression_text == "error * 0.5");
  CHECK(sensor(pegs, "ircc").ranges.size() == 3);
  CHECK(sensor(pegs, "ircc").ranges[2].low == -128);

  const SourceFile areacam_file = fixture("areacam/areacam.itask");
  const InstalledTaskRecord areacam = loaded(parse_installed_task(areacam_file));
  CHECK(sensor(areacam, "areacam").kind == SensorKind::static_sensor);
  CHECK(sensor(areacam, "areacam").size_functions[0].expression_text == "error / 2");
  CHECK(sensor(areacam, "force").ranges[0].high == 60);
}

TEST_CASE("the project's pegs states give OPEN a real system noise and tolerance in x",
          "[definitions][fixtures]") {
  const SourceFile original_file = fixture("pegs/states");
  const StateFileRecord original = loaded(parse_state_file(original_file));
  const SourceFile own_file = fixture("pegs/pegs.states");
  const StateFileRecord own = loaded(parse_state_file(own_file));
  REQUIRE(own.states.size() == original.states.size());
  for (std::size_t i = 0; i + 1 < own.states.size(); ++i) {
    CHECK(own.states[i].name.spelling == original.states[i].name.spelling);
    CHECK(own.states[i].system_noise.values == original.states[i].system_noise.values);
    CHECK(own.states[i].tolerance.values == original.states[i].tolerance.values);
  }
  const StateRecord& open = own.states.back();
  CHECK(open.name.spelling == "OPEN");
  CHECK(open.system_noise.values[0] > 0);
  CHECK(open.tolerance.values[0] > 0);
}

}  // namespace slp
