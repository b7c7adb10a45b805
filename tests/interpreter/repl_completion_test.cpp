#include "interpreter/repl_completion.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "grammar/parse.hpp"
#include "interpreter/repl_commands.hpp"

namespace slp {

namespace {

using Words = std::vector<std::string>;

// The names of the lay-up cell (definitions/layup), as its files spell them.
SessionNames layup_names() {
  SessionNames names;
  names.actuators = {"puma", "table"};
  names.sensors = {"camera", "force"};
  names.attributes = {"btow", "wtob", "angle"};
  names.states = {"STACK", "SAFE", "START", "END"};
  names.variables = {"count", "cycle"};
  names.tasks = {"pick"};
  names.sensor_attributes = {{"btow", "wtob"}, {"angle"}};
  return names;
}

}  // namespace

TEST_CASE("names complete from any prefix, ignoring case, in their own spelling", "[repl_completion]") {
  const Words names = layup_names().all();
  CHECK(completion_candidates("pu", names) == Words{"puma"});
  CHECK(completion_candidates("PU", names) == Words{"puma"});
  CHECK(completion_candidates("ca", names) == Words{"camera"});
  CHECK(completion_candidates("sta", names) == Words{"STACK", "START", "states"});
  CHECK(completion_candidates("STA", names) == Words{"STACK", "START", "STATES"});
  CHECK(completion_candidates("Sa", names) == Words{"SAFE", "SAFETY"});
  CHECK(completion_candidates("wt", names) == Words{"wtob"});
  CHECK(completion_candidates("cou", names) == Words{"count"});
  CHECK(completion_candidates("pic", names) == Words{"pick"});
  CHECK(completion_candidates("zz", names).empty());
}

TEST_CASE("keywords complete in the case they are typed in", "[repl_completion]") {
  const Words none;
  CHECK(completion_candidates("MO", none) == Words{"MOVE"});
  CHECK(completion_candidates("Mo", none) == Words{"MOVE"});
  CHECK(completion_candidates("mo", none) == Words{"move"});
  CHECK(completion_candidates("feed", none) == Words{"feed-forward"});
  CHECK(completion_candidates("ACH", none) == Words{"ACHIEVING"});
  CHECK(completion_candidates("INDEX", none) == Words{"INDEX", "INDEXED", "INDEXING"});
  CHECK(completion_candidates("sq", none) == Words{"sqrt"});  // the functions too
}

TEST_CASE("candidates are sorted ignoring case and each word comes once", "[repl_completion]") {
  const Words names = layup_names().all();
  // Keywords and names together, in one order; the state END wins over the keyword it spells.
  CHECK(completion_candidates("E", names) == Words{"ELSE", "EMERGENCY", "END", "ERROR"});
  CHECK(completion_candidates("en", names) == Words{"END"});
  CHECK(completion_candidates("ST", names) ==
        Words{"STACK", "START", "STATES", "STEP", "STEPS", "STOP", "STRAIGHT"});
  CHECK(completion_candidates("ta", names) == Words{"table", "task"});
  CHECK(completion_candidates("ta", {"Table", "table"}) == Words{"Table", "task"});
  const Words all = completion_candidates("", names);
  CHECK(all.size() == language_keywords().size() + names.size() - 1);  // END once
  CHECK(std::is_sorted(all.begin(), all.end(), [](const std::string& a, const std::string& b) {
    std::string la = a, lb = b;
    for (char& c : la) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    for (char& c : lb) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return la < lb;
  }));
}

TEST_CASE("the keyword list holds every reserved keyword of the grammar", "[repl_completion]") {
  // Not every keyword is reserved (`SPEED`, `NOISE` ... are free for variables), but the reserved
  // ones and the functions must all be offered.
  int reserved = 0;
  for (const std::string_view keyword : language_keywords()) {
    std::string key(keyword);
    for (char& c : key) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (is_keyword(key)) ++reserved;
  }
  for (const char* word : {"move", "achieving", "feed-forward", "end", "task", "abs", "round", "with"}) {
    INFO(word);
    CHECK(is_keyword(word));
  }
  for (const char* word : {"until", "try", "retry", "raise", "safety", "when"}) {
    INFO(word);
    CHECK(is_keyword(word));
  }
  for (const char* word : {"search", "within", "local"}) {
    INFO(word);
    CHECK(is_keyword(word));
  }
  CHECK(reserved == 58);  // grammar/program_rules.hpp reserved_keywords (52) and the 6 functions
}

TEST_CASE("the word typed becomes what all candidates share, ignoring case", "[repl_completion]") {
  CHECK(common_completion("pu", {"puma"}) == "puma");
  CHECK(common_completion("en", {"END"}) == "END");
  CHECK(common_completion("s", {"STACK", "START", "states"}) == "STA");
  CHECK(common_completion("st", {"STACK", "START", "states"}) == "STA");
  CHECK(common_completion("sta", {"STACK", "START", "states"}) == "sta");  // nothing more to add
  CHECK(common_completion("ind", {"INDEX", "INDEXED", "INDEXING"}) == "INDEX");
  CHECK(common_completion("x", {}) == "x");
  CHECK(common_completion(":s", {":states", ":sensors"}) == ":s");
}

TEST_CASE("a line completes statements, commands, files and pairs", "[repl_completion]") {
  const SessionNames names = layup_names();
  CHECK(complete_line("MOVE ", "pu", names).candidates == Words{"puma"});
  CHECK(complete_line("", "MO", names).candidates == Words{"MOVE"});
  CHECK(complete_line("MOVE puma TO ", "s", names).candidates == Words{"SAFE", "STACK", "START"});
  // `:` commands at the start of a line.
  CHECK(complete_line("", ":", names).candidates.size() == repl_commands().size());
  CHECK(complete_line("", ":s", names).candidates == Words{":states", ":sensors"});
  CHECK(complete_line("  ", ":Q", names).candidates == Words{":quit"});
  // `:pair STATE SENSOR`: states, then sensors, then nothing.
  CHECK(complete_line(":pair ", "st", names).candidates == Words{"STACK", "START"});
  CHECK(complete_line(":pa ", "", names).candidates == Words{"END", "SAFE", "STACK", "START"});
  CHECK(complete_line(":pair START ", "f", names).candidates == Words{"force"});
  CHECK(complete_line(":pair START force ", "", names).candidates.empty());
  // `:load FILE` and strings complete file names (libedit's own completion).
  CHECK(complete_line(":load ", "../de", names).file_names);
  CHECK(complete_line(":load programs/", "la", names).file_names);  // `/` breaks words
  CHECK_FALSE(complete_line(":load programs/a.slp ", "", names).file_names);
  CHECK_FALSE(complete_line(":load a.slp ", "", names).file_names);
  CHECK(complete_line("USE TASK \"", "../defs", names).file_names);
  CHECK(complete_line("PRINT \"a \\\" b", "c", names).file_names);
  CHECK_FALSE(complete_line("PRINT \"a\", ", "pu", names).file_names);
  CHECK(complete_line("PRINT \"a\", ", "pu", names).candidates == Words{"puma"});
  // Nothing in a comment, or after an unknown command.
  CHECK(complete_line("PRINT 1 # ", "pu", names).candidates.empty());
  CHECK(complete_line(":frobnicate ", "pu", names).candidates.empty());
  CHECK_FALSE(complete_line(":states ", "", names).file_names);
}

TEST_CASE("completion offers what the words before it want", "[repl_completion]") {
  const SessionNames names = layup_names();
  const auto offered = [&](std::string_view before, std::string_view word, std::string_view after = {}) {
    return complete_line(before, word, names, after).candidates;
  };
  // A statement starts with a statement keyword, in the case typed.
  CHECK(offered("", "s") == Words{"safety", "search", "sensor", "set", "shift", "simulate"});
  CHECK(offered("", "R") == Words{"RAISE", "REPEAT", "RETRY"});
  // Guarded motion and error recovery (issue 14): the fault kinds after ON, MOST after RETRY AT,
  // an actuator's pose after a component, the attributes of SIMULATE CONTACT.
  CHECK(offered("ON ", "") ==
        Words{"ANY", "CONFLICT", "DEVICE", "GUARD", "READING", "SAFETY", "SEARCH", "SERVO", "TIMEOUT"});
  CHECK(offered("ON GUARD, ", "s") == Words{"safety", "search", "servo"});
  // SEARCH (language.md): the actuator, AROUND's state, the patterns, FOR's attributes, the words.
  CHECK(offered("SEARCH ", "") == Words{"puma", "table"});
  CHECK(offered("SEARCH puma AROUND ", "st") == Words{"STACK", "START"});
  CHECK(offered("SEARCH puma AROUND start IN ", "") == Words{"RASTER", "SPIRAL"});
  // A statement's confidence: `%` wants CONFIDENCE after a servo's conditions or a feed-forward.
  CHECK(offered("MOVE puma TO start ACHIEVING 30 IN angle OF force WITH 99 % ", "") == Words{"CONFIDENCE"});
  CHECK(offered("FEED-FORWARD ERROR BETWEEN btow OF camera AND 128 TO start WITH 80 % ", "co") ==
        Words{"confidence"});
  CHECK(offered("search puma around start in ", "s") == Words{"spiral"});
  CHECK(offered("SEARCH puma AROUND start IN SPIRAL WITHIN 10 STEP 2 FOR ", "") ==
        Words{"angle", "btow", "wtob"});
  CHECK(offered("SEARCH puma AROUND start IN SPIRAL WITHIN 10 STEP 2 FOR btow OF camera, ", "w") ==
        Words{"wtob"});
  CHECK(offered("SEARCH puma AROUND start IN SPIRAL ", "WI") == Words{"WITHIN"});
  CHECK(offered("SEARCH puma AROUND start IN RASTER ", "") == Words{"REMEMBERING", "WITHIN"});
  CHECK(offered("SEARCH puma AROUND start IN SPIRAL REMEMBERING ", "") == Words{"WITHIN"});
  CHECK(offered("RETRY AT ", "") == Words{"MOST"});
  CHECK(offered("", "sen") == Words{"sensor"});  // language.md, *Switching a sensor off and on*
  CHECK(offered("SENSOR ", "c") == Words{"camera"});
  CHECK(offered("SENSOR camera ", "") == Words{"OFF", "ON"});
  CHECK(offered("PRINT z OF ", "p") == Words{"puma"});
  CHECK(offered("SIMULATE CONTACT OF ", "a") == Words{"angle"});
  CHECK(offered("SIMULATE ", "co") == Words{"contact"});
  CHECK(offered("SIMULATE ", "") ==
        Words{"ACTUATOR", "CONTACT", "FAILURE", "INPUT", "MEASUREMENT", "OFFSET", "RECOVERY", "SYSTEM"});
  CHECK(offered("MOVE puma BY (0, 0, 1, 0, 0, 0) ", "UN") == Words{"UNTIL"});
  CHECK(offered("PRINT x ", "DEC") == Words{"DECIMALS"});
  CHECK(offered("IF x > 1 THEN ", "PR") == Words{"PRINT"});
  // After TO a state, but in SET and FOR a number.
  CHECK(offered("MOVE puma TO ", "") == Words{"END", "SAFE", "STACK", "START"});
  CHECK(offered("MOVE puma STRAIGHT TO ", "e") == Words{"END"});
  CHECK(offered("FEED-FORWARD ERROR BETWEEN btow OF camera AND 128 TO ", "st") == Words{"STACK", "START"});
  CHECK(offered("SET SPEED OF puma TO ", "co") == Words{"count"});
  CHECK(offered("FOR i FROM 1 TO ", "co") == Words{"count"});
  // After OF a sensor, never the keyword FOR; the sensors with the attribute before it.
  CHECK(offered("MOVE puma TO start ACHIEVING 30 IN angle OF ", "f") == Words{"force"});
  CHECK(offered("PRINT btow OF ", "") == Words{"camera"});
  CHECK(offered("PRINT x OF ", "s") == Words{"SAFE", "STACK", "START"});
  CHECK(offered("SET SPEED OF ", "") == Words{"puma", "table"});
  CHECK(offered("SIMULATE MEASUREMENT NOISE OF ", "") == Words{"camera", "force"});
  CHECK(offered("SIMULATE ACTUATOR NOISE OF ", "") == Words{"puma", "table"});
  CHECK(offered("SIMULATE OFFSET OF ", "sa") == Words{"SAFE"});
  // Before OF a sensor, its attributes; after IN of a condition and after BETWEEN, attributes.
  CHECK(offered("MOVE puma TO start ACHIEVING 30 IN ", "", " OF camera") == Words{"btow", "wtob"});
  CHECK(offered("PRINT ", "", " OF start") == Words{"a", "o", "t", "x", "y", "z"});
  CHECK(offered("MOVE puma TO start ACHIEVING 30 IN ", "") == Words{"angle", "btow", "wtob"});
  CHECK(offered("FEED-FORWARD ERROR BETWEEN ", "w") == Words{"wtob"});
  // After the comma of a FEED-FORWARD, the first sensor's attributes (not inside a call's list).
  CHECK(offered("FEED-FORWARD ERROR BETWEEN btow OF camera AND 128, ", "") == Words{"btow", "wtob"});
  CHECK(offered("FEED-FORWARD ERROR BETWEEN btow OF nothing AND 128, ", "") ==
        Words{"angle", "btow", "wtob"});
  CHECK(offered("FEED-FORWARD ERROR BETWEEN btow OF camera AND min(1, ", "w") != Words{"wtob"});
  // Actuators, states and tasks after the words that want them.
  CHECK(offered("HALT ", "") == Words{"puma", "table"});
  CHECK(offered("EMERGENCY STOP ", "t") == Words{"table"});
  CHECK(offered("TEACH ", "s") == Words{"SAFE", "STACK", "START"});
  CHECK(offered("END INDEXING ", "e") == Words{"END"});
  CHECK(offered("PERFORM ", "") == Words{"pick"});
  // A straight move's IN is a number of steps, not an attribute.
  CHECK(offered("MOVE puma STRAIGHT TO end IN ", "co") == Words{"count"});
}

TEST_CASE("completion offers the digital I/O of the cell where the statements want it", "[repl_completion]") {
  SessionNames names = layup_names();
  names.io_devices = {"table", "partswitch"};
  names.device_inputs = {{}, {"present", "closed"}};
  names.device_outputs = {{"valve"}, {}};
  const auto offered = [&](std::string_view before, std::string_view word, std::string_view after = {}) {
    return complete_line(before, word, names, after).candidates;
  };
  // SET: SPEED, ACCELERATION or an output; TO ON or OFF after an output.
  CHECK(offered("SET ", "") == Words{"ACCELERATION", "SPEED", "valve"});
  CHECK(offered("SET ", "v") == Words{"valve"});
  CHECK(offered("SET valve OF ", "") == Words{"table"});
  CHECK(offered("SET valve OF table TO ", "") == Words{"OFF", "ON"});
  CHECK(offered("SET valve OF table TO ", "o") == Words{"off", "on"});
  // WAIT FOR an input, IS or WITHIN after it, a level after IS.
  CHECK(offered("WAIT FOR ", "") == Words{"closed", "present"});
  CHECK(offered("WAIT FOR present OF ", "") == Words{"partswitch"});
  CHECK(offered("WAIT FOR present OF partswitch ", "") == Words{"IS", "WITHIN"});
  CHECK(offered("WAIT FOR present OF partswitch IS ", "") == Words{"OFF", "ON"});
  // SIMULATE INPUT an input, AS a level; FAILURE of a sensor or an I/O device.
  CHECK(offered("SIMULATE ", "in") == Words{"input"});
  CHECK(offered("SIMULATE INPUT ", "p") == Words{"present"});
  CHECK(offered("SIMULATE INPUT present OF partswitch AS ", "") == Words{"OFF", "ON"});
  CHECK(offered("SIMULATE FAILURE OF ", "") == Words{"camera", "force", "partswitch", "table"});
  // Before OF a device, its channels; after a channel's OF, its devices; a TIMEOUT handler.
  CHECK(offered("PRINT ", "", " OF partswitch") == Words{"closed", "present"});
  CHECK(offered("IF closed OF ", "") == Words{"partswitch"});
  CHECK(offered("ON ", "T") == Words{"TIMEOUT"});
  // The names are candidates anywhere else.
  CHECK(completion_candidates("pres", names.all()) == Words{"present"});
  CHECK(completion_candidates("part", names.all()) == Words{"partswitch"});
}

TEST_CASE("file names complete into folders, which end in a slash", "[repl_completion]") {
  const std::filesystem::path scratch = std::filesystem::temp_directory_path() / "slp-file-candidates-test";
  std::filesystem::remove_all(scratch);
  std::filesystem::create_directories(scratch / "programs" / "studies");
  std::ofstream(scratch / "programs" / "layup.slp") << "PRINT 1\n";
  std::ofstream(scratch / "programs" / ".hidden") << "";
  const std::string root = scratch.string() + "/";
  CHECK(file_candidates(root + "pro") == Words{root + "programs/"});
  CHECK(file_candidates(root + "programs/") ==
        Words{root + "programs/layup.slp", root + "programs/studies/"});
  CHECK(file_candidates(root + "programs/s") == Words{root + "programs/studies/"});
  CHECK(file_candidates(root + "programs/.h") == Words{root + "programs/.hidden"});
  CHECK(file_candidates(root + "nowhere/x").empty());
  std::filesystem::remove_all(scratch);
}

TEST_CASE("a command is named by its name or a unique prefix, in any case", "[repl_commands]") {
  CHECK(find_command(":quit").command->kind == ReplCommandKind::quit);
  CHECK(find_command(":q").command->kind == ReplCommandKind::quit);
  CHECK(find_command(":LOAD").command->kind == ReplCommandKind::load);
  CHECK(find_command(":st").command->kind == ReplCommandKind::states);
  CHECK(find_command(":pair").command->kind == ReplCommandKind::pair);
  CHECK(find_command(":ru").command->kind == ReplCommandKind::run);
  CHECK(find_command(":rep").command->kind == ReplCommandKind::report);
  CHECK(find_command(":v").command->kind == ReplCommandKind::verbose);
  CHECK(find_command(":r").candidates == std::vector<std::string_view>{":run", ":report", ":reset"});
  const CommandMatch ambiguous = find_command(":s");
  CHECK(ambiguous.command == nullptr);
  CHECK(ambiguous.candidates == std::vector<std::string_view>{":states", ":sensors"});
  CHECK(find_command(":").command == nullptr);
  CHECK(find_command(":quitting").command == nullptr);
  CHECK(find_command(":x").candidates.empty());
  CHECK(find_command("quit").command == nullptr);  // the colon is part of the name
}

}  // namespace slp
