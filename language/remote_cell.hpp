#pragma once
// A cell outside the process (docs/devices.md): the front end that reads `--devices dds` gives the
// session a way to reach it (interpreter/bus_cell.hpp), so that the language itself links no
// bus and an editor service can use parse, checks and evaluator without DDS.

#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "runtime/device.hpp"
#include "runtime/installed_task.hpp"
#include "runtime/simulation_control.hpp"

namespace slp {

// A cell reached for one run (or REPL session, until its cell is replaced): its devices, and the
// simulator's side channel when the cell is a simulated one.
class CellConnection {
 public:
  virtual ~CellConnection() = default;
  virtual Devices& devices() = 0;
  // Null for a real cell: its devices serve the device protocol only, there is nothing to SIMULATE.
  virtual SimulationControl* simulation() = 0;
};

// A mistake in a file of the remote cell's own (a devices file) that only the installed task
// shows, found when the run starts: `what()` is the diagnostics as rendered (file:line:col: error:
// ..., the line and a caret, each one), printed as they are.
class RemoteCellFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RemoteCell {
  // Where the cell is, for messages: "domain 7, partition `cell`".
  std::string where;
  // The files reaching the cell reads, as (what it is, path): the devices file, each security file.
  // No output of the run may be one of them (docs/commands.md, *Files*).
  std::vector<std::pair<std::string, std::string>> files;
  // Reaches the cell for a run of `task` with `seed` (a simulated cell is started with it) before
  // the first motion; throws std::runtime_error with the message when the cell is not all there.
  std::function<std::unique_ptr<CellConnection>(const InstalledTask& task, std::uint64_t seed)> connect;
};

}  // namespace slp
