// The devices file (grammar/devices_file.hpp): what a good file sets, and every error of a bad one
// at once, each at its word.
#include <string>

#include <catch2/catch.hpp>

#include "grammar/devices_file.hpp"

namespace slp {
namespace {

DefinitionResult<DevicesFileRecord> parse(const std::string& text) {
  const SourceFile file("cell.devices", text);
  return parse_devices_file(file);
}

// `line:col-col: message` per diagnostic (the range's end column too), `  note line:col: message`.
std::string report(const DefinitionResult<DevicesFileRecord>& result) {
  std::string out;
  for (const Diagnostic& d : result.diagnostics) {
    out += std::to_string(d.range.begin.line) + ":" + std::to_string(d.range.begin.column) + "-" +
           std::to_string(d.range.end.column) + ": " + d.message + "\n";
    for (const Diagnostic& n : d.notes)
      out += "  note " + std::to_string(n.range.begin.line) + ":" + std::to_string(n.range.begin.column) +
             ": " + n.message + "\n";
  }
  return out;
}

TEST_CASE("a devices file sets the domain, partition, network and the time limit of each class",
          "[devices]") {
  const auto result = parse(
      "# the lay-up cell\n"
      "DOMAIN 7   # the plant\n"
      "\n"
      "  partition layup_2.cell-a\n"
      "Network Configured\n"
      "TIME LIMIT READING 0.5 SECONDS\n"
      "time limit command 1\r\n"
      "TIME LIMIT MOTION 20 second\n"
      "TIME LIMIT START 30\n");
  REQUIRE(report(result).empty());
  REQUIRE(result.record);
  const DevicesFileRecord& r = *result.record;
  CHECK(r.domain == 7u);
  CHECK(r.partition == "layup_2.cell-a");
  CHECK(r.loopback == false);
  CHECK(r.reading_s == 0.5);
  CHECK(r.command_s == 1.0);
  CHECK(r.motion_s == 20.0);
  CHECK(r.start_s == 30.0);
}

TEST_CASE("an empty devices file, or one of comments, sets nothing", "[devices]") {
  for (const char* text : {"", "\n\n", "# nothing\n   # at all", "\xEF\xBB\xBF# a byte-order mark\n"}) {
    const auto result = parse(text);
    REQUIRE(result.record);
    CHECK_FALSE(result.record->domain);
    CHECK_FALSE(result.record->partition);
    CHECK_FALSE(result.record->loopback);
    CHECK_FALSE(result.record->reading_s);
  }
  CHECK(parse("NETWORK LOOPBACK").record->loopback == true);  // no line break at the end
  CHECK(parse("DOMAIN 0\n").record->domain == 0u);
  CHECK(parse("DOMAIN 232\n").record->domain == 232u);
  CHECK(parse("TIME LIMIT MOTION 3600\n").record->motion_s == 3600.0);
}

TEST_CASE("every error of a devices file is told at once, at its word", "[devices]") {
  const auto result = parse(
      "DOMIAN 7\n"
      "DOMAIN 233\n"
      "PARTITION a*b\n"
      "NETWORK wifi\n"
      "TIME LIMIT READING 0\n"
      "TIME LIMIT SLEEP 2\n"
      "TIME 2\n"
      "DOMAIN 5\n"
      "DOMAIN 6\n"
      "PARTITION\n"
      "TIME LIMIT MOTION 1 MINUTES\n"
      "NOISE 1\n"
      "TIME LIMIT\n");
  CHECK_FALSE(result.record);
  CHECK(
      report(result) ==
      "1:1-7: unknown setting `DOMIAN` (did you mean `DOMAIN`?); a devices file sets DOMAIN, PARTITION, "
      "NETWORK, TIME LIMIT, SPEED FLOOR and MAXIMUM AGE\n"
      "2:8-11: DOMAIN takes a whole number from 0 to 232, not `233`\n"
      "3:11-14: PARTITION takes a name of at most 64 letters, digits, `_`, `-` and `.`, not `a*b`\n"
      "4:9-13: NETWORK takes LOOPBACK (127.0.0.1 only) or CONFIGURED (Cyclone DDS's own configuration), not "
      "`wifi`\n"
      "5:20-21: TIME LIMIT READING takes seconds above 0 and at most 3600, not `0`\n"
      "6:12-17: TIME LIMIT is for READING, COMMAND, MOTION or START, not `SLEEP`\n"
      "7:6-7: TIME LIMIT, not TIME `2`\n"
      "9:1-7: DOMAIN is set twice\n"
      "  note 8:1: first set here\n"
      "10:10-10: PARTITION needs a name\n"
      "11:21-28: `MINUTES` after TIME LIMIT MOTION: one setting a line\n"
      "12:1-6: unknown setting `NOISE`; a devices file sets DOMAIN, PARTITION, NETWORK, TIME LIMIT, SPEED "
      "FLOOR and MAXIMUM AGE\n"
      "13:11-11: TIME LIMIT needs a command class: READING, COMMAND or MOTION (or START)\n");
}

TEST_CASE("a setting with two letters swapped gets a did-you-mean, however short", "[devices]") {
  CHECK(report(parse("TMIE LIMIT MOTION 5\n")) ==
        "1:1-5: unknown setting `TMIE` (did you mean `TIME LIMIT`?); a devices file sets DOMAIN, PARTITION, "
        "NETWORK, TIME LIMIT, SPEED FLOOR and MAXIMUM AGE\n");
}

TEST_CASE("a time limit given twice names the whole setting, and the first is noted", "[devices]") {
  const auto result = parse("TIME LIMIT READING 1\nTIME LIMIT COMMAND 1\ntime limit reading 2\n");
  CHECK(report(result) == "3:1-19: TIME LIMIT READING is set twice\n  note 1:1: first set here\n");
}

TEST_CASE("a partition is at most 64 characters of letters, digits, `_`, `-` and `.`", "[devices]") {
  CHECK(parse("PARTITION " + std::string(64, 'p') + "\n").record);
  CHECK_FALSE(parse("PARTITION " + std::string(65, 'p') + "\n").record);
  CHECK_FALSE(parse("PARTITION cell?\n").record);  // a DDS wildcard
  CHECK_FALSE(parse("PARTITION c\xC3\xA9ll\n").record);
}

TEST_CASE("a devices file sets a speed floor, a maximum age, and a maximum age per sensor", "[devices]") {
  const auto result = parse(
      "SPEED FLOOR 25 MM PER SECOND\n"
      "maximum age 0.2 seconds\n"
      "MAXIMUM AGE OF force 0.02\n"
      "MAXIMUM AGE OF camera 1 SECOND   # the camera streams slowly\n");
  REQUIRE(report(result).empty());
  REQUIRE(result.record);
  const DevicesFileRecord& r = *result.record;
  CHECK(r.speed_floor == 25.0);
  CHECK(r.max_age_s == 0.2);
  REQUIRE(r.sensor_max_ages.size() == 2);
  CHECK(r.sensor_max_ages[0].sensor == "force");
  CHECK(r.sensor_max_ages[0].seconds == 0.02);
  CHECK(r.sensor_max_ages[0].where.begin.line == 3);
  CHECK(r.sensor_max_ages[0].where.begin.column == 16);
  CHECK(r.sensor_max_ages[1].sensor == "camera");
  CHECK(r.sensor_max_ages[1].seconds == 1.0);
  CHECK(parse("SPEED FLOOR 0.5\n").record->speed_floor == 0.5);
  CHECK(parse("SPEED FLOOR 10 mm/s\n").record->speed_floor == 10.0);
}

TEST_CASE("a bad speed floor or maximum age is an error at its word, all at once", "[devices]") {
  const auto result = parse(
      "SPEED FLOOR 0\n"
      "SPEED 25\n"
      "SPEED FLOOR 25 MM PER HOUR\n"
      "MAXIMUM AGE -1\n"
      "MAXIMUM AGE OF force\n"
      "MAXIMUM AGE OF force 0.1\n"
      "MAXIMUM AGE OF force 0.2\n"
      "MAXIMUM SIZE 2\n"
      "MAXIMUM AGE 0.1\n"
      "MAXIMUM AGE 0.2\n"
      "SPED FLOOR 3\n");
  CHECK_FALSE(result.record);
  CHECK(
      report(result) ==
      "1:13-14: SPEED FLOOR takes mm per second above 0 and at most 100000, not `0`\n"
      "2:7-9: SPEED FLOOR, not SPEED `25`\n"
      "3:16-18: `MM` after SPEED FLOOR: one setting a line\n"
      "4:13-15: MAXIMUM AGE takes seconds above 0 and at most 3600, not `-1`\n"
      "5:21-21: MAXIMUM AGE OF force needs seconds\n"
      "7:16-21: the maximum age of `force` is set twice\n"
      "  note 6:16: first set here\n"
      "8:9-13: MAXIMUM AGE, not MAXIMUM `SIZE`\n"
      "10:1-12: MAXIMUM AGE is set twice\n"
      "  note 9:1: first set here\n"
      "11:1-5: unknown setting `SPED` (did you mean `SPEED FLOOR`?); a devices file sets DOMAIN, PARTITION, "
      "NETWORK, TIME LIMIT, SPEED FLOOR and MAXIMUM AGE\n");
}

}  // namespace
}  // namespace slp
