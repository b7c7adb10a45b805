#pragma once
// `slp define actuator|sensor|task|states PROGRAM` (docs/commands.md): the dialogues that write the
// definition files of docs/definitions.md. Every answer is checked as it is given by the parsers
// and the checks the files themselves go through (the answers so far, with valid stand-ins for the
// rest, are read as the file would be), nothing is written before the definition is complete and
// valid, and the file is written atomically (write_file_atomically). The same dialogues serve the
// REPL's `:define` and the offer of `slp run` to define the states a program lacks.

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "interpreter/define_dialogue.hpp"
#include "language/definition_files.hpp"
#include "runtime/vector6.hpp"

namespace slp {

enum class DefineKind { actuator, sensor, task, states, positions };

struct DefineOptions {
  DefineKind kind = DefineKind::actuator;
  std::string program;                 // states, positions: the program whose states are defined
  std::optional<std::string> output;   // the file to write; default `NAME.act`, `NAME.sen`, `itask`
  std::optional<std::string> answers;  // a file of answers, one per line (`-`: standard input)
  bool replace = false;                // an existing file may be written over
  DefinitionPaths definitions;         // states, positions: --task, --states, --positions (override USE)
};

// The definitions, each asked on `dialogue` and written; returns the file written. Throw
// DialogueEnded when the dialogue ends first (nothing is written), and DefineError when the file
// cannot be written or a file it reads is wrong.
std::string define_actuator(Dialogue& dialogue, const DefineOptions& options);
std::string define_sensor(Dialogue& dialogue, const DefineOptions& options);
std::string define_task(Dialogue& dialogue, const DefineOptions& options);

// What `define_states` found and did.
struct StatesDefined {
  std::optional<std::string> file;            // the state file written; none when no state was missing
  std::vector<std::string> states;            // the states added, as the program spells them
  std::optional<std::string> positions_file;  // the positions file written, when positions were given
};
StatesDefined define_states(Dialogue& dialogue, const DefineOptions& options, std::ostream& err);

// What `define_positions` found and did.
struct PositionsDefined {
  std::optional<std::string> file;  // the positions file written; none when no position was missing
  std::vector<std::string> states;  // the states given a position, as the state file spells them
};
// `slp define positions PROGRAM`: the taught position of each state the program moves to that has
// none and that the program never teaches (what `slp check` warns about), asked and written to the
// positions file in force (--positions or USE POSITIONS; created when it does not exist).
PositionsDefined define_positions(Dialogue& dialogue, const DefineOptions& options, std::ostream& err);

// The REPL's `:teach`: `pose` (x, y, z, o, a, t) as the taught position of `state`, a state of the
// state file in force, in the positions file in force (`paths`), written atomically: the state's
// line replaced where the file has one, else added (the file is created when it does not exist).
// Returns the file written; DefineError when there is none, the state is not the file's, or the
// file cannot be read or written or has errors.
std::string teach_position(const DefinitionPaths& paths, const std::string& state, const Vector6& pose);

class DefineError : public std::runtime_error {
 public:
  DefineError(const std::string& message, int status) : std::runtime_error(message), status_(status) {}
  int status() const { return status_; }  // 1: a file has errors; 2: a file cannot be read or written

 private:
  int status_;
};

// `slp define`: chooses the answers (--answers, a pipe, or the terminal with line editing), runs
// the dialogue, and checks what was written (`slp check` of the program for `states`). Returns
// the exit status: 0 written, 1 the dialogue or the check failed, 2 a usage error or a file that
// cannot be read or written.
int run_define(const DefineOptions& options, std::istream& in, std::ostream& out, std::ostream& err);

// `slp run FILE` on a terminal: when the program names states its state file lacks, offers to
// define them there and then (docs/commands.md). Returns whether the state file was written; says
// nothing and returns false when the program does not parse, names no missing state, or the offer
// is declined.
// `program_use_wins`: the program's USE statements override `definitions` (the REPL's `:load`), not
// the other way round (`slp run`).
bool offer_missing_states(const std::string& program, const DefinitionPaths& definitions,
                          AnswerSource& answers, std::ostream& out, std::ostream& err,
                          bool program_use_wins = false);

// The REPL's `:define KIND [FILE]` and `:define states PROGRAM` (docs/repl.md): the dialogue on
// `answers`, against the session's definition files; an existing file is never written over.
// Returns whether a file was written; says why not on `err`.
bool define_in_session(std::string_view arguments, const DefinitionPaths& definitions, AnswerSource& answers,
                       std::ostream& out, std::ostream& err);

// A person at a terminal (standard input is one): offer_missing_states with libedit's line editing,
// on standard output. For `slp run` before it checks the program.
bool offer_missing_states_on_terminal(const std::string& program, const DefinitionPaths& definitions);

}  // namespace slp

namespace CLI {
class App;
}

namespace slp {

// `slp define`'s command line as written, checked by run_define_command.
struct DefineArguments {
  std::string kind;
  std::string program;
  std::optional<std::string> output;
  std::optional<std::string> answers;
  bool replace = false;
  DefinitionPaths definitions;
};

// Adds `define` to `app` (cli.cpp), and runs it once parsed: the exit status.
CLI::App* add_define_command(CLI::App& app, DefineArguments& arguments);
int run_define_command(const DefineArguments& arguments);

}  // namespace slp
