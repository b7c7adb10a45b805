// The I/O lines of an installed task (docs/definitions.md, "Digital I/O"): what they give, and
// every error positioned, all of a file in one go.
#include <string>

#include <catch2/catch.hpp>

#include "grammar/definition_parse.hpp"
#include "test_support.hpp"

namespace slp {
namespace {

// A cell of one dynamic sensor `ircc` on actuator `puma`, and `gripper`; 15 lines.
const std::string cell_head =
    "1\nircc\ndynamic\n90 20 1\nzerror\n(0,0,1), (0,0,0)\n(0,0,0.1,0,0,0)\n2\npuma 80\n0.2 0.01\n0.1 0.005\n"
    "gripper 85\n0.5 0\n0.1 0\n"
    "puma ircc 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n";

std::string report(const DefinitionResult<InstalledTaskRecord>& result) {
  return test::listing_with_notes(result.diagnostics);
}

DefinitionResult<InstalledTaskRecord> parse(const std::string& text) {
  return parse_installed_task(SourceFile("itask", text));
}

TEST_CASE("I/O lines give channels with their device, address and bit, in any case") {
  const auto result = parse(cell_head +
                            "OUTPUT valve OF gripper AT 85 BIT 0   # the gripper's valve\n"
                            "input present of partswitch at 86 bit 3\n");
  REQUIRE(report(result).empty());
  REQUIRE(result.record);
  const auto& io = result.record->io_channels;
  REQUIRE(io.size() == 2);
  CHECK(io[0].output);
  CHECK(io[0].channel.spelling == "valve");
  CHECK(io[0].device.key == "gripper");
  CHECK(io[0].address == 85);
  CHECK(io[0].bit == 0);
  CHECK(io[0].range.begin.line == 16);
  CHECK_FALSE(io[1].output);
  CHECK(io[1].channel.key == "present");
  CHECK(io[1].device.spelling == "partswitch");
  CHECK(io[1].address == 86);
  CHECK(io[1].bit == 3);
  CHECK(io[1].address_range.begin.column == 32);
}

TEST_CASE("I/O lines may stand between relationship blocks") {
  const auto result = parse(
      "1\nircc\ndynamic\n90 20 1\nzerror\n(0,0,1), (0,0,0)\n(0,0,0.1,0,0,0)\n1\npuma 80\n0.2 0.01\n0.1 "
      "0.005\n"
      "input present of partswitch at 86 bit 0\n"
      "puma ircc 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n");
  REQUIRE(report(result).empty());
  CHECK(result.record->io_channels.size() == 1);
  CHECK(result.record->relationships.size() == 1);
}

TEST_CASE("An installed task without I/O lines has no channels") {
  const auto result = parse(cell_head);
  REQUIRE(result.record);
  CHECK(result.record->io_channels.empty());
}

TEST_CASE("Syntax errors of I/O lines are positioned and the parser goes on at the next line") {
  const auto result = parse(cell_head +
                            "output valve gripper at 85 bit 0\n"             // 16: no `of`
                            "input present of partswitch 86 bit 0\n"         // 17: no `at`
                            "input present of partswitch at x bit 0\n"       // 18: no address
                            "output valve of gripper at 85 0\n"              // 19: no `bit`
                            "output valve of gripper at 85 bit -1\n"         // 20: a sign
                            "output valve of gripper at 85 bit 0 extra\n");  // 21
  CHECK(report(result) ==
        "16:14: expected `of` and the device after output `valve`, found `gripper`\n"
        "17:29: expected `at` and the bus address of input `present` of `partswitch`, found `86`\n"
        "18:32: expected the bus address of input `present` of `partswitch` (a whole number), found `x`\n"
        "19:31: expected `bit` and the bit of output `valve` of `gripper` on its slave, found `0`\n"
        "20:35: expected the bit of output `valve` of `gripper` on its slave (a whole number), found `-1`\n"
        "21:37: expected the end of the line, found `extra`\n");
  CHECK_FALSE(result.record);
}

TEST_CASE("I/O lines: a sensor as device, twice a channel, twice a bit, out of range, a pose name") {
  const auto result = parse(cell_head +
                            "input contact of ircc at 86 bit 0\n"           // 16
                            "output valve of gripper at 85 bit 0\n"         // 17
                            "output VALVE of gripper at 85 bit 1\n"         // 18
                            "input present of partswitch at 85 bit 0\n"     // 19
                            "input present2 of partswitch at 256 bit 0\n"   // 20
                            "input present3 of partswitch at 86 bit 300\n"  // 21
                            "output x of puma at 80 bit 0\n");              // 22
  CHECK(report(result) ==
        "16:18: `ircc` is a sensor: the device of input `contact` of `ircc` is an I/O device or an actuator\n"
        "  note 2:1: the sensor is described here\n"
        "18:8: `gripper` has a second channel named `VALVE`\n"
        "  note 17:8: the first is here\n"
        "19:39: bit 0 at address 85 is used twice: input `present` of `partswitch` shares it\n"
        "  note 17:35: the first channel on it is here\n"
        "20:33: the bus address of input `present2` of `partswitch` is 256, outside 0 to 255\n"
        "21:40: the bit of input `present3` of `partswitch` is 300, outside 0 to 255\n"
        "22:8: a channel of actuator `puma` may not be called `x`: `x OF puma` is a component of its pose\n");
}

TEST_CASE("A relationship block whose actuator is called `output` is still a block") {
  const auto result = parse(
      "1\nircc\ndynamic\n90 20 1\nzerror\n(0,0,1), (0,0,0)\n(0,0,0.1,0,0,0)\n1\noutput 80\n0.2 0.01\n0.1 "
      "0.005\n"
      "output ircc\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n");
  REQUIRE(report(result).empty());
  CHECK(result.record->relationships.size() == 1);
  CHECK(result.record->io_channels.empty());
}

}  // namespace
}  // namespace slp
