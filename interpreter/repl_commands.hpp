#pragma once
// The `:` commands of `slp repl` (cli.md): their names, arguments and help, and how a typed
// command word is resolved (a unique prefix will do: `:q` is `:quit`).

#include <span>
#include <string_view>
#include <vector>

namespace slp {

enum class ReplCommandKind {
  help,
  load,
  run,
  report,
  verbose,
  states,
  sensors,
  actuators,
  io,
  pair,
  reset,
  define,
  teach,
  quit
};

struct ReplCommand {
  ReplCommandKind kind;
  std::string_view name;       // with its colon: ":load"
  std::string_view arguments;  // for the help: "FILE"
  std::string_view help;       // one line
};

// Every command, in the order `:help` lists them.
std::span<const ReplCommand> repl_commands();

struct CommandMatch {
  const ReplCommand* command = nullptr;      // the command meant, when exactly one fits
  std::vector<std::string_view> candidates;  // the names that begin with the word (ambiguous: two or more)
};

// The command a word (`:st`, `:QUIT`, with its colon) names: the one whose name it is, ignoring
// case, else the only one whose name begins with it.
CommandMatch find_command(std::string_view word);

}  // namespace slp
