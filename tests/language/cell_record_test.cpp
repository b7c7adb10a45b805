#include "language/cell_record.hpp"

#include <fmt/format.h>
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <sstream>

#include "language/recorded_cell.hpp"
#include "runtime/installed_task.hpp"

namespace slp {

namespace {

CellRecordRead read_text(const std::string& text) {
  static SourceMap sources;  // the diagnostics' ranges name it
  return parse_cell_record(sources.add("r.rec", text));
}

std::string header() {
  return "slp-record 1\nslp \"0.1\"\nprogram \"p.slp\"\nseed 3\ncycles 2\nweighting adaptive\ncell "
         "simulated\n";
}

// What the writer wrote for these exchanges, after its header.
std::string written(const CellRecord& record) {
  std::ostringstream out;
  CellRecordWriter writer(out, record.header);
  writer.begin(record.header.cell);
  for (const RecordedExchange& e : record.exchanges()) {
    if (e.kind == ExchangeKind::reading) writer.write(record.sensor_request(e), record.sensor_reply(e));
    if (e.kind == ExchangeKind::command) writer.write(record.actuator_request(e), record.actuator_reply(e));
    if (e.kind == ExchangeKind::call) writer.write(record.call(e), record.answer(e));
  }
  writer.end();
  return out.str();
}

}  // namespace

TEST_CASE("a record reads back bit for bit what was written", "[cell_record]") {
  CellRecord record;
  record.header.program = "p.slp";
  record.header.seed = 18446744073709551615ULL;
  SensorReply reply;
  reply.count = 3;
  reply.values[0] = 0.1;
  reply.values[1] = -0.0;
  reply.values[2] = 1e-300;
  record.add(SensorRequest{83, 10}, reply);
  SensorReply failed;
  failed.terminator = device_code::sensor_failure;
  record.add(SensorRequest{83, 10}, failed);
  record.add(ActuatorRequest::move_to(80, "START", Pose(450.5, -0.0, 150, 0, 90, 1.0 / 3)), ActuatorReply{});
  record.add(ActuatorRequest::move_by(80, Correction(Vector6{1, 2, 3, 4, 5, 6})),
             ActuatorReply{6, Pose(), 0});
  record.add(ActuatorRequest::report_state(80, "odd \"name\"\\"),
             ActuatorReply{99, Pose(1, 2, 3, 4, 5, 6), 0});
  record.add(ActuatorRequest::read_level(85, 3), ActuatorReply{99, Pose(), 1});
  SimulationAnswer time;
  time.values[0] = 12.5;
  record.add(SimulationCall::time(), time);
  record.add(SimulationCall::working_at("puma", ""), SimulationAnswer{});
  SimulationAnswer odd;
  odd.values[29] = std::numeric_limits<double>::infinity();
  odd.values[3] = std::numeric_limits<double>::quiet_NaN();
  record.add(SimulationCall::true_noise("START", "camera", "puma"), odd);

  const std::string text = format_cell_record(record);
  CHECK(text == written(record));
  const CellRecordRead read = read_text(text);
  REQUIRE(read.diagnostics.empty());
  REQUIRE(read.errors.empty());
  REQUIRE(read.warnings.empty());
  REQUIRE(read.record);
  const CellRecord& back = *read.record;
  CHECK(back.header.seed == 18446744073709551615ULL);
  CHECK(back.complete);
  REQUIRE(back.exchanges().size() == record.exchanges().size());
  CHECK(format_cell_record(back) == text);
  const auto& e = back.exchanges();
  CHECK(back.sensor_reply(e[0]).values[0] == 0.1);
  CHECK(std::signbit(back.sensor_reply(e[0]).values[1]));
  CHECK(back.sensor_reply(e[0]).values[2] == 1e-300);
  CHECK(back.sensor_reply(e[1]).terminator == device_code::sensor_failure);
  CHECK(back.sensor_reply(e[1]).count == 0);
  CHECK(back.actuator_request(e[2]).pose == Pose(450.5, -0.0, 150, 0, 90, 1.0 / 3));
  CHECK(back.actuator_request(e[2]).state == "START");
  CHECK(back.actuator_reply(e[3]).code == 6);
  CHECK(back.actuator_request(e[4]).state == "odd \"name\"\\");
  CHECK(back.actuator_reply(e[4]).pose == Pose(1, 2, 3, 4, 5, 6));
  CHECK(back.actuator_request(e[5]).channel == 3);
  CHECK(back.actuator_reply(e[5]).level == 1);
  CHECK(back.answer(e[6]).values[0] == 12.5);
  CHECK(back.call(e[7]).names[0] == "puma");
  CHECK(back.call(e[7]).names[1].empty());
  CHECK(std::isnan(back.answer(e[8]).values[3]));
  CHECK(back.answer(e[8]).values[29] == std::numeric_limits<double>::infinity());
  // Each request is the one it holds, bit for bit; another is not.
  CHECK(
      back.same_request(e[2], ActuatorRequest::move_to(80, "START", Pose(450.5, -0.0, 150, 0, 90, 1.0 / 3))));
  CHECK_FALSE(
      back.same_request(e[2], ActuatorRequest::move_to(80, "START", Pose(450.5, 0.0, 150, 0, 90, 1.0 / 3))));
  CHECK_FALSE(
      back.same_request(e[2], ActuatorRequest::move_to(80, "END", Pose(450.5, -0.0, 150, 0, 90, 1.0 / 3))));
  CHECK_FALSE(back.same_request(e[0], SensorRequest{83, 11}));
  CHECK(back.same_request(e[7], SimulationCall::working_at("puma", "")));
  CHECK_FALSE(back.same_request(e[7], SimulationCall::working_at("puma", "START")));
}

TEST_CASE("a record's exchanges are frames: whole numbers short, the rest every bit", "[cell_record]") {
  CellRecord record;
  record.add(ActuatorRequest::set_speed(80, 50), ActuatorReply{});
  SimulationAnswer time;
  time.values[0] = 0.5;
  record.add(SimulationCall::time(), time);
  const std::string text = format_cell_record(record);
  const std::string frames = text.substr(text.find("exchanges\n") + 10);
  // `c`, address 80, command 1, one number 50 (zigzag 100, even: 200 = 0xc8 0x01), the reply's
  // one number 99 (zigzag 198, even: 396 = 0x8c 0x03); `s`, operation 18, no names, no numbers, the
  // answer's one number 0.5 as a double (1, then its eight bytes); the end, 2 exchanges.
  CHECK(frames == std::string("c\x50\x01\x01\xc8\x01\x01\x8c\x03"
                              "s\x12\x00\x00\x01\x01\x00\x00\x00\x00\x00\x00\xe0\x3f"
                              "E\x02",
                              25));
}

TEST_CASE("a damaged record is refused at its line and column, or its byte", "[cell_record]") {
  const auto error = [](const std::string& text) {
    const CellRecordRead read = read_text(text);
    REQUIRE_FALSE(read.record);
    if (!read.errors.empty()) return read.errors.front();
    REQUIRE(!read.diagnostics.empty());
    const Diagnostic& d = read.diagnostics.back();
    return std::to_string(d.range.begin.line) + ":" + std::to_string(d.range.begin.column) + ": " + d.message;
  };
  CHECK(error("slp-record 1\ncell maybe\n") == "2:6: the cell is `simulated`, `real` or `none`, not `maybe`");
  CHECK(error("SLP-RECORD 1\n").find("1:1: not an slp record") == 0);
  CHECK(error("slp-record 3\n") ==
        "1:12: the record's format version is 3; this slp reads version 1 (a newer slp wrote it)");
  CHECK(error("slp-record 1\nseed -1\n") ==
        "2:6: expected the seed, a whole number from 0 to 18446744073709551615, found `-1`");
  CHECK(error("slp-record 1\nprogram \"p.slp\ncell simulated\n") == "2:9: the name has no closing quote");
  CHECK(error("slp-record 1\nsomething\n").find("2:1: unknown header line `something`") == 0);
  CHECK(error("slp-record 1\nexchanges\n") ==
        "2:1: the header has no `cell` line before its `exchanges` line");
  CHECK(error("slp-record 1\ncell simulated\n").find("3:1: the record ends in its header") == 0);
  CHECK(error("") == "1:1: the record is empty: no `slp-record 1` line");
  const std::string head = header() + "exchanges\n";
  const std::size_t at = head.size();
  CHECK(error(head + "x") ==
        fmt::format("r.rec: error: byte {} (exchange 1): an exchange begins with byte 0x78, not "
                    "`r` (a reading), `c` (a command), `s` (a call of the simulator) or `E` "
                    "(the end)",
                    at));
  CHECK(
      error(head + std::string("r\x90\x02", 3)) ==
      fmt::format("r.rec: error: byte {} (exchange 1): the sensor's address is 272, more than 255", at + 1));
  CHECK(error(head + std::string("r\x53\x0a\x13", 4)) ==
        fmt::format(
            "r.rec: error: byte {} (exchange 1): the count of the numbers of a sensor's reply is 19, more "
            "than 18",
            at + 3));
  CHECK(error(head + std::string("r\x53\x0a\x01\x03", 5)) ==
        fmt::format(
            "r.rec: error: byte {} (exchange 1): a number begins with 3: neither a whole number (even) nor a "
            "double (1)",
            at + 4));
  CHECK(
      error(head + std::string("r\x53\x0a\x00"
                               "E\x02",
                               6)) ==
      fmt::format("r.rec: error: byte {} (exchange 2): the end says the record holds 2 exchanges, but 1 come "
                  "before it: the record is damaged",
                  at + 4));
  CHECK(error(head + std::string("E\x00!", 3)) ==
        fmt::format("r.rec: error: byte {} (exchange 1): 1 bytes follow the record's end", at + 2));
}

TEST_CASE("a record cut short is read up to its last whole exchange, with a warning", "[cell_record]") {
  const std::string head = header() + "exchanges\n";
  const CellRecordRead read = read_text(head + std::string("r\x53\x0a\x00r\x53\x0a\x03\xc6", 9));
  REQUIRE(read.record);
  CHECK_FALSE(read.record->complete);
  CHECK(read.record->exchanges().size() == 1);
  REQUIRE(read.warnings.size() == 1);
  CHECK(read.warnings[0] ==
        fmt::format(
            "r.rec: warning: the record is cut short in its exchange 2 at byte {} (the run that wrote it "
            "was stopped as it wrote): its 1 whole exchanges are replayed, and the replay stops where they "
            "end",
            head.size() + 4));
  const CellRecordRead no_end = read_text(head + std::string("r\x53\x0a\x00", 4));
  REQUIRE(no_end.record);
  REQUIRE(no_end.warnings.size() == 1);
  CHECK(no_end.warnings[0].find(
            "r.rec: warning: the record has no end (the run that wrote it did not finish)") == 0);
}

TEST_CASE("an exact replay serves the record in order and departs at the first other request",
          "[cell_record]") {
  auto record = std::make_shared<CellRecord>();
  SensorReply reading;
  reading.count = 1;
  reading.values[0] = 7.25;
  record->add(SensorRequest{83, 10}, reading, 9);
  record->add(ActuatorRequest::set_speed(80, 50), ActuatorReply{}, 10);
  const InstalledTask task;
  ReplayCell replay(record, "r.rec", ReplayMatch::exact, task);
  CHECK(replay.read(SensorRequest{83, 10}).values[0] == 7.25);
  try {
    replay.command(ActuatorRequest::set_speed(80, 60));
    FAIL("no departure");
  } catch (const ReplayError& e) {
    CHECK(
        std::string(e.what()) ==
        "the replay departs from the record: the run asks ? (address 80): 1 (set speed) 60, where the record "
        "(r.rec, exchange 2 at byte 10) holds ? (address 80): 1 (set speed) 50; the record answers only the "
        "requests of the run "
        "that wrote it, in its order (`--replay-match readings` serves the readings alone)");
  }
  // Departed: the halts are acknowledged, nothing else is served.
  CHECK(replay.command(ActuatorRequest::simple(80, ActuatorCommand::halt)).code == device_success);
  CHECK_THROWS_AS(replay.read(SensorRequest{83, 10}), ReplayError);
}

TEST_CASE("a readings replay serves each sensor in order within a stretch", "[cell_record]") {
  auto record = std::make_shared<CellRecord>();
  SensorReply a, b, c;
  a.count = b.count = c.count = 1;
  a.values[0] = 1;
  b.values[0] = 2;
  c.values[0] = 3;
  record->add(ActuatorRequest::move_to(80, "START", Pose()), ActuatorReply{}, 1);
  record->add(SensorRequest{83, 10}, a, 2);
  record->add(SensorRequest{84, 1}, b, 3);
  record->add(SensorRequest{83, 10}, b, 4);
  record->add(ActuatorRequest::move_to(80, "END", Pose()), ActuatorReply{}, 5);
  record->add(SensorRequest{83, 10}, c, 6);
  const InstalledTask task;
  ReplayCell replay(record, "r.rec", ReplayMatch::readings, task);
  CHECK(replay.simulation() == nullptr);
  // Another target than recorded: a motion to the same state is acknowledged all the same.
  CHECK(replay.command(ActuatorRequest::move_to(80, "START", Pose(1, 2, 3, 0, 0, 0))).code == device_success);
  CHECK(replay.read(SensorRequest{83, 10}).values[0] == 1);
  CHECK(replay.read(SensorRequest{83, 10}).values[0] == 2);  // past the other sensor's
  CHECK(replay.command(ActuatorRequest::move_by(80, Correction(Vector6{9, 9, 9, 0, 0, 0}))).code ==
        device_success);
  CHECK_THROWS_WITH(
      replay.read(SensorRequest{83, 10}),
      Catch::Contains("holds no further one before its next move to a state (r.rec, exchange 5 at byte 5)"));
}

TEST_CASE("a readings replay goes on to the record's next move to the state", "[cell_record]") {
  auto record = std::make_shared<CellRecord>();
  SensorReply a, c;
  a.count = c.count = 1;
  a.values[0] = 1;
  c.values[0] = 3;
  record->add(ActuatorRequest::move_to(80, "START", Pose()), ActuatorReply{}, 1);
  record->add(SensorRequest{83, 10}, a, 2);
  record->add(ActuatorRequest::move_to(80, "END", Pose()), ActuatorReply{}, 3);
  record->add(SensorRequest{83, 10}, c, 4);
  const InstalledTask task;
  ReplayCell replay(record, "r.rec", ReplayMatch::readings, task);
  // The run skips START: its move to END finds the record's, and reads what was read there.
  replay.command(ActuatorRequest::move_to(80, "END", Pose()));
  CHECK(replay.read(SensorRequest{83, 10}).values[0] == 3);
  CHECK_THROWS_WITH(replay.command(ActuatorRequest::move_to(80, "START", Pose())),
                    Catch::Contains("holds no further move of `?` to START"));
}

}  // namespace slp
