#pragma once
// `slp run --mcap FILE` (docs/commands.md, *Files other tools open*): the run's servo cycles as an
// MCAP file (language/mcap_writer.hpp) that Foxglove and PlotJuggler open: one topic per pair,
// `/pair/STATE/sensor`, a JSON message per cycle at its simulated time with the trace's numbers.
// The run's events are the topic `/events`, added by language/run_outputs.cpp with add_topic().

#include <chrono>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "language/mcap_writer.hpp"
#include "runtime/engine.hpp"

namespace slp {

class McapTrace final : public EngineObserver {
 public:
  explicit McapTrace(std::ostream& out);

  void servo_cycle(const ServoRecord& record) override;
  // Simulated seconds (none on a real cell: then the run's own seconds).
  void set_clock(std::function<std::optional<double>()> clock) { clock_ = std::move(clock); }

  // A topic of JSON messages described by `json_schema`; publish() writes on it.
  std::uint16_t add_topic(std::string_view topic, std::string_view schema_name,
                          std::string_view json_schema) {
    return mcap_.add_channel(topic, schema_name, json_schema);
  }
  void publish(std::uint16_t topic, double time_s, std::string_view json);
  // The simulated seconds now, as the pairs' messages are stamped.
  double now_s() const;
  void finish() { mcap_.finish(); }

  // The JSON Schema of a pair's messages.
  static std::string pair_schema();

 private:
  McapWriter mcap_;
  std::function<std::optional<double>()> clock_;
  std::map<std::string, std::uint16_t> topics_;  // by `STATE/sensor`
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
};

}  // namespace slp
