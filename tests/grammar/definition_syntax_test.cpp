// What the definition formats accept beyond the fixtures: the extension lines of files.md,
// comments, free layout, number forms, case-insensitive words; and that the grammar is sound.
#include <array>
#include <string>

#include <catch2/catch.hpp>
#include <tao/pegtl/contrib/analyze.hpp>

#include "grammar/definition_parse.hpp"
#include "grammar/definition_rules.hpp"
#include "test_support.hpp"

namespace slp {
namespace {

const auto report = [](const std::vector<Diagnostic>& diagnostics) { return test::listing(diagnostics); };
template <class Record>
Record accepted(DefinitionResult<Record> result) {
  return test::loaded(std::move(result));
}

using Six = std::array<double, 6>;

const char* const camera_with_extensions =
    "camera, 83 , 10 , 2\n"
    "btow, wtob\n"
    "(1,0,0) , (0,0,0)\n"
    "(-1,0,0) , (0,0,0)\n"
    "(0.1 , 0.0 , 0.0 , 0.0 , 0.0 , 0.0)\n"
    "size error / 10   # 10 pixels per mm\n"
    "range btow: 1 to 255\n"
    "range wtob: 1 to 255\n"
    "met btow: 0.5\n"
    "size wtob: error / 20\n"
    "free wtob: 1\n";

}  // namespace

TEST_CASE("the grammar of every definition format is free of loops without progress", "[definitions]") {
  using namespace definition_grammar;
  CHECK(tao::pegtl::analyze<sensor_file>() == 0);
  CHECK(tao::pegtl::analyze<actuator_file>() == 0);
  CHECK(tao::pegtl::analyze<installed_task_file>() == 0);
  CHECK(tao::pegtl::analyze<state_file>() == 0);
  CHECK(tao::pegtl::analyze<positions_file>() == 0);
}

TEST_CASE("a sensor file's extension lines give size functions, ranges, met bands and free-space readings",
          "[definitions]") {
  const SourceFile file("camera.sen", camera_with_extensions);
  const SensorRecord camera = accepted(parse_sensor_file(file));

  REQUIRE(camera.size_functions.size() == 2);
  const SizeFunctionRecord& wide = camera.size_functions[0];
  CHECK_FALSE(wide.attribute);
  CHECK(wide.expression_text == "error / 10");  // the comment and the blanks before it are not part of it
  CHECK(wide.expression_range.begin.line == 6);
  CHECK(wide.expression_range.begin.column == 6);
  CHECK(wide.expression_range.end.column == 16);
  CHECK(wide.range.begin.column == 1);
  const SizeFunctionRecord& wtob = camera.size_functions[1];
  REQUIRE(wtob.attribute);
  CHECK(wtob.attribute->spelling == "wtob");
  CHECK(wtob.attribute->range.begin.column == 6);
  CHECK(wtob.expression_text == "error / 20");
  CHECK(wtob.expression_range.begin.column == 12);

  REQUIRE(camera.ranges.size() == 2);
  CHECK(camera.ranges[0].attribute.key == "btow");
  CHECK(camera.ranges[0].low == 1);
  CHECK(camera.ranges[0].high == 255);
  CHECK(camera.ranges[0].range.begin.line == 7);
  CHECK(camera.ranges[1].attribute.key == "wtob");

  REQUIRE(camera.met_bands.size() == 1);
  CHECK(camera.met_bands[0].attribute.key == "btow");
  CHECK(camera.met_bands[0].band == 0.5);

  REQUIRE(camera.free_readings.size() == 1);
  CHECK(camera.free_readings[0].attribute.key == "wtob");
  CHECK(camera.free_readings[0].value == 1);
  CHECK(camera.free_readings[0].range.begin.line == 11);
}

TEST_CASE("an installed task carries extension lines after each sensor's noise", "[definitions]") {
  const SourceFile file("itask",
                        "2\n"
                        "camera\n"
                        "dynamic\n"
                        "83 10 2\n"
                        "btow\n"
                        "wtob\n"
                        "(1, 0, 0), (0, 0, 0)\n"
                        "(-1, 0, 0), (0, 0, 0)\n"
                        "(0.1, 0.0, 0.0, 0.0, 0.0, 0.0)\n"
                        "size error / 10\n"
                        "range btow: 1 to 255\n"
                        "range wtob: 1 to 255\n"
                        "force\n"
                        "dynamic\n"
                        "83 20 1\n"
                        "angle\n"
                        "(0, 0, 0), (1, 0, 0)\n"
                        "(0.0, 0.0, 0.0, 1.0, 0.0, 0.0)\n"
                        "size error * 0.5\n"
                        "range angle: 0 to 60\n"
                        "1\n"
                        "puma 80\n"
                        "0.2 0.01\n"
                        "0.1 0.005\n"
                        "puma camera\n"
                        "1 0 0 0\n0 -1 0 0\n0 0 -1 0\n0 0 0 1\n"
                        "puma force\n"
                        "-1 0 0 0\n0 0 -1 0\n0 -1 0 -15\n0 0 0 1\n");
  const InstalledTaskRecord task = accepted(parse_installed_task(file));
  REQUIRE(task.sensors.size() == 2);
  const SensorRecord& camera = task.sensors[0];
  REQUIRE(camera.size_functions.size() == 1);
  CHECK(camera.size_functions[0].expression_text == "error / 10");
  REQUIRE(camera.ranges.size() == 2);
  CHECK(camera.ranges[1].attribute.key == "wtob");
  CHECK(camera.ranges[1].high == 255);
  const SensorRecord& force = task.sensors[1];
  CHECK(force.name.spelling == "force");
  REQUIRE(force.size_functions.size() == 1);
  CHECK(force.size_functions[0].expression_text == "error * 0.5");
  REQUIRE(force.ranges.size() == 1);
  CHECK(force.ranges[0].low == 0);
  CHECK(force.ranges[0].high == 60);
  CHECK(task.relationships[1].matrix[2] == std::array<double, 4>{0, -1, 0, -15});
}

TEST_CASE("a sensor may be called like an extension keyword when its name stands alone on its line",
          "[definitions]") {
  const SourceFile file("itask",
                        "2\n"
                        "camera\ndynamic\n83 10 1\nbtow\n(1, 0, 0), (0, 0, 0)\n(0.1, 0, 0, 0, 0, 0)\n"
                        "size\ndynamic\n84 10 1\nwidth\n(1, 0, 0), (0, 0, 0)\n(0.1, 0, 0, 0, 0, 0)\n"
                        "size error / 2\n"
                        "1\npuma 80\n0.2 0.01\n0.1 0.005\n");
  const InstalledTaskRecord task = accepted(parse_installed_task(file));
  REQUIRE(task.sensors.size() == 2);
  CHECK(task.sensors[0].size_functions.empty());
  CHECK(task.sensors[1].name.spelling == "size");
  REQUIRE(task.sensors[1].size_functions.size() == 1);
  CHECK(task.sensors[1].size_functions[0].expression_text == "error / 2");
}

TEST_CASE("comments, commas, blank lines and CRLF line ends are free between items", "[definitions]") {
  const SourceFile sensor_file("camera.sen",
                               "# the lay-up camera\r\n"
                               "camera 83 10 2   # name, address, activation, count\r\n"
                               "\r\n"
                               "btow wtob\r\n"
                               "(1 0 0) (0,0,0) (-1, 0, 0), (0 , 0 , 0)\r\n"
                               "( 0.1 # x\r\n 0 0 0 0 0 )\r\n"
                               "RANGE btow : 1 TO 255 # edges\r\n");
  const SensorRecord camera = accepted(parse_sensor_file(sensor_file));
  CHECK(camera.attributes.size() == 2);
  CHECK(camera.attributes[1].translation.values == std::array<double, 3>{-1, 0, 0});
  CHECK(camera.noise.values == Six{0.1, 0, 0, 0, 0, 0});
  REQUIRE(camera.ranges.size() == 1);
  CHECK(camera.ranges[0].high == 255);

  const SourceFile states_file("taskrt",
                               "START (0,0,20,0,0,0) (1,1,1,0,0,0) (0.1,1,1,1,1,1), END (-5,0,10,0,0,0)\n"
                               "(1,1,1,0,0,0)\n\n\n(0.1,1,1,1,1,1)");
  const StateFileRecord states = accepted(parse_state_file(states_file));
  REQUIRE(states.states.size() == 2);
  CHECK(states.states[1].departure.values == Six{-5, 0, 10, 0, 0, 0});
}

TEST_CASE("numbers may be written .2, -1.0, 1e-3 and +4", "[definitions]") {
  const SourceFile file("a.pos", "P (.2, -1.0, 1e-3, +4, 2.5E+2, 7.)\n");
  const PositionsFileRecord positions = accepted(parse_positions_file(file));
  CHECK(positions.positions[0].pose.values == Six{0.2, -1.0, 0.001, 4, 250, 7});
}

TEST_CASE("names keep their spelling and get a lower-case key", "[definitions]") {
  const SourceFile file("a.pos", "Peg_Index.2 (1,2,3,4,5,6)\nx-cofg (0,0,0,0,0,0)\n");
  const PositionsFileRecord positions = accepted(parse_positions_file(file));
  CHECK(positions.positions[0].name.spelling == "Peg_Index.2");
  CHECK(positions.positions[0].name.key == "peg_index.2");
  CHECK(positions.positions[0].name.range.end.column == 12);
  CHECK(positions.positions[1].name.key == "x-cofg");
}

TEST_CASE("the static and dynamic words and `world` are case-insensitive", "[definitions]") {
  const SourceFile file("itask",
                        "1\nareacam\nSTATIC\n100 20 1\nxcofg\n(1,0,0), (0,0,0)\n(0.1,0,0,0,0,0)\n0\n"
                        "World areacam\n1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n");
  const InstalledTaskRecord task = accepted(parse_installed_task(file));
  CHECK(task.sensors[0].kind == SensorKind::static_sensor);
  CHECK(task.actuators.empty());
  REQUIRE(task.relationships.size() == 1);
  CHECK(task.relationships[0].to_world);
  CHECK(task.relationships[0].first.spelling == "World");
}

TEST_CASE("empty files are empty state and position files, but not a sensor or actuator", "[definitions]") {
  const SourceFile empty("empty", "  # nothing here\n\n");
  CHECK(accepted(parse_state_file(empty)).states.empty());
  CHECK(accepted(parse_positions_file(empty)).positions.empty());
  CHECK(report(parse_sensor_file(empty).diagnostics) ==
        "1:17: expected the name of a sensor, found the end of the file\n");
  CHECK(report(parse_actuator_file(empty).diagnostics) ==
        "1:17: expected the name of an actuator, found the end of the file\n");
}

}  // namespace slp
