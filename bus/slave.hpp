#pragma once
// A slave on the bus (docs/devices.md, "Processes"): serves the slave protocol of a cell's
// Devices, and the simulator's side channel of a simulated cell, to whatever client asks. `slp
// slave` runs one around the simulated cell of its definition files.

#include <cstdint>
#include <functional>
#include <memory>

#include "bus/bus_options.hpp"
#include "runtime/simulated_cell.hpp"

namespace slp {

class Slave {
 public:
  // Builds the simulated cell for a seed: called for each client's `start`.
  using CellFactory = std::function<std::unique_ptr<SimulatedCell>(std::uint64_t seed)>;

  // Joins the bus (throws std::runtime_error when DDS refuses) with a cell of the default seed.
  Slave(const BusOptions& options, CellFactory factory);
  ~Slave();
  Slave(const Slave&) = delete;
  Slave& operator=(const Slave&) = delete;

  // Answers requests until `stop()` is true (asked every 50 ms at the latest).
  void serve(const std::function<bool()>& stop);
  // Answers what has arrived, waiting at most `seconds` for something; the number answered.
  int serve_once(double seconds);

  std::uint64_t requests_answered() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace slp
