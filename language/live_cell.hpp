#pragma once
// The cell a session runs against, built for one set of definitions: the devices (the simulated
// cell in process, or a cell on the bus), the device tap in front of them, and the engine. One
// value: a session starts it with `emplace` and ends it by resetting it, whatever it holds.

#include <iosfwd>
#include <memory>

#include "language/device_tap.hpp"
#include "language/remote_cell.hpp"
#include "language/run_options.hpp"
#include "runtime/engine.hpp"

namespace slp {

class SimulatedCell;
class SimulationControl;
class ReplayCell;
class RecordingCell;
class CellRecordWriter;

class LiveCell {
 public:
  // Reaches the devices for `task` (options.remote's, the record of options.replay, else a
  // simulated cell seeded with options.seed), puts `record` (when not null: --record) and the tap
  // before them and starts the engine. `out` takes the tap's lines, `prompt` and `in` its `--step`
  // prompt. Throws what starting the cell throws (EvaluationError at a size function the simulated
  // cell cannot invert, RemoteCellFileError, std::runtime_error, ReplayError).
  LiveCell(const InstalledTask& task, StateTable& states, const RunOptions& options, std::ostream& out,
           std::ostream& prompt, std::istream& in, CellRecordWriter* record = nullptr);
  ~LiveCell();
  LiveCell(const LiveCell&) = delete;
  LiveCell& operator=(const LiveCell&) = delete;

  Engine& engine() { return *engine_; }
  const Engine& engine() const { return *engine_; }
  // The devices as the program reaches them: through the tap.
  Devices& devices() { return *tap_; }
  // The simulator's side channel; null on a real cell.
  SimulationControl* control() const { return control_; }
  // The cell of --replay, or null.
  const ReplayCell* replay() const { return replay_.get(); }
  // A real cell on the bus: its slaves serve the device topics only, no simulator's side channel.
  bool real_bus_cell() const { return remote_cell_ != nullptr && control_ == nullptr; }

 private:
  // Declared in the order they are built; destroyed the other way round, the engine first.
  std::unique_ptr<SimulatedCell> simulation_;    // the in-process cell, or
  std::unique_ptr<CellConnection> remote_cell_;  // the cell outside the process (--devices dds), or
  std::unique_ptr<ReplayCell> replay_;           // the record of --replay
  std::unique_ptr<RecordingCell> recording_;     // --record, before whichever of the three
  SimulationControl* control_ = nullptr;
  std::unique_ptr<DeviceTap> tap_;
  std::unique_ptr<Engine> engine_;
};

}  // namespace slp
