#pragma once
// SIGINT, SIGTERM and SIGHUP turned into a StopRequest (runtime/stop_request.hpp) for `slp run`
// and `slp repl` (docs/commands.md, *Signals*). The handler only records the signal; the engine
// asks at every device command and servo iteration and the evaluator at every statement, and
// the run unwinds like a runtime fault: every actuator halted (command 12), the report of the
// cycles completed, the status 128 + the signal (130, 143, 129). A second signal before the first
// is dealt with makes the stop an emergency (command 13, no report).
//
// The handlers are installed without SA_RESTART, so a blocking read returns EINTR; the `--step`
// prompt waits through read_line_until_stop, which cannot miss a signal that arrives just before
// it waits. What was received is process-wide (a signal is): one SignalStop at a time.

#include <string>

#include "runtime/stop_request.hpp"

namespace slp {

class SignalStop final : public StopRequest {
 public:
  // Installs the handlers and forgets any signal recorded before; the destructor puts back the
  // handlers that were there.
  SignalStop();
  ~SignalStop() override;
  SignalStop(const SignalStop&) = delete;
  SignalStop& operator=(const SignalStop&) = delete;

  int requested() const noexcept override;   // the first signal received, 0 none
  bool emergency() const noexcept override;  // a second one came
  std::string reason() const override;       // "interrupted by SIGINT"

  // The exit status for a run the signal stopped: 128 + the signal (130 SIGINT, 143 SIGTERM,
  // 129 SIGHUP).
  int exit_status() const noexcept { return 128 + requested(); }
  // Forgets what was received: the REPL's next statement runs again.
  void clear() noexcept;
  // Records `signal` as the handler does (for tests, and for a front end that learns of an
  // interruption another way).
  static void record(int signal) noexcept;
};

// "SIGINT", "SIGTERM", "SIGHUP"; "signal N" for another.
std::string signal_name(int signal);

enum class LineRead { line, end, stopped };

// Reads a line (without its newline, a trailing CR dropped) from descriptor `fd` one byte at a
// time, so that nothing after it is taken from whoever reads the descriptor next. Waits in ppoll
// with the stop signals unblocked only while waiting, so a signal recorded before or during the
// wait ends it at once: `stopped`. `end` at the end of the input (or a read error) with nothing
// read; an unfinished last line is a line.
LineRead read_line_until_stop(int fd, std::string& line);

}  // namespace slp
