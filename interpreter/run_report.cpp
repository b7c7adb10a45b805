#include "interpreter/run_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <ostream>

#include "language/json.hpp"
#include "language/run_events.hpp"
#include "runtime/vector6.hpp"

namespace slp {

namespace {

std::string pair_state_name(const ServoPair& pair) {
  return pair.state ? pair.state->name() : (pair.actuator ? pair.actuator->name() : std::string());
}

// Components the pair's sensor measures (H = 1), or all six before any cycle.
std::vector<int> measured(const ServoPair& pair) {
  std::vector<int> components;
  for (int i = 0; i < 6; ++i) {
    if (pair.filter.measurement_matrix()[i] != 0.0) components.push_back(i);
  }
  return components;
}

}  // namespace

std::string alarm_report(const std::vector<std::pair<std::uint64_t, Alarm>>& alarms, bool with_seeds) {
  if (alarms.empty()) return {};
  struct Count {
    std::string subject;
    std::size_t times = 0;
    std::uint64_t first_seed = 0;
    int first_cycle = 0;
  };
  std::vector<Count> counts;  // in the order first raised
  for (const auto& [seed, alarm] : alarms) {
    const std::string subject = alarm_subject(alarm);
    auto found =
        std::find_if(counts.begin(), counts.end(), [&](const Count& c) { return c.subject == subject; });
    if (found == counts.end()) {
      counts.push_back({subject, 0, seed, alarm.program_cycle});
      found = counts.end() - 1;
    }
    ++found->times;
  }
  std::string out = fmt::format("  {} alarm{}:\n", alarms.size(), alarms.size() == 1 ? "" : "s");
  for (const Count& c : counts) {
    out +=
        fmt::format("    {}: {} time{}, first in cycle {}{}\n", c.subject, c.times, c.times == 1 ? "" : "s",
                    c.first_cycle, with_seeds ? fmt::format(" of seed {}", c.first_seed) : "");
  }
  return out;
}

void write_six(JsonWriter& w, const Vector6& v) {
  w.begin_array();
  for (int i = 0; i < 6; ++i) w.value(v[i]);
  w.end_array();
}

std::string promise_line(const PairStatistics& s) {
  if (s.readings_total == 0 && s.within_samples == 0 && s.confidence_samples == 0) return {};
  std::string line = fmt::format("    readings {:.3g} mean", s.readings_mean());
  if (s.within_samples > 0) {
    line += fmt::format("; within tolerance {:.1f} % of {} end{}", 100.0 * s.within_share(), s.within_samples,
                        s.within_samples == 1 ? "" : "s");
  }
  if (s.confidence_samples > 0) {
    line += fmt::format("; confidence {:.3g} mean", s.confidence_mean());
    if (s.unconfirmed > 0) line += fmt::format(", {} short", s.unconfirmed);
  }
  if (s.gated > 0) line += fmt::format("; {} reading{} gated", s.gated, s.gated == 1 ? "" : "s");
  for (int i = 0; i < 6; ++i) {  // a fused servo's: this sensor's share of the readings' weight
    if (s.share_samples[i] > 0.0) {
      line += fmt::format("; share in {} {:.3g} mean", component_names[static_cast<std::size_t>(i)],
                          s.share_total[i] / s.share_samples[i]);
    }
  }
  return line + '\n';
}

void write_promise(JsonWriter& w, const PairStatistics& s) {
  w.key("readings")
      .begin_object()
      .key("mean")
      .value(s.readings_mean())
      .key("total")
      .value(static_cast<double>(s.readings_total));
  w.end_object();
  w.key("within_tolerance");
  if (s.within_samples > 0) {
    w.begin_object().key("share").value(s.within_share()).key("ends").value(s.within_samples);
    w.end_object();
  } else {
    w.null();
  }
  w.key("confidence");
  if (s.confidence_samples > 0) {
    w.begin_object().key("mean").value(s.confidence_mean()).key("short").value(s.unconfirmed);
    w.end_object();
  } else {
    w.null();
  }
  if (s.gated > 0) w.key("gated").value(static_cast<double>(s.gated));
  if (s.share_samples.isZero(0.0)) return;
  w.key("share").begin_array();  // fused servos: the mean share per component, null where none
  for (int i = 0; i < 6; ++i) {
    if (s.share_samples[i] > 0.0) {
      w.value(s.share_total[i] / s.share_samples[i]);
    } else {
      w.null();
    }
  }
  w.end_array();
}

void add_promise(PairStatistics& into, const PairStatistics& from) {
  into.cycles += from.cycles;
  into.readings_total += from.readings_total;
  into.within_samples += from.within_samples;
  into.within_tolerance += from.within_tolerance;
  into.confidence_samples += from.confidence_samples;
  into.confidence_total += from.confidence_total;
  into.unconfirmed += from.unconfirmed;
  into.share_samples += from.share_samples;
  into.share_total += from.share_total;
  into.gated += from.gated;
}

void write_pair(JsonWriter& w, const PairSummary& p) {
  w.begin_object();
  w.key("state").value(p.state);
  w.key("sensor").value(p.sensor);
  w.key("cycles").value(p.cycles);
  w.key("iterations").begin_object().key("mean").value(p.iterations_mean).key("max").value(p.iterations_max);
  w.end_object();
  w.key("servo_time_s")
      .begin_object()
      .key("mean")
      .value(p.servo_time_mean_s)
      .key("max")
      .value(p.servo_time_max_s);
  w.end_object();
  w.key("K");
  write_six(w, p.K);
  w.key("P");
  write_six(w, p.P);
  w.key("v");
  write_six(w, p.v);
  w.key("u");
  write_six(w, p.u);
  w.key("final_error");
  if (p.has_error) {
    w.begin_object().key("rms");
    write_six(w, p.error_rms);
    w.key("max_abs");
    write_six(w, p.error_max_abs);
    if (p.rms_spread_over_seeds) {
      w.key("rms_spread_over_seeds");
      write_six(w, *p.rms_spread_over_seeds);
    }
    w.end_object();
  } else {
    w.null();
  }
  write_promise(w, p.promise);
  w.end_object();
}

void write_alarm(JsonWriter& w, const Alarm& a, std::optional<std::uint64_t> seed) {
  w.begin_object();
  if (seed) w.key("seed").value(static_cast<double>(*seed));
  w.key("cycle").value(a.program_cycle);
  w.key("kind").value(to_string(a.kind));
  w.key("name").value(a.name);
  w.key("component").value(component_names[static_cast<std::size_t>(a.component)]);
  w.key("value").value(a.value);
  w.key("initial").value(a.initial);
  w.key("message").value(a.message());
  w.end_object();
}

void write_event_counts(JsonWriter& w, const std::vector<long long>& counts) {
  w.key("events").begin_object();
  for (int k = 0; k < event_kind_count; ++k) {
    const auto i = static_cast<std::size_t>(k);
    w.key(to_string(static_cast<EventKind>(k))).value(static_cast<double>(i < counts.size() ? counts[i] : 0));
  }
  w.end_object();
}

std::string summary_json(const RunDescription& run, const Engine& engine) {
  JsonWriter w;
  w.begin_object();
  w.key("program").value(run.program);
  w.key("cycles").value(run.cycles);
  w.key("seeds")
      .begin_array()
      .value(static_cast<double>(run.first_seed))
      .value(static_cast<double>(run.last_seed));
  w.end_array();
  w.key("weighting").value(run.weighting);
  w.key("feedback").value(run.feedback);
  w.key("estimator").value(run.estimator);
  w.key("pairs").begin_array();
  for (const ServoPair* pair : engine.pairs()) {
    const PairStatistics& s = pair->statistics;
    PairSummary p;
    p.state = pair_state_name(*pair);
    p.sensor = pair->sensor ? pair->sensor->name() : "";
    p.cycles = s.cycles;
    p.iterations_mean = s.iterations_mean();
    p.iterations_max = s.iterations_max;
    p.servo_time_mean_s = s.servo_time_mean_s();
    p.servo_time_max_s = s.servo_time_max_s;
    p.K = pair->filter.gain();
    p.P = pair->filter.reported_covariance();
    p.v = pair->filter.measurement_noise();
    p.u = pair->filter.system_noise();
    p.has_error = run.simulated && s.error_samples > 0;
    p.error_rms = s.error_rms();
    p.error_max_abs = s.error_max_abs;
    p.promise = s;
    write_pair(w, p);
  }
  w.end_array();
  w.key("alarms").begin_array();
  for (const Alarm& a : engine.alarms()) write_alarm(w, a);
  w.end_array();
  write_event_counts(w, run.event_counts);
  w.key("simulated_time_s");
  if (const auto t = engine.simulated_time_s()) {
    w.value(*t);
  } else {
    w.null();
  }
  w.key("wall_time_s").value(run.wall_time_s);
  w.end_object();
  return w.text();
}

std::string human_report(const RunDescription& run, const Engine& engine) {
  std::string out = fmt::format("{}: {} cycle{}, weighting {}, feedback {}", run.program, run.cycles,
                                run.cycles == 1 ? "" : "s", run.weighting_description, run.feedback);
  // Tenths of a second; from a million seconds on (11 days), six significant digits: `WAIT 1e308
  // SECONDS` reads 1e+308 s, not 309 digits (issue 24).
  if (const auto t = engine.simulated_time_s()) {
    out += *t < 1e6 ? fmt::format(", simulated time {:.1f} s", *t)
                    : fmt::format(", simulated time {:.6g} s", *t);
  }
  out += '\n';
  for (const ServoPair* pair : engine.pairs()) {
    const PairStatistics& s = pair->statistics;
    out +=
        fmt::format("  ({}, {}): {} cycle{}, iterations {:.2f} mean / {} max, servo time {:.2f} s mean\n",
                    pair_state_name(*pair), pair->sensor ? pair->sensor->name() : "", s.cycles,
                    s.cycles == 1 ? "" : "s", s.iterations_mean(), s.iterations_max, s.servo_time_mean_s());
    for (const int i : measured(*pair)) {
      std::string line =
          fmt::format("    {}: K {:.3g}, P {:.3g}", component_names[static_cast<std::size_t>(i)],
                      pair->filter.gain()[i], pair->filter.reported_covariance()[i]);
      if (run.simulated && s.error_samples > 0) {
        line += fmt::format(", final error {:.3g} RMS / {:.3g} max", s.error_rms()[i], s.error_max_abs[i]);
      }
      out += line + '\n';
    }
    out += promise_line(s);
  }
  std::vector<std::pair<std::uint64_t, Alarm>> alarms;
  for (const Alarm& a : engine.alarms()) alarms.emplace_back(run.first_seed, a);
  out += alarm_report(alarms, false);
  return out;
}

void print_run_report(std::ostream& out, const RunDescription& run, const Engine& engine, bool json) {
  if (json) {
    out << summary_json(run, engine) << '\n';
  } else {
    out << human_report(run, engine);
  }
}

}  // namespace slp
