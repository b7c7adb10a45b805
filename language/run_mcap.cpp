#include "language/run_mcap.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "language/json.hpp"
#include "language/run_trace.hpp"

namespace slp {

McapTrace::McapTrace(std::ostream& out) : mcap_(out, "slp") {}

std::string McapTrace::pair_schema() {
  std::string properties = R"("cycle": {"type": "integer"}, "time_s": {"type": "number"})";
  for (const std::string& q : TraceWriter::quantities()) {
    properties += fmt::format(R"(, "{}": {{"type": "number"}})", q);
  }
  return fmt::format(
      R"({{"$schema": "https://json-schema.org/draft/2020-12/schema", "title": "slp servo cycle", )"
      R"("description": "One servo cycle of a (state, sensor) pair: the trace's row (docs/commands.md, The trace); )"
      R"(a quantity not known is left out", "type": "object", "properties": {{{}}}}})",
      properties);
}

double McapTrace::now_s() const {
  if (const std::optional<double> simulated = clock_ ? clock_() : std::nullopt) return *simulated;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
}

void McapTrace::publish(std::uint16_t topic, double time_s, std::string_view json) {
  const double ns = std::max(0.0, std::round(time_s * 1e9));
  mcap_.write(topic, static_cast<std::uint64_t>(ns), json);
}

void McapTrace::servo_cycle(const ServoRecord& r) {
  const std::string state = r.state ? r.state->name() : (r.actuator ? r.actuator->name() : "");
  const std::string pair = state + "/" + (r.sensor ? r.sensor->name() : "");
  auto topic = topics_.find(pair);
  if (topic == topics_.end()) {
    topic = topics_.emplace(pair, add_topic("/pair/" + pair, "slp.ServoCycle", pair_schema())).first;
  }
  const double time_s = now_s();
  std::string json = fmt::format(R"({{"cycle": {}, "time_s": {})", r.program_cycle, json_number(time_s));
  const std::vector<std::string> names = TraceWriter::quantities();
  const std::vector<std::string> values = TraceWriter::values(r);
  for (std::size_t i = 0; i < names.size(); ++i) {
    // An unknown quantity (empty in the trace) is left out; a number JSON cannot say, too.
    if (!values[i].empty() && values[i] != "null") json += fmt::format(R"(, "{}": {})", names[i], values[i]);
  }
  json += '}';
  publish(topic->second, time_s, json);
}

}  // namespace slp
