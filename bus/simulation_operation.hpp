#pragma once
// The simulator's side channel on the bus (runtime/simulation_control.hpp): one operation a
// request on `rt/slp/simulation_request`, by this number. Names travel in `names`, numbers in
// `values`; the reply's `values` carry what the call returns.

namespace slp {

enum class SimulationOperation : int {
  start = 1,  // names[0]: the seed in decimal; the slave builds its simulated cell afresh
  working_at = 2,
  set_point = 3,
  new_cycle = 4,
  teach = 5,  // values[0..5]: the taught pose
  index = 6,
  advance_working_copy = 7,
  end_indexing = 8,
  simulate_measurement_noise = 9,  // values[0..5]
  simulate_system_noise = 10,      // values[0..5] variance, values[6..11] mean
  simulate_actuator_noise = 11,    // values[0..5]
  simulate_offset = 12,            // values[0..5]
  simulate_failure = 13,           // values[0]: 1 failed, 0 recovered
  true_location = 14,              // reply values[0..5]
  true_pose = 15,                  // reply values[0..5]
  true_error = 16,                 // reply values[0..5]
  true_noise = 17,  // reply values[0..29]: system variance, mean, measurement, actuator, offset
  time = 18,        // reply values[0]: simulated seconds
  wait = 19,        // values[0]: seconds
};

}  // namespace slp
