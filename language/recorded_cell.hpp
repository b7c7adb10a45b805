#pragma once
// Record and replay (docs/commands.md, *Record and replay*): the devices (and the simulator's side
// channel) of a run seen through its record. `RecordingCell` stands before the cell a run talks to
// and writes every exchange to the record; `ReplayCell` is the cell of `--replay FILE`: it answers
// from the record instead.

#include <cstddef>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <tuple>
#include <unordered_map>

#include "language/cell_record.hpp"
#include "runtime/device.hpp"
#include "runtime/installed_task.hpp"
#include "runtime/simulation_control.hpp"

namespace slp {

// Writes each exchange with `devices` (and `simulation`, when the cell has one) to `writer`.
class RecordingCell final : public Devices, public SimulationControl {
 public:
  // Begins the record: its cell `simulated`, or `real` when `simulation` is null.
  RecordingCell(Devices& devices, SimulationControl* simulation, CellRecordWriter& writer);

  SensorReply read(const SensorRequest& request) override;
  ActuatorReply command(const ActuatorRequest& request) override;
  SimulationAnswer call(const SimulationCall& call) override;
  // What the engine is given as the side channel: this, or null when the cell has none.
  SimulationControl* simulation() { return simulation_ ? this : nullptr; }

 private:
  Devices& devices_;
  SimulationControl* simulation_;
  CellRecordWriter& writer_;
};

// The fault of a replay that cannot go on: the run asked what the record does not hold. Not a fault
// a TRY catches: the run halts, as at any fault, and the message says where the two part.
class ReplayError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ReplayCell final : public Devices, public SimulationControl {
 public:
  // `path` names the record in messages; `task` names its devices.
  ReplayCell(std::shared_ptr<const CellRecord> record, std::string path, ReplayMatch match,
             const InstalledTask& task);

  SensorReply read(const SensorRequest& request) override;
  ActuatorReply command(const ActuatorRequest& request) override;
  SimulationAnswer call(const SimulationCall& call) override;
  // The side channel the engine is given: this for an exact replay of a simulated cell's record,
  // else null (a real cell's record has none; a readings replay answers no truth).
  SimulationControl* simulation();

  // The record's exchanges, and how many the replay served (exact: in order).
  std::size_t held() const { return record_->exchanges().size(); }
  std::size_t served() const { return next_; }
  ReplayMatch match() const { return match_; }

 private:
  // Exact: the next exchange, which must be `kind` and hold `request`; throws ReplayError.
  template <class Request>
  const RecordedExchange& next_exact(const Request& request, const std::string& asked);
  // Readings: the next exchange of the stretch (from its cursor) that `holds`, or ReplayError.
  template <class Holds>
  const RecordedExchange& next_in_stretch(long long key, Holds holds, const std::string& asked);
  [[noreturn]] void depart(const std::string& message);
  std::string where(const RecordedExchange& e) const;
  std::string describe_exchange(const RecordedExchange& e) const;
  std::string describe_sensor(const SensorRequest& request) const;
  std::string describe_command(const ActuatorRequest& request) const;
  static std::string describe_call(const SimulationCall& call);
  // Readings: the stretch after the move to a state at `anchor` (or from the start: npos).
  void enter_stretch(std::size_t first);

  std::shared_ptr<const CellRecord> record_;
  std::string path_;
  ReplayMatch match_;
  std::size_t next_ = 0;   // exact: the next exchange to serve; readings: those served
  bool departed_ = false;  // a ReplayError was thrown: halts are acknowledged, nothing else served
  std::string departure_;
  SimulationAnswer last_time_;                               // the record's last answer to `time`
  std::unordered_map<int, std::string> actuator_names_;      // by address
  std::unordered_map<long long, std::string> sensor_names_;  // by address * 1000 + activation
  // Readings: the stretch [stretch_begin_, stretch_end_) and each key's cursor in it.
  std::size_t stretch_begin_ = 0;
  std::size_t stretch_end_ = 0;
  std::unordered_map<long long, std::size_t> cursors_;
};

}  // namespace slp
