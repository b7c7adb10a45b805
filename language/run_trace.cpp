#include "language/run_trace.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <ostream>

#include "language/json.hpp"
#include "runtime/vector6.hpp"

namespace slp {

TraceWriter::TraceWriter(std::ostream* trace, std::uint64_t seed, std::ostream& warnings, TraceFormat format)
    : trace_(trace), seed_(seed), warnings_(warnings), format_(format) {}

std::vector<std::string> TraceWriter::quantities() {
  std::vector<std::string> q{"iterations", "servo_time_s", "speed_in", "speed_out"};
  for (const std::string_view c : component_names) {
    for (const std::string_view name : {"K", "P", "v", "u", "r", "error"})
      q.push_back(fmt::format("{}_{}", name, c));
  }
  q.push_back("readings");
  for (const std::string_view c : component_names) q.push_back(fmt::format("sd_{}", c));
  q.push_back("confidence");
  for (const std::string_view c : component_names) q.push_back(fmt::format("share_{}", c));
  return q;
}

std::string TraceWriter::header() {
  std::string h = "seed,cycle,state,sensor";
  for (const std::string& q : quantities()) h += "," + q;
  return h;
}

std::vector<std::string> TraceWriter::values(const ServoRecord& r) {
  std::vector<std::string> v;
  v.reserve(48);
  v.push_back(fmt::format("{}", r.iterations));
  v.push_back(json_number(r.servo_time_s));
  v.push_back(json_number(r.speed_in));
  v.push_back(json_number(r.speed_out));
  for (int i = 0; i < 6; ++i) {
    v.push_back(json_number(r.gain[i]));
    v.push_back(json_number(r.covariance[i]));
    v.push_back(json_number(r.measurement_noise[i]));
    v.push_back(json_number(r.system_noise[i]));
    v.push_back(json_number(r.mean_system_error[i]));
    v.push_back(r.error ? json_number((*r.error)[i]) : "");
  }
  v.push_back(fmt::format("{}", r.readings));
  for (int i = 0; i < 6; ++i) {
    const bool known = r.sd && !std::isnan((*r.sd)[i]);
    v.push_back(known ? json_number((*r.sd)[i]) : "");
  }
  v.push_back(r.confidence ? json_number(*r.confidence) : "");
  for (int i = 0; i < 6; ++i) {  // a fused servo's: the pair's share of the reading information
    const bool known = r.share && !std::isnan((*r.share)[i]);
    v.push_back(known ? json_number((*r.share)[i]) : "");
  }
  return v;
}

void TraceWriter::servo_cycle(const ServoRecord& r) {
  if (!trace_) return;
  const std::string state = r.state ? r.state->name() : (r.actuator ? r.actuator->name() : "");
  const std::string sensor = r.sensor ? r.sensor->name() : "";
  if (format_ == TraceFormat::wide) {
    // One row a moment: a pair's cycle that ends when another's did joins its row; a second one
    // of the same pair, or a clock that did not move on, gets the next representable second, so
    // that time_s increases strictly (PlotJuggler's time axis).
    const std::string pair = state + "/" + sensor;
    const auto found = std::find(wide_pairs_.begin(), wide_pairs_.end(), pair);
    const std::size_t block = static_cast<std::size_t>(found - wide_pairs_.begin());
    if (found == wide_pairs_.end()) wide_pairs_.push_back(pair);
    const std::optional<double> simulated = clock_ ? clock_() : std::nullopt;
    double time_s = simulated
                        ? *simulated
                        : std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    if (!wide_rows_.empty()) {
      WideRow& last = wide_rows_.back();
      if (time_s <= last.time_s) {
        if (time_s == last.time_s && last.cycle == r.program_cycle && !last.pairs.count(block)) {
          last.pairs.emplace(block, values(r));
          return;
        }
        time_s = std::nextafter(last.time_s, std::numeric_limits<double>::infinity());
      }
    }
    WideRow row;
    row.time_s = time_s;
    row.cycle = r.program_cycle;
    row.pairs.emplace(block, values(r));
    wide_rows_.push_back(std::move(row));
    return;
  }
  std::string row = fmt::format("{},{},{},{}", seed_, r.program_cycle, state, sensor);
  for (const std::string& v : values(r)) {
    row += ',';
    row += v;
  }
  *trace_ << row << '\n';
}

void TraceWriter::finish() {
  if (!trace_ || format_ != TraceFormat::wide) return;
  const std::vector<std::string> names = quantities();
  std::string line = "time_s,cycle";
  for (const std::string& pair : wide_pairs_) {
    for (const std::string& q : names) line += fmt::format(",{}/{}", pair, q);
  }
  *trace_ << line << '\n';
  for (const WideRow& row : wide_rows_) {
    line = fmt::format("{},{}", json_number(row.time_s), row.cycle);
    for (std::size_t block = 0; block < wide_pairs_.size(); ++block) {
      const auto cells = row.pairs.find(block);
      for (std::size_t i = 0; i < names.size(); ++i) {
        line += ',';
        if (cells != row.pairs.end()) line += cells->second[i];
      }
    }
    *trace_ << line << '\n';
  }
  wide_rows_.clear();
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
