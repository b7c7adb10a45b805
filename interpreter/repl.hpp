#pragma once
// `slp repl` (cli.md): a session on the simulated cell that runs each statement as soon as it is
// complete and keeps the cell, the variables and the tasks between them. ReplSession is the
// session without a terminal (lines in, results out), so that it is tested like any function;
// run_repl puts it behind libedit's prompt on a terminal or reads a pipe. docs/repl.md is the
// user's description.

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>

#include "interpreter/repl_completion.hpp"
#include "language/definition_files.hpp"
#include "language/session.hpp"

namespace slp {

class SignalStop;

class ReplSession {
 public:
  // `input_name` names the chunks in diagnostics: the chunk that begins on line 7 of the input is
  // `<stdin:7>` for input_name "stdin", and its positions count from its own first line.
  // `work_limit` bounds each chunk (RunOptions::work_limit; the fuzz target sets it).
  ReplSession(const DefinitionPaths& definitions, std::string input_name, std::ostream& out,
              std::ostream& err, std::istream& in, std::uint64_t work_limit = 0);
  // With `slp repl`'s options (docs/repl.md): the definition files, --seed, --iteration-limit,
  // --weighting and --verbose of `options`; the rest are the session's own.
  ReplSession(const RunOptions& options, std::string input_name, std::ostream& out, std::ostream& err,
              std::istream& in);

  // Reads the definition files and starts the cell. Returns 0, or the exit status after reporting
  // why the session cannot start (cli.md: 2 a file cannot be read, 1 it has errors).
  int start();

  // The next line of input, without its line break. A line beginning with `:` is a command and
  // runs at once, even while a block is being collected (which it leaves alone, except `:reset`).
  // Other lines collect until they form a complete chunk (repl_input.hpp), which then runs.
  void take_line(std::string_view line);
  // Whether the lines of an unfinished chunk are waiting (the continuation prompt).
  bool collecting() const { return !pending_.empty(); }
  // The end of a pipe: an unfinished chunk runs as it is, so its missing END is reported.
  void end_of_input();
  // Forgets the unfinished chunk (Ctrl-D at the continuation prompt); returns its line count.
  int drop_unfinished();

  // Signals stop the statements (signal_stop.hpp, docs/repl.md): SIGINT (Ctrl-C) stops the one
  // running, and the session goes on; SIGTERM and SIGHUP stop it and end the session.
  void use_stop(SignalStop* stop);
  // Whether a stop signal that came while no statement ran (a read was interrupted) ends the
  // session: on a terminal SIGINT does not (it is forgotten; the line is cleared), every other
  // case does (signal_status()).
  bool ends_for_signal(bool terminal);

  // Where `:define` reads its answers on a terminal (the session's line editor); without one, from the
  // session's input, the lines after the command.
  void use_answer_reader(std::function<std::optional<std::string>(const std::string& prompt)> reader) {
    answer_reader_ = std::move(reader);
  }

  bool quit_requested() const { return quit_; }
  // The session on the bus ended because its cell could not be reached (status 1).
  bool cell_unreachable() const { return session_.cell_unreachable(); }
  // 128 + the signal that ended the session (143 SIGTERM, 129 SIGHUP), 0 when none did.
  int signal_status() const { return signal_status_; }
  // 0 when the last chunk or command succeeded, 1 when it reported an error (docs/repl.md).
  int status() const { return status_; }
  SessionNames names() const { return session_names(session_); }

 private:
  void run_chunk();
  // Ends the session (status 1) once its cell on the bus could not be reached (reported).
  void end_if_cell_unreachable();
  // After statements ran: what a stop signal that came meanwhile means for the session.
  void settle_stop();
  // Each returns whether it succeeded.
  bool run_command(std::string_view line);
  bool show_help();
  bool load(std::string_view file);
  bool run_loaded(std::string_view count);
  bool show_report();
  bool set_verbose(std::string_view on_or_off);
  // `:verbose on`: after a motion statement that succeeded, where its actuator now is.
  void say_motion_done(const Statement& statement);
  bool show_states();
  bool show_sensors();
  bool show_actuators();
  bool show_io();
  bool show_pair(std::string_view state, std::string_view sensor);
  bool reset();
  bool define(std::string_view arguments);
  bool teach(std::string_view state, std::string_view actuator);

  RunOptions options_;
  DefinitionPaths definitions_;
  std::string input_name_;
  std::ostream& out_;
  std::ostream& err_;
  Session session_;
  std::string pending_;  // the lines of the unfinished chunk, each with its line break
  int pending_lines_ = 0;
  int pending_first_line_ = 0;
  int line_number_ = 0;  // of the last line taken, 1-based
  int status_ = 0;
  bool quit_ = false;
  SignalStop* stop_ = nullptr;
  // The file `:load` ran last, for `:run N`: its path as typed, and its text as it was read then.
  std::optional<std::string> loaded_path_;
  std::string loaded_text_;
  int signal_status_ = 0;
  std::istream& in_;
  std::function<std::optional<std::string>(const std::string& prompt)> answer_reader_;
};

// Feeds `in` to the session line by line, without prompts, until its end or `:quit`; returns the
// session's status (the piped form of `slp repl`).
int read_to_end(ReplSession& session, std::istream& in);

// Runs `slp repl`: on a terminal with libedit's prompts, history and completion; on other input
// without prompts to its end. Returns the exit status (docs/repl.md).
int run_repl(const RunOptions& options);

}  // namespace slp
