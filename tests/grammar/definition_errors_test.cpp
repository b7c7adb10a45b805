// Malformed definition files: each is rejected with one message at the offending item, and a file
// with several errors reports all of them in source order.
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "grammar/definition_parse.hpp"
#include "test_support.hpp"

namespace slp {
namespace {

enum class Format { sensor, actuator, installed_task, states, positions };

// Every diagnostic with its notes (test_support.hpp), and whether a record came out all the same.
template <class Record>
std::string report(const DefinitionResult<Record>& result) {
  std::string out = test::listing_with_notes(result.diagnostics);
  if (result.record) out += "(a record despite the errors)\n";
  return out;
}

std::string rejection(Format format, const std::string& text) {
  const SourceFile file("bad", text);
  switch (format) {
    case Format::sensor:
      return report(parse_sensor_file(file));
    case Format::actuator:
      return report(parse_actuator_file(file));
    case Format::installed_task:
      return report(parse_installed_task(file));
    case Format::states:
      return report(parse_state_file(file));
    case Format::positions:
      return report(parse_positions_file(file));
  }
  return {};
}

struct Case {
  const char* what;
  Format format;
  std::string text;
  std::string expected;  // every diagnostic, as report() writes them
};

// Every rejection, each with all its diagnostics.
std::vector<Case> rejection_cases() {
  const std::string sensor_head = "camera, 83, 10, 1\nbtow\n(1,0,0), (0,0,0)\n";
  const std::string camera_sen = sensor_head + "(0.1,0,0,0,0,0)\n";  // 4 lines
  const std::string camera =
      "camera\ndynamic\n83 10 1\nbtow\n(1,0,0), (0,0,0)\n(0.1,0,0,0,0,0)\n";  // 6 lines
  const std::string areacam = "areacam\nstatic\n100 20 1\nxcofg\n(1,0,0), (0,0,0)\n(0.1,0,0,0,0,0)\n";
  const std::string puma = "puma 80\n0.2 0.01\n0.1 0.005\n";  // 3 lines
  const std::string puma_act = "puma, 80\n.2, .01\n.1, .005\n";
  const std::string identity = "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n";
  const std::string task_head = "1\n" + camera + "1\n" + puma;  // 11 lines: relationships start on line 12
  const std::string unit = "(1,1,1,1,1,1)";
  const std::string state = "START " + unit + "\n" + unit + "\n" + unit + "\n";

  return {
      // sensor files
      {"a sensor file without a name", Format::sensor, "83, 10, 1\nbtow\n(1,0,0), (0,0,0)\n(0.1,0,0,0,0,0)\n",
       "1:1: expected the name of a sensor, found `83`\n"},
      {"a name may not end in `-`", Format::sensor, "camera-, 83, 10, 1\n",
       "1:1: expected the name of a sensor, found `camera-`\n"},
      {"an address that is not a number", Format::sensor,
       "camera, x83, 10, 1\nbtow\n(1,0,0), (0,0,0)\n(0.1,0,0,0,0,0)\n",
       "1:9: expected the bus address of sensor `camera` (a whole number), found `x83`\n"},
      {"an address above 255", Format::sensor,
       "camera, 300, 10, 1\nbtow\n(1,0,0), (0,0,0)\n(0.1,0,0,0,0,0)\n",
       "1:9: the bus address of sensor `camera` is 300, outside 0 to 255\n"},
      {"an attribute count that is not whole", Format::sensor,
       "camera, 83, 10, 1.5\nbtow\n(1,0,0), (0,0,0)\n(0.1,0,0,0,0,0)\n",
       "1:17: expected the attribute count of sensor `camera` (a whole number), found `1.5`\n"},
      {"a header without the attribute count", Format::sensor,
       "camera, 83, 10\nbtow\n(1,0,0), (0,0,0)\n(0.1,0,0,0,0,0)\n",
       "2:1: expected the attribute count of sensor `camera` (a whole number), found `btow`\n"},
      {"more attribute names than the count", Format::sensor,
       "camera, 83, 10, 2\nbtow, wtob, mid\n(1,0,0), (0,0,0)\n(-1,0,0), (0,0,0)\n(0.1,0,0,0,0,0)\n",
       "1:17: sensor `camera` declares 2 attributes but names 3\n"},
      {"fewer corrections than the count", Format::sensor,
       "camera, 83, 10, 2\nbtow, wtob\n(1,0,0), (0,0,0)\n(0.1,0,0,0,0,0)\n",
       "1:17: sensor `camera` declares 2 attributes but gives 1 correction\n"},
      {"a correction without its rotation axis", Format::sensor,
       "camera, 83, 10, 2\nbtow, wtob\n(1,0,0), (0,0,0)\n(-1,0,0)\n(0.1,0,0,0,0,0)\n",
       "4:1: the correction of attribute `wtob` has a translation but no rotation axis: a correction is "
       "`(translation), (rotation axis)`\n"},
      {"a translation with two components", Format::sensor,
       "camera, 83, 10, 1\nbtow\n(1,0), (0,0,0)\n(0.1,0,0,0,0,0)\n",
       "3:1: the translation of the correction of attribute `btow` needs 3 components, this one has 2\n"},
      {"a rotation axis with four components", Format::sensor,
       "camera, 83, 10, 1\nbtow\n(1,0,0), (0,0,0,0)\n(0.1,0,0,0,0,0)\n",
       "3:10: the rotation axis of the correction of attribute `btow` needs 3 components, this one has 4\n"},
      {"a noise vector with five components", Format::sensor, sensor_head + "(0.1,0,0,0,0)\n",
       "4:1: the measurement noise of sensor `camera` needs 6 components, this one has 5\n"},
      {"no noise vector", Format::sensor, sensor_head,
       "3:17: expected the measurement noise of sensor `camera` (6 numbers in parentheses) after its "
       "corrections\n"},
      {"an attribute named twice", Format::sensor,
       "camera, 83, 10, 2\nbtow, BTOW\n(1,0,0), (0,0,0)\n(-1,0,0), (0,0,0)\n(0.1,0,0,0,0,0)\n",
       "2:7: sensor `camera` names attribute `BTOW` twice\n  note 2:1: the first is here\n"},
      {"a letter inside a vector", Format::sensor,
       "camera, 83, 10, 1\nbtow\n(1,0,x), (0,0,0)\n(0.1,0,0,0,0,0)\n", "3:6: expected a number, found `x`\n"},
      {"a semicolon inside a vector", Format::sensor, sensor_head + "(0.1;0,0,0,0,0)\n",
       "4:5: expected `,` or `)`, found `;`\n"},
      {"a number too large for a double", Format::sensor, sensor_head + "(0.1,0,0,0,0,1e999)\n",
       "4:14: the number `1e999` is out of range\n"},
      {"a number too small for a double, as in programs", Format::sensor,
       sensor_head + "(0.1,0,0,0,0,1e-400)\n", "4:14: the number `1e-400` is out of range\n"},
      {"a number too small for a double in a state", Format::states,
       "START (1e-400, 0, 0, 0, 0, 0)\n(0, 0, 0, 0, 0, 0)\n(0, 0, 0, 0, 0, 0)\n",
       "1:8: the number `1e-400` is out of range\n"},
      {"a range of an unknown attribute", Format::sensor, camera_sen + "range btw: 1 to 255\n",
       "5:7: sensor `camera` has no attribute `btw` (its attributes: btow)\n"},
      {"a size function of an unknown attribute", Format::sensor, camera_sen + "size wtob: error\n",
       "5:6: sensor `camera` has no attribute `wtob` (its attributes: btow)\n"},
      {"a range whose low end is above its high end", Format::sensor, camera_sen + "range btow: 255 to 1\n",
       "5:1: the range of attribute `btow` of sensor `camera` is empty: its low end 255 is above its high "
       "end "
       "1\n"},
      {"a range without `to`", Format::sensor, camera_sen + "range btow: 1 255\n",
       "5:15: expected `to` between the two ends of the range, found `255`\n"},
      {"a met line without `:`", Format::sensor, camera_sen + "met btow 0.5\n",
       "5:10: expected `:` after the attribute name, found `0.5`\n"},
      {"a negative met band", Format::sensor, camera_sen + "met btow: -0.5\n",
       "5:1: the `met` band of attribute `btow` of sensor `camera` must not be negative, found -0.5\n"},
      {"more on an extension line", Format::sensor, camera_sen + "met btow: 0.5 extra\n",
       "5:15: expected the end of the line, found `extra`\n"},
      {"a size line without an expression", Format::sensor, camera_sen + "size btow:   # none\n",
       "5:14: expected a size function (an expression in `error`), found `#`\n"},
      {"two sensor-wide size functions", Format::sensor, camera_sen + "size error / 10\nsize error / 5\n",
       "6:1: sensor `camera` has a second sensor-wide size function\n  note 5:1: the first is here\n"},
      {"a range keyword alone on its line", Format::sensor, camera_sen + "range\n",
       "5:6: expected the name of an attribute of sensor `camera`, found the end of the line\n"},
      {"an unknown extension keyword", Format::sensor, camera_sen + "speed btow: 3\n",
       "5:1: expected an extension line (`size`, `range`, `met`, `free`, `gate` or `mask`) or the end of the "
       "file, "
       "found "
       "`speed`\n"},
      {"a free-space reading that is no number", Format::sensor, camera_sen + "free btow: none\n",
       "5:12: expected a number, what the attribute reads in free space, found `none`\n"},
      {"a free-space reading of an unknown attribute", Format::sensor, camera_sen + "free wtob: 0\n",
       "5:6: sensor `camera` has no attribute `wtob` (its attributes: btow)\n"},
      {"two free-space readings of one attribute", Format::sensor,
       camera_sen + "free btow: 0\nfree BTOW: 1\n",
       "6:1: sensor `camera` has a second free-space reading for attribute `BTOW`\n  note 5:1: the first is "
       "here\n"},

      // actuator files
      {"an actuator without its address", Format::actuator, "puma\n.2, .01\n.1, .005\n",
       "2:1: expected the bus address of actuator `puma` (a whole number), found `.2`\n"},
      {"an actuator address above 255", Format::actuator, "puma, 256\n.2, .01\n.1, .005\n",
       "1:7: the bus address of actuator `puma` is 256, outside 0 to 255\n"},
      {"a resolution with a letter", Format::actuator, "puma, 80\n.2x, .01\n.1, .005\n",
       "2:1: expected the translational resolution of actuator `puma` (mm), found `.2x`\n"},
      {"a missing rotational repeatability", Format::actuator, "puma, 80\n.2, .01\n.1\n",
       "3:3: expected the rotational repeatability of actuator `puma` (degrees), found the end of the "
       "file\n"},
      {"a second actuator in an actuator file", Format::actuator, "puma, 80\n.2, .01\n.1, .005\ntable, 82\n",
       "4:1: expected the end of the file after actuator `puma`, found `table`\n"},
      // the reach (docs/definitions.md, "Reach"; issue 23, item 9)
      {"a reach in an axis that is none", Format::actuator, puma_act + "reach w: 0 to 1\n",
       "4:7: the reach of actuator `puma` is given in `x`, `y` or `z`, not `w`\n"},
      {"a reach without its colon", Format::actuator, puma_act + "reach x -800 to 800\n",
       "4:9: expected `:` after the axis of the reach, found `-800`\n"},
      {"a reach without `to`", Format::actuator, puma_act + "reach x: -800 800\n",
       "4:15: expected `to` between the two ends of the reach, found `800`\n"},
      {"a reach with a word for its end", Format::actuator, puma_act + "reach x: -800 to far\n",
       "4:18: expected a number, the high end of the reach (mm), found `far`\n"},
      {"a reach with more on its line", Format::actuator, puma_act + "reach z: 0 to 9 mm\n",
       "4:17: expected the end of the line, found `mm`\n"},
      {"an empty reach", Format::actuator, puma_act + "reach y: 5 to -5\n",
       "4:1: the reach of actuator `puma` in y is empty: its low end 5 is above its high end -5\n"},
      {"a second reach in one axis", Format::actuator,
       puma_act + "reach x: 0 to 1\nREACH X: 0 to 2 # again\n",
       "5:1: actuator `puma` has a second reach in X\n  note 4:1: the first is here\n"},
      {"a reach line in an installed task, then the next actuator and a relationship header",
       Format::installed_task,
       "1\n" + camera + "2\n" + puma + "reach x: -800 to 800\nreach z: 0 to\ntable 82\n0 .1\n0 .01\n" +
           "puma camera\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n",
       "13:14: expected a number, the high end of the reach (mm), found the end of the line\n"},

      // installed tasks
      {"an installed task without the sensor count", Format::installed_task, camera + "1\n" + puma,
       "1:1: expected the number of sensors, found `camera`\n"},
      {"a sensor count above the sensors described", Format::installed_task, "2\n" + camera + "1\n" + puma,
       "1:1: the installed task declares 2 sensors but describes 1\n"},
      {"a sensor count too large for a whole number, shown as written", Format::installed_task,
       "99999999999999999999999\n" + camera + "1\n" + puma,
       "1:1: the installed task declares 99999999999999999999999 sensors but describes 1\n"},
      {"an attribute count too large for a whole number, shown as written", Format::sensor,
       "camera, 83, 10, 99999999999999999999999\nbtow\n(1,0,0), (0,0,0)\n(0.1,0,0,0,0,0)\n",
       "1:17: sensor `camera` declares 99999999999999999999999 attributes but names 1\n"
       "1:17: sensor `camera` declares 99999999999999999999999 attributes but gives 1 correction\n"},
      {"an actuator count above the actuators described", Format::installed_task,
       "1\n" + camera + "2\n" + puma, "8:1: the installed task declares 2 actuators but describes 1\n"},
      {"a negative actuator count", Format::installed_task, "1\n" + camera + "-1\n" + puma,
       "8:1: expected another sensor or the number of actuators, found `-1`\n"},
      {"a misspelt kind word", Format::installed_task,
       "1\ncamera\ndinamic\n83 10 1\nbtow\n(1,0,0), (0,0,0)\n(0.1,0,0,0,0,0)\n1\n" + puma,
       "3:1: expected `static` or `dynamic` for sensor `camera`, found `dinamic`\n"},
      {"a missing kind word", Format::installed_task,
       "1\ncamera\n83 10 1\nbtow\n(1,0,0), (0,0,0)\n(0.1,0,0,0,0,0)\n1\n" + puma,
       "3:1: expected `static` or `dynamic` after sensor `camera`, found `83`\n"},
      {"a sensor described twice", Format::installed_task, "2\n" + camera + camera + "1\n" + puma,
       "8:1: sensor `camera` is described twice\n  note 2:1: the first description is here\n"},
      {"an actuator described twice", Format::installed_task, "1\n" + camera + "2\n" + puma + puma,
       "12:1: actuator `puma` is described twice\n  note 9:1: the first description is here\n"},
      {"an actuator with a sensor's name", Format::installed_task,
       "1\n" + camera + "2\n" + puma + "camera 81\n0.2 0.01\n0.1 0.005\n",
       "12:1: actuator `camera` has the name of a sensor\n  note 2:1: the sensor is described here\n"},
      {"an actuator called world", Format::installed_task,
       "1\n" + camera + "1\nworld 81\n0.2 0.01\n0.1 0.005\n",
       "9:1: an actuator may not be called `world`: relationship headers use it for the world frame\n"},
      {"a relationship with an unknown actuator", Format::installed_task,
       task_head + "pumo camera\n" + identity,
       "12:1: unknown actuator `pumo` in relationship header `pumo camera` (the actuators: puma)\n"},
      {"a relationship with an unknown sensor", Format::installed_task, task_head + "puma camra\n" + identity,
       "12:6: unknown sensor `camra` in relationship header `puma camra` (the sensors: camera)\n"},
      {"a dynamic sensor related to the world", Format::installed_task,
       task_head + "world camera\n" + identity,
       "12:1: sensor `camera` is dynamic: it relates to an actuator (`ACTUATOR camera`), not to `world`\n"},
      {"a static sensor related to an actuator", Format::installed_task,
       "1\n" + areacam + "1\n" + puma + "puma areacam\n" + identity + "world areacam\n" + identity,
       "12:1: sensor `areacam` is static: it relates to the world (`world areacam`), not to an actuator\n"},
      {"a static sensor without its world block", Format::installed_task, "1\n" + areacam + "1\n" + puma,
       "2:1: static sensor `areacam` has no `world areacam` relationship block\n"},
      {"a relationship header with one name", Format::installed_task, task_head + "puma\n" + identity,
       "13:1: expected the name of a sensor after `puma` in a relationship header, found `1`\n"},
      {"a letter in a matrix", Format::installed_task,
       task_head + "puma camera\n1 0 0 0\n0 1 x 0\n0 0 1 0\n0 0 0 1\n",
       "14:5: expected a number for row 2, column 3 of the matrix of `puma camera`, found `x`\n"},
      {"a matrix of 15 numbers", Format::installed_task,
       task_head + "puma camera\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0\n",
       "16:6: expected a number for row 4, column 4 of the matrix of `puma camera`, found the end of the "
       "file\n"},
      {"a matrix of 17 numbers", Format::installed_task, task_head + "puma camera\n" + identity + "1\n",
       "17:1: the matrix of `puma camera` has more than 16 numbers\n"},
      {"two blocks for one pair", Format::installed_task,
       task_head + "puma camera\n" + identity + "puma camera\n" + identity,
       "17:1: a second relationship block for `puma camera`\n  note 12:1: the first is here\n"},
      {"an itask extension line naming an unknown attribute", Format::installed_task,
       "1\n" + camera + "range btw: 1 to 2\n1\n" + puma,
       "8:7: sensor `camera` has no attribute `btw` (its attributes: btow)\n"},
      {"trailing garbage after the relationships", Format::installed_task, task_head + "(1 0 0 0)\n",
       "12:1: expected a relationship block (`ACTUATOR SENSOR` or `world SENSOR`, then 16 numbers), an I/O "
       "line, a compound sensor or the end of the file, found `(`\n"},

      // state files
      {"a departure without parentheses", Format::states, "START 0 0 20 0 0 0\n" + unit + "\n" + unit + "\n",
       "1:7: expected `(` to start the departure vector of state `START`, found `0`\n"},
      {"a departure with five components", Format::states, "START (0,0,20,0,0)\n" + unit + "\n" + unit + "\n",
       "1:7: the departure vector of state `START` needs 6 components, this one has 5\n"},
      {"a tolerance with seven components", Format::states,
       "START " + unit + "\n" + unit + "\n(1,1,1,1,1,1,1)\n",
       "3:1: the tolerance vector of state `START` needs 6 components, this one has 7\n"},
      {"a state without its tolerance", Format::states, "START " + unit + "\n" + unit + "\n",
       "2:14: expected `(` to start the tolerance vector of state `START`, found the end of the file\n"},
      {"a state defined twice, in another case", Format::states,
       state + "start " + unit + "\n" + unit + "\n" + unit,
       "4:1: state `start` is defined twice\n  note 1:1: the first definition is here\n"},
      {"a state name starting with a digit", Format::states,
       "1START " + unit + "\n" + unit + "\n" + unit + "\n",
       "1:1: expected the name of a state, found `1START`\n"},
      {"a doubled comma", Format::states, "START (1,,1,1,1,1,1)\n" + unit + "\n" + unit + "\n",
       "1:10: expected a number, found `,`\n"},

      // positions
      {"coordinates without parentheses", Format::positions, "PEG 300, 0, 0, 0, 0, 0\n",
       "1:5: expected `(` to start the coordinates of `PEG`, found `300`\n"},
      {"coordinates with five components", Format::positions, "PEG (300, 0, 0, 0, 0)\n",
       "1:5: the pose of `PEG` needs 6 components, this one has 5\n"},
      {"a state given coordinates twice", Format::positions, "PEG " + unit + "\npeg " + unit + "\n",
       "2:1: `peg` is given coordinates twice\n  note 1:1: the first is here\n"},
      {"an unclosed vector", Format::positions, "PEG (1,2,3,4,5,6\nHOLE " + unit + "\n",
       "2:1: expected `,`, a number or `)`, found `HOLE`\n"},
  };
}

}  // namespace

TEST_CASE("malformed definition files are rejected with what was expected, where", "[definitions][errors]") {
  const std::vector<Case> cases = rejection_cases();
  REQUIRE(cases.size() >= 30);
  for (const Case& c : cases) {
    INFO(c.what);
    CHECK(rejection(c.format, c.text) == c.expected);
  }
}

TEST_CASE("a state file with several errors reports each, in order", "[definitions][errors]") {
  const std::string text =
      "START ( 0.0 , 0.0 , 20.0 , 0.0 , 0.0 )\n"  // 5 components
      "( 1.0 , 1.0 , 1.0 , 0.0 , 0.0 , 0.0 )\n"
      "( 0.1 , 1.0 , 1.0 , 1.0 , 1.0 , 1.0 )\n"
      "\n"
      "SAFE 0.0\n"  // no `(`: the parser resumes at the next state
      "( 0.0 , 0.0 , 0.0 , 0.0 , 0.0 , 0.0 )\n"
      "( 1.0 , 1.0 , 1.0 , 1.0 , 1.0 , 1.0 )\n"
      "\n"
      "END ( -5.0 , 0.0 , 10.0 , 0.0 , 0.0 , 0.0 )\n"
      "( 1.0 , 1.0 , 1.0 , 0.0 , 0.0 , 0.0 )\n"  // no tolerance: STACK comes too soon
      "STACK ( 0.0 , 0.0 , 50.0 , 0.0 , 0.0 , 0.0 )\n"
      "( 0.0 , 0.0 , 0.0 , 0.0 , 0.0 , 0.0 )\n"
      "( 1.0 , 1.0 , 1.0 , 1.0 , x , 1.0 )\n"           // a letter
      "start ( 0.0 , 0.0 , 20.0 , 0.0 , 0.0 , 0.0 )\n"  // START again
      "( 1.0 , 1.0 , 1.0 , 0.0 , 0.0 , 0.0 )\n"
      "( 0.1 , 1.0 , 1.0 , 1.0 , 1.0 , 1.0 )\n";
  CHECK(rejection(Format::states, text) ==
        "1:7: the departure vector of state `START` needs 6 components, this one has 5\n"
        "5:6: expected `(` to start the departure vector of state `SAFE`, found `0.0`\n"
        "11:1: expected `(` to start the tolerance vector of state `END`, found `STACK`\n"
        "13:27: expected a number, found `x`\n"
        "14:1: state `start` is defined twice\n"
        "  note 1:1: the first definition is here\n");
}

TEST_CASE("an installed task with errors in several sections reports each, in order",
          "[definitions][errors]") {
  const std::string text =
      "3\n"  // three sensors declared, but the broken one makes the count untrustworthy
      "camera\ndynamic\n83 10 x\nbtow\n(1,0,0), (0,0,0)\n(0.1,0,0,0,0,0)\n"  // lines 2-7
      "force\ndinamic\n300 20 1\nangle\n(0,0,0), (1,0,0)\n(0,0,0,1,0,0)\n"   // lines 8-13
      "range angle: 60 to 0\n"                                               // line 14
      "range angle 0 to 60\n"                                                // line 15
      "1\n"                                                                  // line 16
      "puma 80\n0.2 0.01\n0.1\n"                                             // lines 17-19
      "table 82\n0 .1\n0 .01\n"                                              // lines 20-22
      "puma force\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n"                     // lines 23-27
      "pumo force\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n";                    // lines 28-32
  CHECK(rejection(Format::installed_task, text) ==
        "4:7: expected the attribute count of sensor `camera` (a whole number), found `x`\n"
        "9:1: expected `static` or `dynamic` for sensor `force`, found `dinamic`\n"
        "10:1: the bus address of sensor `force` is 300, outside 0 to 255\n"
        "14:1: the range of attribute `angle` of sensor `force` is empty: its low end 60 is above its high "
        "end 0\n"
        "15:13: expected `:` after the attribute name, found `0`\n"
        "20:1: expected the rotational repeatability of actuator `puma` (degrees), found `table`\n"
        "28:1: unknown actuator `pumo` in relationship header `pumo force` (the actuators: puma, table)\n");
}

TEST_CASE("a definition error renders as file:line:col with the line and a caret", "[definitions][errors]") {
  SourceMap sources;
  const SourceFile& sizes =
      sources.add("taskrt", "START (0, 0, 20, 0, 0, 0)\n( 1 , 1 )\n(1, 1, 1, 1, 1, 1)\n");
  const DefinitionResult<StateFileRecord> size_error = parse_state_file(sizes);
  REQUIRE(size_error.diagnostics.size() == 1);
  CHECK(render(size_error.diagnostics[0], sources) ==
        "taskrt:2:1: error: the system noise vector of state `START` needs 6 components, this one has 2\n"
        "( 1 , 1 )\n"
        "^~~~~~~~~\n");

  const SourceFile& cut = sources.add("states", "START (0, 0, 20, 0, 0, 0)\n(1, 1, 1, 0, 0, 0)\n\n");
  const DefinitionResult<StateFileRecord> cut_error = parse_state_file(cut);
  REQUIRE(cut_error.diagnostics.size() == 1);
  CHECK(
      render(cut_error.diagnostics[0], sources) ==
      "states:2:19: error: expected `(` to start the tolerance vector of state `START`, found the end of the "
      "file\n"
      "(1, 1, 1, 0, 0, 0)\n"
      "                  ^\n");
}

}  // namespace slp
