#pragma once
// A slave on the bus (docs/devices.md, "Processes"): serves the slave protocol of a cell's
// Devices, and the simulator's side channel of a simulated cell, to whatever client asks. `slp
// slave` runs one around the simulated cell of its definition files.

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bus/bus_options.hpp"
#include "runtime/simulated_cell.hpp"

namespace slp {

// When a fault is made (docs/devices.md, "Faults on purpose"): at the `nth` request to one device
// of a run (counted from its `start`), of one program cycle when `cycle` is not 0 (the run's cycle
// numbers, told by the engine at each cycle's start), so that a test says "the 3rd reading of
// force in cycle 2" and not how many requests of any kind came before.
struct FaultMoment {
  bool sensor = true;  // a reading of the sensor at (address, activation); else a command to the actuator
  int address = 0;
  int activation = 0;  // sensors only
  int command = 0;     // actuators: only commands with this code count (1–13); 0: every command
  std::uint64_t nth = 1;
  int cycle = 0;  // 0: counted over the whole run
};

// A fault the slave makes on purpose, for tests: once, on the request of its moment.
struct InjectedFault {
  enum class Kind {
    delay,        // the reply is written `seconds` late (meanwhile the slave answers the rest)
    error_code,   // the reply carries `number` as its terminator or code
    wrong_count,  // a reading's reply carries `number` as its attribute count (readings only)
    not_finite,   // a reading's first value, or an acknowledgement's pose, is nan
    bad_code,     // the terminator or code is 1000, outside 1–255
    wrong_seq,    // the reply carries a sequence number the client never sent
    exit,         // the process ends at once without answering, as a killed slave does (status 137)
    freeze,       // the process stops itself (SIGSTOP) before answering, as a hung controller does
  };
  Kind kind = Kind::delay;
  FaultMoment moment;
  std::string what;  // the moment in words, for the slave's log: "the 3rd reading of `force` in cycle 2"
  double seconds = 0.0;
  int number = 0;
};

// A sensor the slave streams (devices.md, "Streamed sensors"): a sample every 1/rate_hz seconds,
// stamped `lag_s` seconds in the past (a test's stand-in for a late stream; 0 otherwise).
struct StreamedSensor {
  int address = 0;
  int activation = 0;
  double rate_hz = 1000.0;
  double lag_s = 0.0;
};

struct SlaveBehaviour {
  std::vector<InjectedFault> faults;
  std::vector<StreamedSensor> streams;
  std::ostream* log = nullptr;  // where each halt and emergency stop received is told, if anywhere
  // False: the device topics only, no simulator's side channel, as a real cell's slaves (for tests
  // of a run against a real cell: `slp slave --no-simulation`).
  bool simulation = true;
  // The cell's sensors (address, activation), for `serve_only`.
  std::vector<std::pair<int, int>> sensors;
  // True: only `sensors` and the actuators (and I/O devices) at `actuators` are answered, the rest
  // of the cell's devices left to another slave (`slp slave --serve`).
  bool serve_only = false;
  std::vector<int> actuators;
};

class Slave {
 public:
  // Builds the simulated cell for a seed: called for each client's `start`.
  using CellFactory = std::function<std::unique_ptr<SimulatedCell>(std::uint64_t seed)>;

  // Joins the bus (throws std::runtime_error when DDS refuses) with a cell of the default seed.
  Slave(const BusOptions& options, CellFactory factory, SlaveBehaviour behaviour = {});
  ~Slave();
  Slave(const Slave&) = delete;
  Slave& operator=(const Slave&) = delete;

  // Answers requests until `stop()` is true (asked every 50 ms at the latest); rethrows what
  // answering one threw, and throws when a secured slave's permissions expire (checked as often). Requests
  // are answered on a DDS thread as they arrive while this runs.
  void serve(const std::function<bool()>& stop);

  // A secured slave's permissions' not_after as their document writes it (empty: not secured, or
  // no validity slp can read). `serve` ends with std::runtime_error when it passes.
  std::string permissions_valid_until() const;

  std::uint64_t requests_answered() const;
  std::uint64_t samples_streamed() const;
  // Requests for a device the slave does not serve, left unanswered (another slave's, or a flood's).
  std::uint64_t requests_ignored() const;
  // Requests refused because another run held the cell (docs/devices.md, "One run at a time").
  std::uint64_t requests_refused_held() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace slp
