#include "interpreter/repl_commands.hpp"

#include <array>

#include "names/names.hpp"

namespace slp {

namespace {

constexpr std::array<ReplCommand, 14> commands = {{
    {ReplCommandKind::help, ":help", "", "this list"},
    {ReplCommandKind::load, ":load", "FILE", "run a program file in this session"},
    {ReplCommandKind::run, ":run", "N",
     "run the program loaded last N program cycles more; `cycle` counts on"},
    {ReplCommandKind::report, ":report", "", "the run report so far: each pair's cycles, gain, error"},
    {ReplCommandKind::verbose, ":verbose", "on|off",
     "say where the actuator is after each motion that succeeds"},
    {ReplCommandKind::states, ":states", "", "the states and their current estimates"},
    {ReplCommandKind::sensors, ":sensors", "", "the sensors and their attributes"},
    {ReplCommandKind::actuators, ":actuators", "", "the actuators and where they are"},
    {ReplCommandKind::io, ":io", "", "the digital inputs and outputs and where they are wired"},
    {ReplCommandKind::pair, ":pair", "STATE SENSOR",
     "the Kalman pair of a state and a sensor: K, P, u, v, r\u0302"},
    {ReplCommandKind::reset, ":reset", "",
     "forget variables, tasks and what the cell learned; keep the definitions"},
    {ReplCommandKind::define, ":define", "KIND [FILE]",
     "write a definition file by answering questions: actuator, sensor, task, states or positions PROGRAM"},
    {ReplCommandKind::teach, ":teach", "STATE [ACTUATOR]",
     "save where the actuator stands as the state's taught position (the positions file)"},
    {ReplCommandKind::quit, ":quit", "", "end the session (also Ctrl-D)"},
}};

}  // namespace

std::span<const ReplCommand> repl_commands() { return commands; }

CommandMatch find_command(std::string_view word) {
  CommandMatch match;
  for (const ReplCommand& c : commands) {
    if (!begins_with_name(c.name, word)) continue;
    if (c.name.size() == word.size()) return {&c, {c.name}};
    match.candidates.push_back(c.name);
  }
  if (match.candidates.size() == 1 && word.size() > 1) {
    for (const ReplCommand& c : commands) {
      if (c.name == match.candidates.front()) match.command = &c;
    }
  }
  return match;
}

}  // namespace slp
