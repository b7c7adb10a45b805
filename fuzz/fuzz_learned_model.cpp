// Fuzz target: the learned-model reader (runtime/learned_model.hpp). A model that parses is
// written out and read back (the two texts must be the same), then restored into an engine on
// the lay-up cell as `slp run --resume` would, which moves and feeds forward once on it.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

#include "fuzz/fuzz_support.hpp"
#include "runtime/engine.hpp"
#include "runtime/learned_model.hpp"
#include "runtime/simulated_cell.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  slp::fuzz::layup_cell();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace slp;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  LearnedModel model;
  try {
    model = parse_learned_model(text, "fuzz.model");
  } catch (const LearnedModelError&) {
    return 0;
  }
  // What the writer writes, the reader reads back to the same model.
  const std::string written = format_learned_model(model);
  const std::string rewritten = format_learned_model(parse_learned_model(written, "fuzz.model (written)"));
  if (written != rewritten) {
    std::fprintf(stderr, "fuzz: a learned model does not read back as written:\n%s\n---\n%s\n",
                 written.c_str(), rewritten.c_str());
    std::abort();
  }

  const fuzz::LayupCell& layup = fuzz::layup_cell();
  const InstalledTask& task = *layup.cell.task;
  StateTable states = *layup.cell.states;
  SimulatedCell simulation(task, states, 1);
  Engine engine(task, states, simulation, &simulation, EngineOptions{});
  try {
    engine.restore(model);
  } catch (const LearnedModelError&) {
    return 0;
  }
  try {
    engine.begin_program_cycle(1);
    State& start = *states.find("start");
    engine.move_to(*task.find_actuator("puma"), start);
    engine.feed_forward(*task.find_sensor("camera"), 0, 128, start);
    engine.end_program_cycle();
  } catch (const std::exception&) {  // a servo or device error the restored model leads to
  }
  (void)format_learned_model(engine.learned_model());
  return 0;
}
