#pragma once
// A stop asked for from outside a run: a signal to `slp run`, Ctrl-C in the REPL (the interpreter's
// SignalStop), a test's countdown. The engine asks before every command and reading it sends to a
// device (so at every servo iteration and every phase of a motion) and at every servo iteration;
// when the answer is yes it halts every actuator, as for a fault, and throws StopError. The
// runtime knows nothing of where the request comes from.

#include <stdexcept>
#include <string>

namespace slp {

class StopRequest {
 public:
  virtual ~StopRequest() = default;
  // 0 while the run may go on; else the number of the signal that asks it to stop (a stop that is
  // not a signal's uses another positive number).
  virtual int requested() const noexcept = 0;
  // The stop is an emergency (a second request): command 13 instead of 12, and no more work.
  virtual bool emergency() const noexcept = 0;
  // What stopped the run, for the message: "interrupted by SIGINT".
  virtual std::string reason() const = 0;
};

// Thrown, after every actuator is halted, by an engine whose StopRequest said stop; and by a
// device front end whose operator said stop (the `--step` prompt's `q` or end of input).
class StopError : public std::runtime_error {
 public:
  StopError(const std::string& reason, int request, bool emergency)
      : std::runtime_error(reason), request_(request), emergency_(emergency) {}
  int request() const noexcept { return request_; }  // StopRequest::requested() when thrown
  bool emergency() const noexcept { return emergency_; }

 private:
  int request_;
  bool emergency_;
};

}  // namespace slp
