#pragma once
// Devices seen through the run's options (cli.md): `--verbose` prints every command and reply as
// it happens, `--step` waits for Enter before each motion command, `--dry-run` prints each command
// that would be sent. Wraps the real devices or the simulated cell alike.

#include <iosfwd>
#include <string>
#include <unordered_map>

#include "runtime/device.hpp"
#include "runtime/installed_task.hpp"
#include "runtime/stop_request.hpp"

namespace slp {

struct TapOptions {
  bool verbose = false;  // commands and replies
  bool step = false;     // wait for Enter before each motion command
  bool dry_run = false;  // commands only (the replies come from the simulated cell)
  // What a signal during the `--step` prompt stops with (null: nothing stops the wait).
  const StopRequest* stop = nullptr;
};

class DeviceTap final : public Devices {
 public:
  // Commands and replies go to `out`; the `--step` prompt to `prompt` (standard error), answered on `in`
  // (std::cin is read through descriptor 0, so that a signal ends the wait: signal_stop.hpp). An
  // answer `q`, or the end of `in`, sends nothing and throws StopError (request 0); a signal
  // while waiting throws the stop's StopError. The engine halts every actuator on either.
  DeviceTap(Devices& inner, const InstalledTask& task, TapOptions options, std::ostream& out,
            std::ostream& prompt, std::istream& in);

  SensorReply read(const SensorRequest& request) override;
  ActuatorReply command(const ActuatorRequest& request) override;

 private:
  // The `--step` prompt before the motion `text`: returns when it is to be sent.
  void confirm(const std::string& text);

  Devices& inner_;
  TapOptions options_;
  std::ostream& out_;
  std::ostream& prompt_;
  std::istream& in_;
  std::unordered_map<int, std::string> actuator_names_;      // by address
  std::unordered_map<long long, std::string> sensor_names_;  // by address * 1000 + activation
};

}  // namespace slp
