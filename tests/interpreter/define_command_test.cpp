#include "interpreter/define_command.hpp"

#include <fmt/format.h>

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "../language/scratch.hpp"
#include "grammar/definition_parse.hpp"
#include "interpreter/check_command.hpp"
#include "language/file_io.hpp"
#include "names/names.hpp"

namespace slp {

namespace {

const std::string fixtures = SLP_FIXTURES_DIR;

std::string read(const std::string& path) {
  const FileText text = read_file_text(path);
  REQUIRE(text.text);
  return *text.text;
}

// What a dialogue on `answers` (a script) ends with: the file it wrote, or its error message.
struct Outcome {
  std::string written;
  std::string error;
  std::string transcript;
};

Outcome run_dialogue(DefineKind kind, const std::string& answers, DefineOptions options) {
  std::istringstream in(answers);
  std::ostringstream out;
  std::ostringstream err;
  StreamAnswers source(in, out, "answers", false);
  Dialogue dialogue(source, out);
  Outcome outcome;
  options.kind = kind;
  try {
    switch (kind) {
      case DefineKind::actuator:
        outcome.written = define_actuator(dialogue, options);
        break;
      case DefineKind::sensor:
        outcome.written = define_sensor(dialogue, options);
        break;
      case DefineKind::task:
        outcome.written = define_task(dialogue, options);
        break;
      case DefineKind::states: {
        const StatesDefined defined = define_states(dialogue, options, err);
        outcome.written = defined.file.value_or("");
        break;
      }
      case DefineKind::positions: {
        const PositionsDefined defined = define_positions(dialogue, options, err);
        outcome.written = defined.file.value_or("");
        break;
      }
    }
  } catch (const DialogueEnded& e) {
    outcome.error = e.what();
  } catch (const DefineError& e) {
    outcome.error = e.what();
  }
  outcome.transcript = out.str();
  return outcome;
}

DefineOptions to(const std::string& output) {
  DefineOptions options;
  options.output = output;
  return options;
}

// --- Value-for-value comparison of the records -------------------------------------------------------

void same_values(const std::array<double, 6>& a, const std::array<double, 6>& b) {
  for (std::size_t i = 0; i < 6; ++i) CHECK(a[i] == b[i]);
}
void same_values(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  for (std::size_t i = 0; i < 3; ++i) CHECK(a[i] == b[i]);
}

void same_sensor(const SensorRecord& a, const SensorRecord& b) {
  INFO("sensor " << b.name.spelling);
  CHECK(a.name.key == b.name.key);
  CHECK(a.kind == b.kind);
  CHECK(a.address == b.address);
  CHECK(a.activation == b.activation);
  REQUIRE(a.attributes.size() == b.attributes.size());
  for (std::size_t i = 0; i < a.attributes.size(); ++i) {
    CHECK(a.attributes[i].name.key == b.attributes[i].name.key);
    same_values(a.attributes[i].translation.values, b.attributes[i].translation.values);
    same_values(a.attributes[i].rotation_axis.values, b.attributes[i].rotation_axis.values);
  }
  same_values(a.noise.values, b.noise.values);
  REQUIRE(a.size_functions.size() == b.size_functions.size());
  for (std::size_t i = 0; i < a.size_functions.size(); ++i) {
    CHECK(a.size_functions[i].attribute.has_value() == b.size_functions[i].attribute.has_value());
    if (a.size_functions[i].attribute && b.size_functions[i].attribute)
      CHECK(a.size_functions[i].attribute->key == b.size_functions[i].attribute->key);
    CHECK(a.size_functions[i].expression_text == b.size_functions[i].expression_text);
  }
  REQUIRE(a.ranges.size() == b.ranges.size());
  for (std::size_t i = 0; i < a.ranges.size(); ++i) {
    CHECK(a.ranges[i].attribute.key == b.ranges[i].attribute.key);
    CHECK(a.ranges[i].low == b.ranges[i].low);
    CHECK(a.ranges[i].high == b.ranges[i].high);
  }
  CHECK(a.met_bands.size() == b.met_bands.size());
}

void same_actuator(const ActuatorRecord& a, const ActuatorRecord& b) {
  INFO("actuator " << b.name.spelling);
  CHECK(a.name.key == b.name.key);
  CHECK(a.address == b.address);
  CHECK(a.resolution.translational == b.resolution.translational);
  CHECK(a.resolution.rotational == b.resolution.rotational);
  CHECK(a.repeatability.translational == b.repeatability.translational);
  CHECK(a.repeatability.rotational == b.repeatability.rotational);
}

template <class Record>
Record parsed(DefinitionResult<Record> (*parser)(const SourceFile&), const std::string& path) {
  const SourceFile file(path, read(path));
  DefinitionResult<Record> result = parser(file);
  INFO(path);
  REQUIRE(result.record);
  return std::move(*result.record);
}

void same_task(const std::string& written, const std::string& shipped) {
  const InstalledTaskRecord a = parsed(&parse_installed_task, written);
  const InstalledTaskRecord b = parsed(&parse_installed_task, shipped);
  REQUIRE(a.sensors.size() == b.sensors.size());
  for (std::size_t i = 0; i < a.sensors.size(); ++i) same_sensor(a.sensors[i], b.sensors[i]);
  REQUIRE(a.actuators.size() == b.actuators.size());
  for (std::size_t i = 0; i < a.actuators.size(); ++i) same_actuator(a.actuators[i], b.actuators[i]);
  REQUIRE(a.relationships.size() == b.relationships.size());
  for (const RelationshipRecord& r : b.relationships) {
    INFO("relationship " << r.first.spelling << " " << r.second.spelling);
    const auto found =
        std::find_if(a.relationships.begin(), a.relationships.end(), [&](const RelationshipRecord& w) {
          return w.first.key == r.first.key && w.second.key == r.second.key;
        });
    REQUIRE(found != a.relationships.end());
    for (std::size_t i = 0; i < 4; ++i) {
      for (std::size_t j = 0; j < 4; ++j) CHECK(found->matrix[i][j] == r.matrix[i][j]);
    }
  }
  REQUIRE(a.io_channels.size() == b.io_channels.size());
  for (std::size_t i = 0; i < a.io_channels.size(); ++i) {
    CHECK(a.io_channels[i].output == b.io_channels[i].output);
    CHECK(a.io_channels[i].channel.key == b.io_channels[i].channel.key);
    CHECK(a.io_channels[i].device.key == b.io_channels[i].device.key);
    CHECK(a.io_channels[i].address == b.io_channels[i].address);
    CHECK(a.io_channels[i].bit == b.io_channels[i].bit);
  }
}

// A person who answers the state questions from a state file: `the departure of `START` ...`.
class StateFileAnswers final : public AnswerSource {
 public:
  explicit StateFileAnswers(const std::string& path) : states_(parsed(&parse_state_file, path)) {}
  std::optional<std::string> read(const std::string& prompt) override {
    const std::size_t open = prompt.find('`');
    const std::string name = prompt.substr(open + 1, prompt.find('`', open + 1) - open - 1);
    for (const StateRecord& s : states_.states) {
      if (s.name.key != fold_case(name)) continue;
      const Vector6Record& v = prompt.starts_with("the departure")      ? s.departure
                               : prompt.starts_with("the system noise") ? s.system_noise
                                                                        : s.tolerance;
      return fmt::format("{}", fmt::join(v.values, " "));
    }
    return std::nullopt;
  }
  bool interactive() const override { return false; }
  std::string describe_error(const std::string& reason) const override { return reason; }
  std::string describe_end(const std::string& question) const override { return "no answer to " + question; }

 private:
  StateFileRecord states_;
};

// Defines the states of `program` answering from `shipped`, and compares them value for value.
void states_from(const std::string& program, const std::string& task, const std::string& shipped,
                 const std::string& written) {
  DefineOptions options;
  options.kind = DefineKind::states;
  options.program = program;
  options.definitions.task = task;
  options.definitions.states = written;
  StateFileAnswers answers(shipped);
  std::ostringstream out;
  std::ostringstream err;
  Dialogue dialogue(answers, out);
  const StatesDefined defined = define_states(dialogue, options, err);
  REQUIRE(defined.file == written);
  const StateFileRecord a = parsed(&parse_state_file, written);
  const StateFileRecord b = parsed(&parse_state_file, shipped);
  CHECK(a.states.size() == defined.states.size());
  for (const StateRecord& s : a.states) {
    INFO("state " << s.name.spelling);
    const auto found = std::find_if(b.states.begin(), b.states.end(),
                                    [&](const StateRecord& r) { return r.name.key == s.name.key; });
    REQUIRE(found != b.states.end());
    same_values(s.departure.values, found->departure.values);
    same_values(s.system_noise.values, found->system_noise.values);
    same_values(s.tolerance.values, found->tolerance.values);
  }
  // `slp check` of the program against what was written is clean.
  CheckOptions check;
  check.files = {program};
  check.definitions = options.definitions;
  std::ostringstream check_out;
  std::ostringstream check_err;
  CHECK(run_check(check, check_out, check_err) == 0);
}

const std::string puma_answers = "puma\n80\n.2\n.01\n.1\n.005\n";
const std::string table_answers = "table\n82\n0\n.1\n0\n.01\n";
const std::string camera_answers =
    "camera\n83\n10\n2\nbtow\nwtob\nt\n1,0,0\nt\n-1,0,0\n0.1 0.0 0.0 0.0 0.0 0.0\n";
const std::string layup_force_answers = "force\n83\n20\n1\nangle\nr\n1,0,0\n0.0 0.0 0.0 1.0 0.0 0.0\n";

}  // namespace

TEST_CASE("the lay-up cell's files come out of scripted dialogues, value for value", "[define]") {
  const Scratch scratch("define-layup");
  const std::string f = scratch.folder.string() + "/";
  const std::string layup = fixtures + "/layup/";
  REQUIRE(run_dialogue(DefineKind::actuator, puma_answers, to(f + "puma.act")).error == "");
  REQUIRE(run_dialogue(DefineKind::actuator, table_answers, to(f + "table.act")).error == "");
  REQUIRE(run_dialogue(DefineKind::sensor, camera_answers + "n\n", to(f + "camera.sen")).error == "");
  REQUIRE(run_dialogue(DefineKind::sensor, layup_force_answers + "n\n", to(f + "force.sen")).error == "");
  // The actuators' answers are the shipped files' spellings: the files are the same bytes.
  CHECK(read(f + "puma.act") == read(layup + "puma.act"));
  CHECK(read(f + "table.act") == read(layup + "table.act"));
  CHECK(read(f + "camera.sen") ==
        "camera, 83, 10, 2\nbtow, wtob\n(1, 0, 0), (0, 0, 0)\n(-1, 0, 0), (0, 0, 0)\n(0.1, 0.0, 0.0, 0.0, "
        "0.0, 0.0)\n");
  same_sensor(parsed(&parse_sensor_file, f + "camera.sen"), parsed(&parse_sensor_file, layup + "camera.sen"));
  same_sensor(parsed(&parse_sensor_file, f + "force.sen"), parsed(&parse_sensor_file, layup + "force.sen"));

  const std::string task_answers = fmt::format(
      "{0}camera.sen\ndynamic\n{0}force.sen\n\n\n{0}puma.act\n{0}table.act\n\n"
      "t\n0 0 0\n0 180 180\n"                  // puma camera: a half turn about x
      "n\n"                                    // table camera
      "m\n-1 0 0 0\n0 0 -1 0\n0 -1 0 -15\n\n"  // puma force
      "\n"                                     // table force: none
      "\n"                                     // no I/O lines
      "\n",                                    // no compound lines
      f);
  const Outcome task = run_dialogue(DefineKind::task, task_answers, to(f + "itask"));
  REQUIRE(task.error == "");
  same_task(f + "itask", layup + "itask");

  states_from(SLP_SOURCE_DIR "/programs/layup.slp", layup + "layup.itask", layup + "layup.states",
              f + "layup.states");
}

TEST_CASE("the lay-up cell with its extension lines comes out as layup.itask", "[define]") {
  const Scratch scratch("define-layup-ext");
  const std::string f = scratch.folder.string() + "/";
  REQUIRE(run_dialogue(DefineKind::actuator, puma_answers, to(f + "puma.act")).error == "");
  REQUIRE(run_dialogue(DefineKind::actuator, table_answers, to(f + "table.act")).error == "");
  REQUIRE(run_dialogue(DefineKind::sensor, camera_answers + "y\nerror / 10\n\n1 to 255\n\n\n\n1 to 255\n\n\n",
                       to(f + "camera.sen"))
              .error == "");
  REQUIRE(run_dialogue(DefineKind::sensor, layup_force_answers + "y\nerror * 0.5\n\n0 to 60\n\n\n",
                       to(f + "force.sen"))
              .error == "");
  const std::string task_answers = fmt::format(
      "{0}camera.sen\n\n{0}force.sen\n\n\n{0}puma.act\n{0}table.act\n\n"
      "m\n1 0 0 0\n0 -1 0 0\n0 0 -1 0\n0 0 0 1\n\nm\n-1 0 0 0\n0 0 -1 0\n0 -1 0 -15\n\n\n\n\n",
      f);
  REQUIRE(run_dialogue(DefineKind::task, task_answers, to(f + "itask")).error == "");
  same_task(f + "itask", fixtures + "/layup/layup.itask");
}

TEST_CASE("a compound line is asked after the I/O lines and read as the task would read it", "[define]") {
  // docs/definitions.md, *Compound sensors*: the end of layup_compound.itask, from a dialogue; an
  // unknown part, and a line that is no compound's extension line, end a script's dialogue.
  const Scratch scratch("define-compound");
  const std::string f = scratch.folder.string() + "/";
  const std::string layup = fixtures + "/layup/";
  const auto answers = [&](const std::string& compound) {
    return fmt::format(
        "{0}camera.sen\n\n{0}force.sen\n\n\n{0}puma.act\n{0}table.act\n\n"
        "m\n1 0 0 0\n0 -1 0 0\n0 0 -1 0\n0 0 0 1\n\nm\n-1 0 0 0\n0 0 -1 0\n0 -1 0 -15\n\n\n"
        "\n{1}",  // no I/O lines, then the compound lines
        layup, compound);
  };
  const Outcome unknown =
      run_dialogue(DefineKind::task, answers("compound edges: width = btow OF camra - wtob OF camera\n"),
                   to(f + "unknown.itask"));
  CHECK(unknown.error.find("no sensor `camra`") != std::string::npos);
  const std::string line = "compound edges: width = btow OF camera - wtob OF camera\nt\n1 0 0\n";
  const Outcome free_line =
      run_dialogue(DefineKind::task, answers(line + "free width: 0\n"), to(f + "free.itask"));
  CHECK(free_line.error.find("expected `size`, `range`, `met` or `mask`") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(f + "unknown.itask"));
  const Outcome task =
      run_dialogue(DefineKind::task, answers(line + "size width: error / 20\nrange width: -254 to 254\n\n\n"),
                   to(f + "itask"));
  REQUIRE(task.error == "");
  const std::string text = read(f + "itask");
  const std::string lines =
      "compound edges: width = btow OF camera - wtob OF camera\n(1, 0, 0), (0, 0, 0)\n"
      "size width: error / 20\nrange width: -254 to 254\n";
  REQUIRE(text.size() > lines.size());
  CHECK(text.substr(text.size() - lines.size()) == lines);
}

TEST_CASE("the peg cell's files come out of scripted dialogues, value for value", "[define]") {
  const Scratch scratch("define-pegs");
  const std::string f = scratch.folder.string() + "/";
  const std::string pegs = fixtures + "/pegs/";
  REQUIRE(run_dialogue(DefineKind::actuator, "puma\n80\n.2\n.01\n.1\n.005\n", to(f + "puma.act")).error ==
          "");
  REQUIRE(run_dialogue(DefineKind::actuator, "gripper\n85\n.5\n0\n.1\n0\n", to(f + "gripper.act")).error ==
          "");
  REQUIRE(run_dialogue(
              DefineKind::sensor,
              "ircc\n90\n20\n3\nxerror\nyerror\nzerror\nt\n1 0 0\nt\n0 1 0\nt\n0 0 1\n0.1 0.1 0.1 0 0 0\n"
              "y\nerror / 10\n\n-128 to 127\n\n\n\n-128 to 127\n\n\n\n-128 to 127\n\n\n",
              to(f + "ircc.sen"))
              .error == "");
  REQUIRE(run_dialogue(DefineKind::sensor,
                       "tactile\n95\n10\n2\npressure\nangle\nt\n1 0 0\nr\n1 0 0\n0.5 0 0 1 0 0\n"
                       "y\n\nerror / 10\n0 to 255\n\n\nerror * 0.5\n-60 to 60\n\n\n",
                       to(f + "tactile.sen"))
              .error == "");
  for (const char* device : {"puma.act", "gripper.act"}) {
    same_actuator(parsed(&parse_actuator_file, f + device), parsed(&parse_actuator_file, pegs + device));
  }
  const std::string task_answers = fmt::format(
      "{0}ircc.sen\n\n{0}tactile.sen\n\n\n{0}puma.act\n{0}gripper.act\n\n"
      "t\n\n\n"                                // puma ircc: the identity
      "\n"                                     // gripper ircc: none
      "n\n"                                    // puma tactile: none
      "m\n1 0 0 0\n0 1 0 0\n0 0 1 0\n\n"       // gripper tactile
      "output valve of gripper at 85 bit 0\n"  // the I/O lines, as pegs.itask has them
      "input present of partswitch at 86 bit 0\n\n"
      "\n",  // no compound lines
      f);
  REQUIRE(run_dialogue(DefineKind::task, task_answers, to(f + "itask")).error == "");
  same_task(f + "itask", pegs + "pegs.itask");
  states_from(SLP_SOURCE_DIR "/programs/pegs.slp", pegs + "pegs.itask", pegs + "pegs.states",
              f + "pegs.states");
}

TEST_CASE("the area-camera cell's files come out of scripted dialogues, value for value", "[define]") {
  const Scratch scratch("define-areacam");
  const std::string f = scratch.folder.string() + "/";
  const std::string areacam = fixtures + "/areacam/";
  REQUIRE(run_dialogue(DefineKind::actuator, puma_answers, to(f + "puma.act")).error == "");
  REQUIRE(run_dialogue(DefineKind::sensor,
                       "areacam\n100\n20\n2\nxcofg\nycofg\nt\n1 0 0\nt\n0 1 0\n0.1 0.1 0 0 0 0\n"
                       "y\nerror / 2\n\n1 to 511\n\n\n\n1 to 511\n\n\n",
                       to(f + "areacam.sen"))
              .error == "");
  REQUIRE(run_dialogue(DefineKind::sensor,
                       "force\n84\n10\n1\nangle\nr\n1 0 0\n0 0 0 1 0 0\ny\nerror * 0.5\n\n0 to 60\n\n\n",
                       to(f + "force.sen"))
              .error == "");
  const std::string task_answers = fmt::format(
      "{0}areacam.sen\nstatic\n{0}force.sen\ndynamic\n\n{0}puma.act\n\n"
      "\n\n\n"                            // world areacam: a translation and angles, all zero
      "m\n0 1 0 0\n0 0 1 0\n1 0 0 0\n\n"  // puma force
      "\n"                                // no I/O lines
      "\n",                               // no compound lines
      f);
  REQUIRE(run_dialogue(DefineKind::task, task_answers, to(f + "itask")).error == "");
  same_task(f + "itask", areacam + "areacam.itask");
  const std::string program = scratch.write(
      "areacam.slp", fmt::format("USE TASK \"{}areacam.itask\"\nUSE STATES \"areacam.states\"\n"
                                 "MOVE puma TO start ACHIEVING 256 IN xcofg OF areacam\nMOVE puma TO end\n",
                                 areacam));
  states_from(program, areacam + "areacam.itask", areacam + "taskrt", f + "areacam.states");
}

TEST_CASE("a relationship from a translation and Z-Y-Z angles is written as its matrix", "[define]") {
  const Scratch scratch("define-angles");
  const std::string f = scratch.folder.string() + "/";
  const std::string layup = fixtures + "/layup/";
  const std::string answers =
      fmt::format("{0}camera.sen\n\n\n{0}puma.act\n\nt\n10 -2.5 3\n90 90 0\n\n\n", layup);
  REQUIRE(run_dialogue(DefineKind::task, answers, to(f + "itask")).error == "");
  const std::string text = read(f + "itask");
  // Rz(90) Ry(90): x to z, y to -x... exactly, without residues of cos 90.
  CHECK(text.substr(text.find("puma camera")) ==
        "puma camera\n"
        "     0    -1     0    10\n"
        "     0     0     1  -2.5\n"
        "    -1     0     0     3\n"
        "     0     0     0     1\n");
}

TEST_CASE("nothing is written when the answers end mid-dialogue", "[define]") {
  const Scratch scratch("define-eof");
  const std::string f = scratch.folder.string() + "/";
  const Outcome outcome = run_dialogue(DefineKind::actuator, "puma\n80\n.2\n", to(f + "puma.act"));
  CHECK(outcome.error ==
        "answers:4: error: the answers end before the definition is complete: no answer to \"the rotational "
        "resolution of `puma` (degrees)\"; nothing was written");
  CHECK_FALSE(std::filesystem::exists(f + "puma.act"));
  CHECK(std::filesystem::is_empty(scratch.folder));
}

TEST_CASE("states already in the state file are not asked for again", "[define]") {
  const Scratch scratch("define-states-kept");
  const std::string f = scratch.folder.string() + "/";
  const std::string existing =
      "# kept as it is\nSTART (0, 0, 20, 0, 0, 0)\n(1, 1, 1, 1, 0, 0)\n(0.1, 1, 1, 1, 1, 1)";
  scratch.write("cell.states", existing);
  const std::string program =
      scratch.write("p.slp", fmt::format("USE TASK \"{}/layup/layup.itask\"\nUSE STATES \"cell.states\"\n"
                                         "MOVE puma TO start\nMOVE puma TO Safe\nMOVE puma TO start\n",
                                         fixtures));
  DefineOptions options;
  options.program = program;
  const Outcome outcome = run_dialogue(DefineKind::states, "\n0 0 0 0 0 0\n1 1 1 1 1 1\n", options);
  REQUIRE(outcome.error == "");
  CHECK(outcome.transcript.find("lacks 1 state that") != std::string::npos);
  CHECK(read(f + "cell.states") ==
        existing + "\n\nSafe (0, 0, 0, 0, 0, 0)\n(0, 0, 0, 0, 0, 0)\n(1, 1, 1, 1, 1, 1)\n");
  // Asked again: nothing is missing, nothing is written.
  const Outcome again = run_dialogue(DefineKind::states, "", options);
  CHECK(again.error == "");
  CHECK(again.written == "");
  CHECK(again.transcript.find("every state") == 0);
}

namespace {

struct BadAnswer {
  DefineKind kind;
  std::string answers;  // up to and including the bad one
  std::string message;  // the error's first line, after `answers:LINE:1: error: `
};

}  // namespace

TEST_CASE("bad answers end a script with the definition files' own messages", "[define]") {
  const Scratch scratch("define-bad");
  const std::string f = scratch.folder.string() + "/";
  const std::string layup = fixtures + "/layup/";
  scratch.write("broken.sen", "camera, 83, 10, 2\nbtow\n(1, 0, 0), (0, 0, 0)\n");
  const std::string program = scratch.write(
      "p.slp",
      fmt::format("USE TASK \"{}layup.itask\"\nUSE STATES \"p.states\"\nMOVE puma TO start\n", layup));
  const std::string camera = "camera\n83\n10\n2\nbtow\nwtob\n";
  const std::string task = fmt::format("{0}camera.sen\n\n\n{0}puma.act\n\n", layup);
  const std::vector<BadAnswer> cases = {
      // actuators
      {DefineKind::actuator, "2puma\n", "expected the name of an actuator, found `2puma`"},
      {DefineKind::actuator, "puma arm\n", "expected the name of an actuator, found `puma arm`"},
      {DefineKind::actuator, "world\n",
       "an actuator may not be called `world`: relationship headers use it for the world frame"},
      {DefineKind::actuator, "pum-\n", "expected the name of an actuator, found `pum-`"},
      {DefineKind::actuator, "puma\n300\n", "the bus address of actuator `puma` is 300, outside 0 to 255"},
      {DefineKind::actuator, "puma\n-1\n",
       "expected the bus address of actuator `puma` (a whole number), found `-1`"},
      {DefineKind::actuator, "puma\n8.5\n",
       "expected the bus address of actuator `puma` (a whole number), found `8.5`"},
      {DefineKind::actuator, "puma\n80 81\n", "expected a single whole number, found `80 81`"},
      {DefineKind::actuator, "puma\n80\n-0.2\n",
       "actuator `puma`: translational resolution is -0.2 mm; resolutions cannot be negative"},
      {DefineKind::actuator, "puma\n80\n1e10\n",
       "actuator `puma`: the resolution in translation is 10000000000, beyond the limit of 1e9 in magnitude"},
      {DefineKind::actuator, "puma\n80\n1e-400\n", "the number `1e-400` is out of range"},
      {DefineKind::actuator, "puma\n80\n.2\nabc\n",
       "expected the rotational resolution of actuator `puma` (degrees), found `abc`"},
      {DefineKind::actuator, "puma\n80\n.2\n.01\n1.0x\n",
       "expected the translational repeatability of actuator `puma` (mm), found `1.0x`"},
      {DefineKind::actuator, "puma\n80\n.2\n.01\n.1\n# none\n", "expected a single number, found `# none`"},
      // sensors
      {DefineKind::sensor, "camera\n83\n-3\n",
       "expected the activation number of sensor `camera` (a whole number), found `-3`"},
      {DefineKind::sensor, "camera\n83\n10\n101\n",
       "a sensor defined here has at most 100 attributes, not 101"},
      {DefineKind::sensor, "camera\n83\n10\ntwo\n",
       "expected the attribute count of sensor `camera` (a whole number), found `two`"},
      {DefineKind::sensor, "camera\n83\n10\n2\nbtow\nBTOW\n", "sensor `camera` names attribute `BTOW` twice"},
      {DefineKind::sensor, camera + "q\n", "answer `t`, `r`, `s` or `n`, not `q`"},
      {DefineKind::sensor, camera + "t\n1 1 0\n",
       "the translation direction (1, 1, 0) has length 1.414; it must be a unit vector"},
      {DefineKind::sensor, camera + "t\n1 0\n",
       "the translation of the correction of attribute `btow` needs 3 components, this one has 2"},
      {DefineKind::sensor, camera + "t\n(1 0 0\n",
       "expected numbers, in parentheses or without, found `(1 0 0`"},
      {DefineKind::sensor, camera + "t\n1,,0\n", "expected a number before `,` in `1,,0`"},
      {DefineKind::sensor, camera + "r\n0 0 2\n", "it must be a unit vector"},
      {DefineKind::sensor, camera + "t\n1 0 0\nt\n-1 0 0\n0.1 -0.1 0 0 0 0\n",
       "noise variance of component y is -0.1; a variance cannot be negative"},
      {DefineKind::sensor, camera + "t\n1 0 0\nt\n-1 0 0\n1 2 3\n",
       "the measurement noise of sensor `camera` needs 6 components, this one has 3"},
      {DefineKind::sensor, camera + "t\n1 0 0\nt\n-1 0 0\n0 0 0 0 0 0\nmaybe\n",
       "answer `y` (yes) or `n` (no), not `maybe`"},
      {DefineKind::sensor, camera + "t\n1 0 0\nt\n-1 0 0\n0 0 0 0 0 0\ny\nfoo / 10\n",
       "a size function knows only `error`, not `foo`"},
      {DefineKind::sensor, camera + "t\n1 0 0\nt\n-1 0 0\n0 0 0 0 0 0\ny\nerror / (\n", "expected"},
      {DefineKind::sensor, camera + "t\n1 0 0\nt\n-1 0 0\n0 0 0 0 0 0\ny\n\n\n255 to 1\n", "above"},
      {DefineKind::sensor, camera + "t\n1 0 0\nt\n-1 0 0\n0 0 0 0 0 0\ny\n\n\n1 255\n",
       "expected `to` between the two ends of the range"},
      {DefineKind::sensor, camera + "t\n1 0 0\nt\n-1 0 0\n0 0 0 0 0 0\ny\n\n\n\n-1\n", "negative"},
      {DefineKind::sensor, "l\xC3\xA4nge\n", "expected the name of a sensor, found `l\xC3\xA4nge`"},
      // the installed task
      {DefineKind::task, f + "none.sen\n", "cannot read `" + f + "none.sen`: No such file or directory"},
      {DefineKind::task, f + "broken.sen\n",
       "broken.sen:1:17: sensor `camera` declares 2 attributes but names 1 (and 2 more)"},
      {DefineKind::task, fmt::format("{0}camera.sen\n\n{0}camera.sen\n", layup),
       "sensor `camera` is described twice"},
      {DefineKind::task, fmt::format("{0}camera.sen\nstationary\n", layup),
       "answer `static` or `dynamic`, not `stationary`"},
      {DefineKind::task, task + "m\n1 0 0\n", "expected 4 numbers, found 3"},
      {DefineKind::task, task + "m\n1 0 0 0\n1 0 0 0\n0 0 1 0\n\n", "not orthonormal"},
      {DefineKind::task, task + "m\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 1 1\n",
       "the bottom row is (0, 0, 1, 1); it must be (0, 0, 0, 1)"},
      {DefineKind::task, task + "m\n1 0 0 1e308\n0 1 0 0\n0 0 1 0\n\n",
       "row 1, column 4 of the matrix is 1e+308, beyond the limit of 1e9 in magnitude"},
      {DefineKind::task, task + "t\n0 0 0\n0 90\n", "expected 3 numbers, found 2"},
      {DefineKind::task, task + "x\n", "answer `m`, `t` or `n`, not `x`"},
      // its I/O lines
      {DefineKind::task, task + "n\nvalve of puma at 85 bit 0\n",
       "expected `output` or `input` to start an I/O line, found `valve`"},
      {DefineKind::task, task + "n\noutput valve of puma at 300 bit 0\n",
       "the bus address of output `valve` of `puma` is 300, outside 0 to 255"},
      {DefineKind::task, task + "n\noutput valve of puma at 80\n", "expected `bit`"},
      {DefineKind::task, task + "n\noutput x of puma at 80 bit 0\n", "may not be called `x`"},
      {DefineKind::task, task + "n\noutput valve of camera at 80 bit 0\n", "`camera` is a sensor"},
      {DefineKind::task, task + "n\ninput present of partswitch at 86 bit 0 extra\n",
       "expected the end of the line, found `extra`"},
      {DefineKind::task, task + "n\noutput valve of puma at 80 bit 0\ninput p of puma at 80 bit 0\n",
       "bit 0 at address 80 is used twice"},
      {DefineKind::task, task + "n\npuma camera\n", "expected `output` or `input` to start an I/O line"},
      // states
      {DefineKind::states, "1 2 3\n",
       "the departure vector of state `start` needs 6 components, this one has 3"},
      {DefineKind::states, "\n0 -1 0 0 0 0\n", "cannot be negative"},
      {DefineKind::states, "\n0 0 0 0 0 0\n0 0 -1 0 0 0\n",
       "state `start`: tolerance of component z is -1; a tolerance cannot be negative"},
      {DefineKind::states, "0 0 1e308 0 0 0\n",
       "state `start`: the departure in z is 1e+308, beyond the limit of 1e9 in magnitude"},
  };
  CHECK(cases.size() >= 30);
  for (const BadAnswer& c : cases) {
    INFO(c.answers);
    DefineOptions options;
    if (c.kind == DefineKind::states) {
      options.program = program;
    } else {
      options.output = f + "out";
    }
    const Outcome outcome = run_dialogue(c.kind, c.answers, options);
    const int line = static_cast<int>(std::count(c.answers.begin(), c.answers.end(), '\n'));
    // An empty last answer (a default taken) has no column to point at (issue 24).
    const bool empty_last = c.answers.ends_with("\n\n");
    const std::string prefix =
        empty_last ? fmt::format("answers:{}: error: ", line) : fmt::format("answers:{}:1: error: ", line);
    REQUIRE(outcome.error.starts_with(prefix));
    const std::string message = outcome.error.substr(prefix.size(), outcome.error.find('\n') - prefix.size());
    CHECK_THAT(message, Catch::Contains(c.message));
    CHECK_FALSE(std::filesystem::exists(f + "out"));
    CHECK_FALSE(std::filesystem::exists(f + "p.states"));
  }
}

TEST_CASE("a person's wrong answer is asked again, and the file written after the right one", "[define]") {
  const Scratch scratch("define-person");
  const std::string f = scratch.folder.string() + "/";
  std::istringstream in("puma\n300\n80\n.2\n-1\n.01\n.1\n.005\n");
  std::ostringstream out;
  StreamAnswers person(in, out, "terminal", true);
  Dialogue dialogue(person, out);
  CHECK(define_actuator(dialogue, to(f + "puma.act")) == f + "puma.act");
  CHECK(out.str().find("(0-255): error: the bus address of actuator `puma` is 300, outside 0 to 255\n"
                       "the bus address of `puma` (0-255): ") != std::string::npos);
  CHECK(out.str().find("error: actuator `puma`: rotational resolution is -1 degrees") != std::string::npos);
  CHECK(read(f + "puma.act") == "puma, 80\n.2, .01\n.1, .005\n");
}

TEST_CASE("a file that exists is not written over without --replace", "[define]") {
  const Scratch scratch("define-replace");
  const std::string f = scratch.folder.string() + "/";
  scratch.write("puma.act", "old");
  std::ostringstream out;
  std::ostringstream err;
  DefineOptions options = to(f + "puma.act");
  options.answers = scratch.write("answers", puma_answers);
  CHECK(run_define(options, std::cin, out, err) == 2);
  CHECK(err.str() == "slp define: error: `" + f + "puma.act` exists already (`--replace` writes over it)\n");
  CHECK(read(f + "puma.act") == "old");
  options.replace = true;
  CHECK(run_define(options, std::cin, out, err) == 0);
  CHECK(read(f + "puma.act") == read(fixtures + "/layup/puma.act"));
}

}  // namespace slp

namespace slp {

TEST_CASE("a rotation about a shifted origin and no correction are written as their pairs", "[define]") {
  const Scratch scratch("define-corrections");
  const std::string f = scratch.folder.string() + "/";
  const Outcome outcome =
      run_dialogue(DefineKind::sensor,
                   "wrist\n12\n3\n3\ntilt\nreach\nheat\ns\n0 0 1\n10 0 -2.5\nt\n(0, 1, 0)\nn\n"
                   "1e-3 0 0 0.5 0 0\ny\nerror * 2\n\n-90 to 90\n0.5\n\n\n\n\n\n\n\n\n\n",
                   to(f + "wrist.sen"));
  REQUIRE(outcome.error == "");
  CHECK(read(f + "wrist.sen") ==
        "wrist, 12, 3, 3\n"
        "tilt, reach, heat\n"
        "(10, 0, -2.5), (0, 0, 1)\n"
        "(0, 1, 0), (0, 0, 0)\n"
        "(0, 0, 0), (0, 0, 0)\n"
        "(1e-3, 0, 0, 0.5, 0, 0)\n"
        "size error * 2\n"
        "range tilt: -90 to 90\n"
        "met tilt: 0.5\n");
  // `s` asks for the axis, then for a point on it.
  CHECK(outcome.transcript.find("a point on the axis of `tilt`'s rotation") != std::string::npos);
}

TEST_CASE("a free-space reading is asked for each attribute and written as its `free` line", "[define]") {
  const Scratch scratch("define-free");
  const std::string f = scratch.folder.string() + "/";
  // issue 24: a force sensor touching nothing reads 0, not the middle of its range.
  const Outcome outcome = run_dialogue(DefineKind::sensor,
                                       "torque\n84\n10\n2\npush\ntwist\nt\n0 0 1\nr\n0 0 1\n"
                                       "1 0 0 1 0 0\ny\nerror * 0.5\n\n0 to 255\n\n0\n\n\n\n\n",
                                       to(f + "torque.sen"));
  REQUIRE(outcome.error == "");
  CHECK(read(f + "torque.sen") ==
        "torque, 84, 10, 2\n"
        "push, twist\n"
        "(0, 0, 1), (0, 0, 0)\n"
        "(0, 0, 0), (0, 0, 1)\n"
        "(1, 0, 0, 1, 0, 0)\n"
        "size error * 0.5\n"
        "range push: 0 to 255\n"
        "free push: 0\n");
  // The default is named for what the attribute reads without the line.
  CHECK(outcome.transcript.find("what `push` reads in free space, away from its part (a force sensor "
                                "touching nothing) [the middle of its range]:") != std::string::npos);
  CHECK(outcome.transcript.find("what `twist` reads in free space, away from its part (a force sensor "
                                "touching nothing) [0, as on its part]:") != std::string::npos);
  // The reading is checked as the file's line is: in the range, one number.
  const auto refused = [&](const std::string& free) {
    return run_dialogue(DefineKind::sensor,
                        "torque\n84\n10\n1\npush\nt\n0 0 1\n1 0 0 0 0 0\ny\n\n\n0 to 255\n\n" + free + "\n",
                        to(f + "refused.sen"))
        .error;
  };
  CHECK_THAT(refused("300"), Catch::Contains("the free-space reading 300 is outside its range 0 to 255"));
  CHECK_THAT(refused("0 1"), Catch::Contains("expected a single number, found `0 1`"));
}

}  // namespace slp
