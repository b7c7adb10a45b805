// The servo engine's work per feedback iteration (model.md §5: read, correct, weight, move, record),
// reported as iterations per second, with the heap allocations made per iteration.
//
//   engine_bench --benchmark_counters_tabular=true
//
// With SLP_BENCH_SERVOS=N in the environment each benchmark runs exactly N servos (after its 20
// warm ones), so that an instruction count is the same from run to run, whatever the load:
//
//   SLP_BENCH_SERVOS=3000 valgrind --tool=callgrind --toggle-collect='slp::Engine::Impl::Servo::run(*'
//       engine_bench --benchmark_filter='engine_only/'
//
// BM_iteration_simulated runs on the simulated cell (its readings and truth are part of the cost);
// BM_iteration_engine_only on a minimal perfect-world device, so that what remains is the engine's
// own work. Both servo a line camera with measurement noise, zero tolerance and an exact arm, so a
// servo stops only when a whole-pixel reading equals the set-point: about 25 iterations each, and
// the per-servo bookkeeping (one Kalman cycle, noise split, feedback, record) is included, spread
// over them. The simulated clock is never waited for.

#include <benchmark/benchmark.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <string>

#include "runtime/engine.hpp"
#include "runtime/simulated_cell.hpp"

// Heap allocations counted by replacing the global operator new: the only way to see them, and
// why this one counter is global (bench only; the library has none). GCC cannot see that the
// replaced delete pairs with the replaced new once both are inlined, hence the pragma.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
static std::atomic<long long> heap_allocations{0};

void* operator new(std::size_t size) {
  heap_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace slp {
namespace {

InstalledTask bench_task() {
  InstalledTask task;
  Sensor camera("cam", SensorMounting::dynamic_sensor, 10, 1, 1, {"edge"},
                {{Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero()}}, Vector6{0.1, 0, 0, 0, 0, 0});
  camera.set_size_function([](double error) { return error / 10; });  // 10 px per mm
  camera.set_range("edge", 1, 255);
  task.add_sensor(std::move(camera));
  task.add_actuator(Actuator("arm", 20, {0, 0}, {0.1, 0.005}));  // exact: no stop below resolution
  task.add_relationship("arm", "cam", Eigen::Matrix4d::Identity());
  return task;
}

StateTable bench_states() {
  StateTable states;
  states.add(State("P", Correction(Vector6{0, 0, 20, 0, 0, 0}), Vector6{1, 0, 0, 0, 0, 0}, Vector6::Zero()));
  states.teach("P", Pose(100, 0, 50, 0, 0, 0));
  return states;
}

// A perfect world with the camera's edge at x = 100 and readings of measurement noise 1 mm²,
// drawn by a xorshift generator and a cheap sum of uniforms: as little device work as a reading
// and a move can cost.
class MinimalCell final : public Devices {
 public:
  SensorReply read(const SensorRequest&) override {
    SensorReply reply;
    reply.count = 1;
    reply.values[0] = std::round(128 - 10 * (100 - x_ + noise()));
    return reply;
  }
  ActuatorReply command(const ActuatorRequest& request) override {
    if (request.command == ActuatorCommand::move_by) x_ += request.correction.translation.x();
    if (request.command == ActuatorCommand::move_to_state ||
        request.command == ActuatorCommand::move_to_state_line) {
      x_ = request.pose.vector()[0];
    }
    return {device_success, Pose(x_, 0, 50, 0, 0, 0)};
  }

 private:
  double uniform() {
    state_ ^= state_ << 13;
    state_ ^= state_ >> 7;
    state_ ^= state_ << 17;
    return static_cast<double>(state_ >> 11) * 0x1.0p-53;
  }
  double noise() { return (uniform() + uniform() + uniform() + uniform() - 2.0) * std::sqrt(3.0); }
  std::uint64_t state_ = 0x9e3779b97f4a7c15ULL;
  double x_ = 0;
};

// Counts the iterations of every servo cycle.
class IterationCounter final : public EngineObserver {
 public:
  long long iterations = 0;
  void servo_cycle(const ServoRecord& record) override { iterations += record.iterations; }
};

// `guarded`: every servo watched by a safety level on the camera's reading that is never passed
// (language.md, *SAFETY*): one more reading after every correction move, and no allocation.
void run(benchmark::State& state, Devices& devices, SimulationControl* simulation, const InstalledTask& task,
         StateTable& states, bool guarded = false) {
  EngineOptions options;
  options.iteration_limit = 1'000'000;
  Engine engine(task, states, devices, simulation, options);
  IterationCounter counter;
  engine.set_observer(&counter);
  const Actuator& arm = *task.find_actuator("arm");
  const ServoCondition edge{task.find_sensor("cam"), 0, 128};
  MotionGuard level;
  const Sensor& camera = *task.find_sensor("cam");
  level.stop = [&engine, &camera] {
    if (engine.read(camera, 0) > 1000) throw ServoError(ServoError::Kind::safety_level, "never");
    return false;
  };
  const MotionGuard* guard = guarded ? &level : nullptr;
  engine.move_to(arm, *states.find("P"));
  for (int warm = 0; warm < 20; ++warm) engine.servo(arm, std::span(&edge, 1), guard);  // pairs, buffers

  counter.iterations = 0;
  const long long allocations_before = heap_allocations.load();
  for (auto _ : state) engine.servo(arm, std::span(&edge, 1), guard);
  const long long allocations = heap_allocations.load() - allocations_before;

  state.SetItemsProcessed(counter.iterations);
  state.counters["iterations/s"] =
      benchmark::Counter(static_cast<double>(counter.iterations), benchmark::Counter::kIsRate);
  state.counters["iterations/servo"] =
      static_cast<double>(counter.iterations) / static_cast<double>(state.iterations());
  state.counters["allocations/iteration"] =
      static_cast<double>(allocations) / static_cast<double>(std::max(1LL, counter.iterations));
  state.counters["allocations/servo"] =
      static_cast<double>(allocations) / static_cast<double>(state.iterations());
}

void iteration_simulated(benchmark::State& state) {
  const InstalledTask task = bench_task();
  StateTable states = bench_states();
  SimulatedCell cell(task, states, 1);
  cell.simulate_measurement_noise("cam", Vector6{1, 0, 0, 0, 0, 0});
  cell.simulate_system_noise("P", Vector6::Zero(), Vector6::Zero());
  run(state, cell, &cell, task, states);
}
void iteration_engine_only(benchmark::State& state) {
  const InstalledTask task = bench_task();
  StateTable states = bench_states();
  MinimalCell cell;
  run(state, cell, nullptr, task, states);
}
void iteration_engine_only_guarded(benchmark::State& state) {
  const InstalledTask task = bench_task();
  StateTable states = bench_states();
  MinimalCell cell;
  run(state, cell, nullptr, task, states, true);
}
}  // namespace
}  // namespace slp

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  const char* servos = std::getenv("SLP_BENCH_SERVOS");
  const auto add = [servos](const char* name, void (*function)(benchmark::State&)) {
    benchmark::internal::Benchmark* b = benchmark::RegisterBenchmark(name, function);
    if (servos) b->Iterations(std::stoll(servos));
  };
  add("BM_iteration_simulated", slp::iteration_simulated);
  add("BM_iteration_engine_only", slp::iteration_engine_only);
  add("BM_iteration_engine_only_guarded", slp::iteration_engine_only_guarded);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
