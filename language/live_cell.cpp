#include "language/live_cell.hpp"

#include "language/recorded_cell.hpp"
#include "runtime/simulated_cell.hpp"

namespace slp {

LiveCell::LiveCell(const InstalledTask& task, StateTable& states, const RunOptions& options,
                   std::ostream& out, std::ostream& prompt, std::istream& in, CellRecordWriter* record) {
  Devices* devices = nullptr;  // whichever of the three is in use
  if (options.replay) {
    replay_ = std::make_unique<ReplayCell>(options.replay, options.replay_path, options.replay_match, task);
    devices = replay_.get();
    control_ = replay_->simulation();
  } else if (options.remote) {
    remote_cell_ = options.remote->connect(task, options.seed);
    devices = &remote_cell_->devices();
    control_ = remote_cell_->simulation();  // a real cell has no side channel
  } else {
    simulation_ = std::make_unique<SimulatedCell>(task, states, options.seed);
    devices = simulation_.get();
    control_ = simulation_.get();
  }
  if (record) {
    recording_ = std::make_unique<RecordingCell>(*devices, control_, *record);
    devices = recording_.get();
    control_ = recording_->simulation();
  }
  tap_ = std::make_unique<DeviceTap>(*devices, task,
                                     TapOptions{options.verbose, options.step, options.dry_run, options.stop},
                                     out, prompt, in);
  EngineOptions engine_options;
  engine_options.weighting = options.weighting;
  engine_options.feedback = options.effective_feedback();
  engine_options.estimator = options.effective_estimator();
  engine_options.iteration_limit = options.iteration_limit;
  engine_options.confidence = options.confidence;
  if (options.learned) engine_options.learned_model = *options.learned;
  engine_options.resume = options.resume;
  engine_options.stop = options.stop;
  engine_ = std::make_unique<Engine>(task, states, *tap_, control_, engine_options);
}

LiveCell::~LiveCell() = default;

}  // namespace slp
