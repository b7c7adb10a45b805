#include "language/run_trace.hpp"

#include <fmt/format.h>

#include <cmath>
#include <ostream>

#include "language/json.hpp"
#include "runtime/vector6.hpp"

namespace slp {

TraceWriter::TraceWriter(std::ostream* trace, std::uint64_t seed, std::ostream& warnings)
    : trace_(trace), seed_(seed), warnings_(warnings) {}

std::string TraceWriter::header() {
  std::string h = "seed,cycle,state,sensor,iterations,servo_time_s,speed_in,speed_out";
  for (const std::string_view c : component_names) {
    h += fmt::format(",K_{0},P_{0},v_{0},u_{0},r_{0},error_{0}", c);
  }
  h += ",readings";
  for (const std::string_view c : component_names) h += fmt::format(",sd_{}", c);
  h += ",confidence";
  return h;
}

void TraceWriter::servo_cycle(const ServoRecord& r) {
  if (!trace_) return;
  const std::string state = r.state ? r.state->name() : (r.actuator ? r.actuator->name() : "");
  std::string row = fmt::format("{},{},{},{},{},{},{},{}", seed_, r.program_cycle, state,
                                r.sensor ? r.sensor->name() : "", r.iterations, json_number(r.servo_time_s),
                                json_number(r.speed_in), json_number(r.speed_out));
  for (int i = 0; i < 6; ++i) {
    row += fmt::format(",{},{},{},{},{},{}", json_number(r.gain[i]), json_number(r.covariance[i]),
                       json_number(r.measurement_noise[i]), json_number(r.system_noise[i]),
                       json_number(r.mean_system_error[i]), r.error ? json_number((*r.error)[i]) : "");
  }
  row += fmt::format(",{}", r.readings);
  for (int i = 0; i < 6; ++i) {
    const bool known = r.sd && !std::isnan((*r.sd)[i]);
    row += fmt::format(",{}", known ? json_number((*r.sd)[i]) : "");
  }
  row += fmt::format(",{}", r.confidence ? json_number(*r.confidence) : "");
  *trace_ << row << '\n';
}

void TraceWriter::alarm(const Alarm& alarm) {
  // An estimate that hovers about the alarm's level crosses it again and again (27,935 times in
  // one run): the first crossing is told, the report counts them all.
  if (!warned_.insert(alarm_subject(alarm)).second) return;
  warnings_ << fmt::format("slp run: warning: cycle {}: {} (told once; the report counts every crossing)\n",
                           alarm.program_cycle, alarm.message());
}

std::string alarm_subject(const Alarm& alarm) {
  return fmt::format("{} `{}` in {}", to_string(alarm.kind), alarm.name,
                     component_names[static_cast<std::size_t>(alarm.component)]);
}

}  // namespace slp
