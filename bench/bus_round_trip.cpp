// A servo iteration's round trip across processes (docs/devices.md, "Benchmark"): one reading and
// one relative move, each acknowledged, between this process and a slave process it forks, on
// loopback; beside it the same iteration on the in-process simulated cell. Prints the median and
// the 99th percentile in microseconds.
//   bus_round_trip [ITERATIONS (default 10000)] [DOMAIN (default 200)]
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "bus/dds_cell.hpp"
#include "bus/slave.hpp"
#include "runtime/simulated_cell.hpp"
#include "tests/runtime/layup_cell.hpp"

using namespace slp;
using Clock = std::chrono::steady_clock;

namespace {

// One feedback iteration of the lay-up cell: the camera's reading, then a small move of the puma.
template <class Cell>
double iteration_us(Cell& cell) {
  const auto start = Clock::now();
  const SensorReply reading = cell.read(SensorRequest{83, 10});
  const ActuatorReply ack =
      cell.command(ActuatorRequest::move_by(80, Correction(Vector6{0.01, 0, 0, 0, 0, 0})));
  const double us = std::chrono::duration<double, std::micro>(Clock::now() - start).count();
  if (reading.terminator != device_success || ack.code != device_success) {
    std::fprintf(stderr, "bus_round_trip: the cell answered %d / %d\n", reading.terminator, ack.code);
    std::exit(1);
  }
  return us;
}

void report(const char* what, std::vector<double> us) {
  std::sort(us.begin(), us.end());
  const auto at = [&](double q) {
    return us[static_cast<std::size_t>(q * static_cast<double>(us.size() - 1))];
  };
  std::printf("%-28s median %8.1f us   p99 %8.1f us   (%zu iterations)\n", what, at(0.5), at(0.99),
              us.size());
}

}  // namespace

int main(int argc, char** argv) {
  const int iterations = argc > 1 ? std::atoi(argv[1]) : 10000;
  BusOptions options;
  options.domain = argc > 2 ? static_cast<std::uint32_t>(std::atoi(argv[2])) : 200;
  const InstalledTask task = test::layup_task();
  const StateTable states = test::layup_states();

  // The slave, forked before this process touches DDS.
  const pid_t slave = fork();
  if (slave == 0) {
    Slave served(options,
                 [&](std::uint64_t seed) { return std::make_unique<SimulatedCell>(task, states, seed); });
    served.serve([] { return getppid() == 1; });
    std::_Exit(0);
  }

  SimulatedCell local(task, states);
  std::vector<double> in_process;
  for (int i = 0; i < iterations; ++i) in_process.push_back(iteration_us(local));

  std::vector<double> across;
  {
    DdsCell bus(options);
    bus.start(1);
    for (int i = 0; i < 100; ++i) iteration_us(bus);  // warm-up: discovery, caches
    for (int i = 0; i < iterations; ++i) across.push_back(iteration_us(bus));
  }
  kill(slave, SIGKILL);
  waitpid(slave, nullptr, 0);
  report("in process", in_process);
  report("across processes (DDS)", across);
  return 0;
}
