#include "interpreter/report_page.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <ostream>

#include "interpreter/svg_plot.hpp"
#include "runtime/file_system.hpp"
#include "runtime/vector6.hpp"

namespace slp {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr const char* component_colors[6] = {"#1f77b4", "#ff7f0e", "#2ca02c",
                                             "#d62728", "#9467bd", "#8c564b"};
constexpr std::size_t max_event_rows = 400;  // the events table's; the timeline shows every one

const char* unit(int c) { return c < 3 ? "mm" : "deg"; }
const char* squared_unit(int c) { return c < 3 ? "mm²" : "deg²"; }
std::string component(int c) { return std::string(component_names[static_cast<std::size_t>(c)]); }

// A pair's rows of one run, with each row's place on the cycle axis: the servos of a program cycle
// spread over [cycle, cycle + 1) in their order (a STRAIGHT motion's ten servos, say).
struct PairRows {
  std::string state, sensor;
  std::optional<Vector6> tolerance;
  std::vector<const ServoRow*> rows;
  std::vector<double> x;
  std::vector<int> slot;  // the row's index within its cycle
};

std::vector<PairRows> pairs_of(const RunHistory& run) {
  std::vector<PairRows> pairs;
  for (const ServoRow& row : run.rows()) {
    const HistoryPair& pair = run.pair(row);
    auto found = std::find_if(pairs.begin(), pairs.end(), [&](const PairRows& p) {
      return p.state == pair.state && p.sensor == pair.sensor;
    });
    if (found == pairs.end()) {
      pairs.push_back({pair.state, pair.sensor, pair.tolerance, {}, {}, {}});
      found = pairs.end() - 1;
    }
    found->rows.push_back(&row);
  }
  for (PairRows& p : pairs) {
    std::map<int, int> per_cycle;
    for (const ServoRow* row : p.rows) ++per_cycle[row->cycle];
    std::map<int, int> seen;
    for (const ServoRow* row : p.rows) {
      const int k = seen[row->cycle]++;
      p.slot.push_back(k);
      p.x.push_back(row->cycle + static_cast<double>(k) / per_cycle[row->cycle]);
    }
  }
  return pairs;
}

// The components a pair's sensor measures: where the state filter gives an uncertainty (it gives
// none where nothing measures), else, with the published equations, where the gain is not 0.
std::vector<int> measured(const std::vector<const ServoRow*>& rows) {
  const auto sd_in = [&rows](int c) {
    return std::any_of(rows.begin(), rows.end(),
                       [c](const ServoRow* r) { return r->sd && std::isfinite((*r->sd)[c]); });
  };
  const bool filter =
      std::any_of(rows.begin(), rows.end(), [](const ServoRow* r) { return r->sd.has_value(); });
  std::vector<int> components;
  for (int c = 0; c < 6; ++c) {
    const bool gain =
        std::any_of(rows.begin(), rows.end(), [c](const ServoRow* r) { return r->gain[c] != 0.0; });
    if (filter ? sd_in(c) : gain) components.push_back(c);
  }
  return components;
}

// Whether an alarm is about the pair: its sensor, its state, or the servo of the two.
bool about(const Alarm& alarm, const std::string& state, const std::string& sensor) {
  return alarm.name == sensor || alarm.name == state || alarm.name == state + " with " + sensor;
}

// The marks of a pair's plots: its alarms and every fault, at their cycles.
std::vector<PlotMark> marks_of(const RunHistory& run, const std::string& state, const std::string& sensor) {
  std::vector<PlotMark> marks;
  for (const Alarm& a : run.alarms()) {
    if (about(a, state, sensor))
      marks.push_back(
          {double(a.program_cycle), fmt::format("cycle {}: {}", a.program_cycle, a.message()), "#e377c2"});
  }
  for (const RunEvent& e : run.events()) {
    if (e.kind == EventKind::fault)
      marks.push_back(
          {double(e.cycle), fmt::format("cycle {}: fault at {}: {}", e.cycle, e.site, e.what), "#d62728"});
  }
  return marks;
}

std::string marks_label(const std::vector<PlotMark>& marks) {
  if (marks.empty()) return {};
  const bool faults =
      std::any_of(marks.begin(), marks.end(), [](const PlotMark& m) { return m.color == "#d62728"; });
  const bool alarms =
      std::any_of(marks.begin(), marks.end(), [](const PlotMark& m) { return m.color != "#d62728"; });
  return faults && alarms ? "alarm / fault" : faults ? "fault" : "alarm";
}

std::string pair_title(const std::string& state, const std::string& sensor) {
  return fmt::format("({}, {})", state, sensor);
}

// --- One run

// A pair's plots of the true error against the tolerance band, with the uncertainty, one a
// measured component.
void append_error_plots(std::string& html, const PairRows& p, const std::vector<int>& components,
                        const std::vector<PlotMark>& marks, const std::string& label) {
  for (const int c : components) {
    Plot plot;
    plot.title =
        fmt::format("{}: true error and uncertainty in {}", pair_title(p.state, p.sensor), component(c));
    plot.x_label = "program cycle";
    plot.y_label = fmt::format("{} ({})", component(c), unit(c));
    PlotBand tolerance{"tolerance ±", {}, {}, {}, "#2ca02c", 0.18};
    PlotSeries error{"true error", {}, {}, component_colors[c], false, false};
    PlotSeries sd_high{"uncertainty ±1 sd", {}, {}, "#555555", false, true};
    PlotSeries sd_low{"", {}, {}, "#555555", false, true};
    for (std::size_t i = 0; i < p.rows.size(); ++i) {
      const ServoRow& r = *p.rows[i];
      const double x = p.x[i];
      if (p.tolerance) {
        tolerance.x.push_back(x);
        tolerance.low.push_back(-(*p.tolerance)[c]);
        tolerance.high.push_back((*p.tolerance)[c]);
      }
      error.x.push_back(x);
      error.y.push_back(r.error ? (*r.error)[c] : nan);
      const double sd = r.sd ? (*r.sd)[c] : nan;
      sd_high.x.push_back(x), sd_high.y.push_back(sd);
      sd_low.x.push_back(x), sd_low.y.push_back(-sd);
    }
    if (!tolerance.x.empty()) plot.bands.push_back(std::move(tolerance));
    if (std::any_of(error.y.begin(), error.y.end(), [](double v) { return std::isfinite(v); })) {
      plot.series.push_back(std::move(error));
    }
    if (std::any_of(sd_high.y.begin(), sd_high.y.end(), [](double v) { return std::isfinite(v); })) {
      plot.series.push_back(std::move(sd_high));
      plot.series.push_back(std::move(sd_low));
    }
    plot.marks = marks;
    plot.marks_label = label;
    append_svg_plot(html, plot);
  }
}

void append_run_pair_section(std::string& html, const RunHistory& run, const PairRows& p) {
  const std::vector<int> components = measured(p.rows);
  const std::vector<PlotMark> marks = marks_of(run, p.state, p.sensor);
  const std::string label = marks_label(marks);
  html += "<section class=\"pair\">\n<h2>";
  append_html_escaped(html, pair_title(p.state, p.sensor));
  html += "</h2>\n";
  html += fmt::format("<p>{} servo{}; measured component{}: {}.</p>\n", p.rows.size(),
                      p.rows.size() == 1 ? "" : "s", components.size() == 1 ? "" : "s", [&] {
                        std::string s;
                        for (const int c : components) s += (s.empty() ? "" : " ") + component(c);
                        return s.empty() ? std::string("none") : s;
                      }());
  append_error_plots(html, p, components, marks, label);
  Plot gain;
  gain.title = fmt::format("{}: gain K", pair_title(p.state, p.sensor));
  gain.x_label = "program cycle";
  gain.y_label = "K (no unit)";
  Plot noise;
  noise.title = fmt::format("{}: measurement noise v (solid) and system noise u (dashed)",
                            pair_title(p.state, p.sensor));
  noise.x_label = "program cycle";
  noise.y_label = std::all_of(components.begin(), components.end(), [](int c) { return c < 3; })
                      ? "variance (mm²)"
                  : std::all_of(components.begin(), components.end(), [](int c) { return c >= 3; })
                      ? "variance (deg²)"
                      : "variance (mm²; deg² for o a t)";
  for (const int c : components) {
    PlotSeries k{fmt::format("K {}", component(c)), p.x, {}, component_colors[c], false, false};
    PlotSeries v{
        fmt::format("v {} ({})", component(c), squared_unit(c)), p.x, {}, component_colors[c], false, false};
    PlotSeries u{fmt::format("u {}", component(c)), p.x, {}, component_colors[c], false, true};
    for (const ServoRow* r : p.rows) {
      k.y.push_back(r->gain[c]);
      v.y.push_back(r->measurement_noise[c]);
      u.y.push_back(r->system_noise[c]);
    }
    gain.series.push_back(std::move(k));
    noise.series.push_back(std::move(v));
    noise.series.push_back(std::move(u));
  }
  gain.marks = noise.marks = marks;
  gain.marks_label = noise.marks_label = label;
  append_svg_plot(html, gain);
  append_svg_plot(html, noise);
  // A fused pair: its sensor's share of the fused estimate in each component the group measures.
  if (std::any_of(p.rows.begin(), p.rows.end(), [](const ServoRow* r) { return r->share.has_value(); })) {
    Plot shares;
    shares.title = fmt::format("{}: share of the fused estimate", pair_title(p.state, p.sensor));
    shares.x_label = "program cycle";
    shares.y_label = "share (0 to 1)";
    for (int c = 0; c < 6; ++c) {
      PlotSeries s{fmt::format("share {}", component(c)), p.x, {}, component_colors[c], false, false};
      for (const ServoRow* r : p.rows) s.y.push_back(r->share ? (*r->share)[c] : nan);
      if (std::any_of(s.y.begin(), s.y.end(), [](double v) { return std::isfinite(v); }))
        shares.series.push_back(std::move(s));
    }
    shares.marks = marks;
    shares.marks_label = label;
    append_svg_plot(html, shares);
  }
  Plot counts;
  counts.title = fmt::format("{}: readings and moves per servo", pair_title(p.state, p.sensor));
  counts.x_label = "program cycle";
  counts.y_label = "count per servo";
  PlotSeries readings{"sensor readings", p.x, {}, "#1f77b4", true, false};
  PlotSeries moves{"moves (iterations)", p.x, {}, "#ff7f0e", true, false};
  for (const ServoRow* r : p.rows) {
    readings.y.push_back(r->readings);
    moves.y.push_back(r->iterations);
  }
  counts.series.push_back(std::move(readings));
  counts.series.push_back(std::move(moves));
  counts.marks = marks;
  counts.marks_label = label;
  append_svg_plot(html, counts);
  html += "</section>\n";
}

// One entry of the timeline: an event of the history, or a servo's end from its row.
struct TimelineItem {
  double time_s = 0.0;
  EventKind kind = EventKind::servo_end;
  const RunEvent* event = nullptr;  // else `row`
  const ServoRow* row = nullptr;
};

// The run's events and its servos' ends in the order of simulated time (an event without a time,
// an alarm told at a cycle's end, at the last time before it).
std::vector<TimelineItem> timeline_items(const RunHistory& run) {
  std::vector<TimelineItem> items;
  double last = 0.0;
  for (const RunEvent& e : run.events()) {
    if (e.time_s) last = *e.time_s;
    items.push_back({last, e.kind, &e, nullptr});
  }
  for (const ServoRow& r : run.rows())
    items.push_back({r.time_s.value_or(0.0), EventKind::servo_end, nullptr, &r});
  std::stable_sort(items.begin(), items.end(),
                   [](const TimelineItem& a, const TimelineItem& b) { return a.time_s < b.time_s; });
  return items;
}

int item_cycle(const TimelineItem& item) { return item.event ? item.event->cycle : item.row->cycle; }
const std::string& item_site(const RunHistory& run, const TimelineItem& item) {
  return item.event ? item.event->site : run.sites()[item.row->site];
}
// What the item was, for people; `scratch` holds a servo's end, formatted from its row.
std::string_view item_what(const RunHistory& run, const TimelineItem& item, std::string& scratch) {
  if (item.event) return item.event->what;
  const ServoRow& r = *item.row;
  const HistoryPair& pair = run.pair(r);
  scratch.assign("servo of (");
  scratch += pair.state;
  scratch += ", ";
  scratch += pair.sensor;
  scratch += ") ended: ";
  append_integer(scratch, r.readings);
  scratch += r.readings == 1 ? " reading, " : " readings, ";
  append_integer(scratch, r.iterations);
  scratch += r.iterations == 1 ? " move" : " moves";
  if (r.confidence) {
    scratch += ", confidence ";
    append_general(scratch, *r.confidence, 3);
  }
  return scratch;
}

// The events against simulated time, one row per kind, each event a dot that names itself on
// hovering (one dot per kind and pixel column, which counts the rest); then the first of them as a
// table.
// The first of the run's events as a table (the timeline draws every one).
void append_events_table(std::string& html, const RunHistory& run, const std::vector<TimelineItem>& items) {
  std::string scratch;
  html +=
      "<table class=\"events\">\n<tr><th>#</th><th>cycle</th><th>time "
      "(s)</th><th>kind</th><th>statement</th><th>what</th></tr>\n";
  for (std::size_t i = 0; i < items.size() && i < max_event_rows; ++i) {
    const TimelineItem& e = items[i];
    html += "<tr><td>";
    append_integer(html, static_cast<long long>(i + 1));
    html += "</td><td>";
    append_integer(html, item_cycle(e));
    html += "</td><td>";
    append_fixed(html, e.time_s, 2);
    html += "</td><td>";
    html += to_string(e.kind);
    html += "</td><td>";
    append_html_escaped(html, item_site(run, e));
    html += "</td><td>";
    append_html_escaped(html, item_what(run, e, scratch));
    html += "</td></tr>\n";
  }
  html += "</table>\n";
  if (items.size() > max_event_rows) {
    html += fmt::format(
        "<p>The table shows the first {} of {} events; `--events FILE.jsonl` writes every one.</p>\n",
        max_event_rows, items.size());
  }
}

void append_events_section(std::string& html, const RunHistory& run, const std::string& heading) {
  const std::vector<TimelineItem> items = timeline_items(run);
  html += "<section class=\"events\">\n<h2>";
  append_html_escaped(html, heading);
  html += "</h2>\n";
  if (items.empty()) {
    html += "<p>No events were recorded.</p>\n</section>\n";
    return;
  }
  std::vector<int> rows(event_kind_count, -1);
  std::vector<EventKind> kinds;
  for (const TimelineItem& e : items) rows[static_cast<std::size_t>(e.kind)] = 0;
  for (int k = 0; k < event_kind_count; ++k) {
    if (rows[static_cast<std::size_t>(k)] == 0) {
      rows[static_cast<std::size_t>(k)] = static_cast<int>(kinds.size());
      kinds.push_back(static_cast<EventKind>(k));
    }
  }
  const double t_end = std::max(items.back().time_s, 1e-9);
  const double left = 110, right = 14, top = 20, row_h = 18, width = 1140;
  const double height = top + row_h * static_cast<double>(kinds.size()) + 40;
  const auto px = [&](double t) { return left + t / t_end * (width - left - right); };
  html += fmt::format(
      "<svg class=\"timeline\" xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" "
      "viewBox=\"0 0 {0} {1}\" role=\"img\" aria-label=\"timeline of the events\">\n",
      width, height);
  html += fmt::format(
      "<text x=\"{}\" y=\"13\" font-size=\"13\" font-weight=\"bold\">Timeline of the events ({} in "
      "all)</text>\n",
      left, items.size());
  for (std::size_t k = 0; k < kinds.size(); ++k) {
    const double y = top + row_h * (static_cast<double>(k) + 0.5);
    html += fmt::format(
        "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"11\" text-anchor=\"end\">{}</text><line x1=\"{}\" "
        "y1=\"{:.1f}\" x2=\"{}\" y2=\"{:.1f}\" stroke=\"#eee\"/>\n",
        left - 6, y + 4, to_string(kinds[k]), left, y, width - right, y);
  }
  std::map<std::pair<int, long>, std::pair<std::size_t, std::size_t>> dots;  // -> (first item, count)
  for (std::size_t i = 0; i < items.size(); ++i) {
    const auto key =
        std::pair{rows[static_cast<std::size_t>(items[i].kind)], std::lround(px(items[i].time_s))};
    ++dots.try_emplace(key, i, 0).first->second.second;
  }
  std::vector<std::pair<std::size_t, std::size_t>> ordered;
  ordered.reserve(dots.size());
  for (const auto& [key, dot] : dots) ordered.push_back(dot);
  std::sort(ordered.begin(), ordered.end());
  std::string scratch;
  for (const auto& [i, n] : ordered) {
    const TimelineItem& e = items[i];
    const int k = rows[static_cast<std::size_t>(e.kind)];
    const bool bad = e.kind == EventKind::fault || e.kind == EventKind::alarm || e.kind == EventKind::raise;
    const std::string& site = item_site(run, e);
    html += "<circle class=\"event ";
    html += to_string(e.kind);
    html += "\" cx=\"";
    append_fixed(html, px(e.time_s), 1);
    html += "\" cy=\"";
    append_fixed(html, top + row_h * (k + 0.5), 1);
    html += bad ? "\" r=\"3\" fill=\"#d62728\"><title>cycle " : "\" r=\"3\" fill=\"#1f77b4\"><title>cycle ";
    append_integer(html, item_cycle(e));
    html += ", ";
    append_fixed(html, e.time_s, 2);
    html += " s";
    if (!site.empty()) {
      html += ", ";
      append_html_escaped(html, site);
    }
    html += ": ";
    append_html_escaped(html, item_what(run, e, scratch));
    if (n > 1) {
      html += " (and ";
      append_integer(html, static_cast<long long>(n - 1));
      html += " more here)";
    }
    html += "</title></circle>\n";
  }
  const double axis_y = top + row_h * static_cast<double>(kinds.size());
  html += fmt::format("<line x1=\"{0}\" y1=\"{1:.1f}\" x2=\"{2}\" y2=\"{1:.1f}\" stroke=\"#444\"/>\n", left,
                      axis_y, width - right);
  const std::vector<double> ticks = nice_ticks(0.0, t_end, 10);
  for (const double t : ticks) {
    html +=
        fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"10\" text-anchor=\"middle\">{:.6g}</text>\n",
                    px(t), axis_y + 13, t);
  }
  html += fmt::format(
      "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"11\" text-anchor=\"middle\">simulated time "
      "(s)</text>\n</svg>\n",
      left + (width - left - right) / 2, axis_y + 30);
  append_events_table(html, run, items);
  html += "</section>\n";
}

// --- A study: the spread over seeds

// One pair over the seeds: per place on the cycle axis (cycle, servo within it), every seed's value.
struct StudyPair {
  std::string state, sensor;
  std::optional<Vector6> tolerance;
  std::map<std::pair<int, int>, std::vector<const ServoRow*>> at;  // (cycle, slot) -> the seeds' rows
  std::vector<std::pair<std::uint64_t, Vector6>> seed_rms;         // each seed's RMS true error
  std::vector<const ServoRow*> all;
};

// The `q` quantile of `v`, sorted.
double quantile(const std::vector<double>& v, double q) {
  if (v.empty()) return nan;
  const double at = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(at));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (v[j] - v[i]) * (at - static_cast<double>(i));
}

void append_study_pair_section(std::string& html, const StudyPair& p, std::uint64_t seeds) {
  const std::vector<int> components = measured(p.all);
  html += fmt::format("<section class=\"pair\">\n<h2>{} over {} seeds</h2>\n",
                      html_escape(pair_title(p.state, p.sensor)), seeds);
  // Each place's x: the cycle plus the servo's share of the most servos any seed had in that cycle.
  std::map<int, int> per_cycle;
  for (const auto& [key, rows] : p.at) per_cycle[key.first] = std::max(per_cycle[key.first], key.second + 1);
  std::vector<double> xs;
  for (const auto& [key, rows] : p.at)
    xs.push_back(key.first + static_cast<double>(key.second) / per_cycle[key.first]);
  const auto spread_plot = [&](int c, const std::string& what, const std::string& y_label, auto value,
                               bool with_tolerance) {
    Plot plot;
    plot.title =
        fmt::format("{}: {} in {} over the seeds", pair_title(p.state, p.sensor), what, component(c));
    plot.x_label = "program cycle";
    plot.y_label = y_label;
    PlotBand range{"min to max", xs, {}, {}, component_colors[c], 0.15};
    PlotBand middle{"10 % to 90 %", xs, {}, {}, component_colors[c], 0.3};
    PlotSeries median{"median", xs, {}, component_colors[c], false, false};
    PlotBand tolerance{"tolerance ±", xs, {}, {}, "#2ca02c", 0.12};
    bool any_tolerance = false;
    for (const auto& [key, rows] : p.at) {
      std::vector<double> values;
      double tol = nan;
      for (const ServoRow* r : rows) {
        const double v = value(*r);
        if (std::isfinite(v)) values.push_back(v);
        if (p.tolerance) tol = (*p.tolerance)[c];
      }
      std::sort(values.begin(), values.end());
      range.low.push_back(quantile(values, 0.0)), range.high.push_back(quantile(values, 1.0));
      middle.low.push_back(quantile(values, 0.1)), middle.high.push_back(quantile(values, 0.9));
      median.y.push_back(quantile(values, 0.5));
      tolerance.low.push_back(-tol), tolerance.high.push_back(tol);
      any_tolerance = any_tolerance || std::isfinite(tol);
    }
    if (with_tolerance && any_tolerance) plot.bands.push_back(std::move(tolerance));
    plot.bands.push_back(std::move(range));
    plot.bands.push_back(std::move(middle));
    plot.series.push_back(std::move(median));
    append_svg_plot(html, plot);
  };
  for (const int c : components) {
    const bool errors =
        std::any_of(p.all.begin(), p.all.end(), [](const ServoRow* r) { return r->error.has_value(); });
    if (errors) {
      spread_plot(
          c, "true error", fmt::format("{} ({})", component(c), unit(c)),
          [c](const ServoRow& r) { return r.error ? (*r.error)[c] : nan; }, true);
    }
    spread_plot(
        c, "uncertainty (1 sd)", fmt::format("sd {} ({})", component(c), unit(c)),
        [c](const ServoRow& r) { return r.sd ? (*r.sd)[c] : nan; }, false);
    spread_plot(
        c, "gain K", "K (no unit)", [c](const ServoRow& r) { return r.gain[c]; }, false);
    // A fused pair: its sensor's share of the fused estimate, where the group measures c.
    const auto share = [c](const ServoRow& r) { return r.share ? (*r.share)[c] : nan; };
    if (std::any_of(p.all.begin(), p.all.end(), [&](const ServoRow* r) { return std::isfinite(share(*r)); }))
      spread_plot(c, "share of the fused estimate", "share (0 to 1)", share, false);
  }
  if (!p.seed_rms.empty()) {
    Plot rms;
    rms.title = fmt::format("{}: RMS of the true error per seed", pair_title(p.state, p.sensor));
    rms.x_label = "seed";
    rms.y_label = "RMS true error (mm; deg for o a t)";
    for (const int c : components) {
      PlotSeries s{fmt::format("{} ({})", component(c), unit(c)), {}, {}, component_colors[c], true, false};
      for (const auto& [seed, v] : p.seed_rms) s.x.push_back(static_cast<double>(seed)), s.y.push_back(v[c]);
      rms.series.push_back(std::move(s));
    }
    append_svg_plot(html, rms);
  }
  html += "</section>\n";
}

std::vector<StudyPair> study_pairs(const std::vector<const RunHistory*>& runs) {
  std::vector<StudyPair> pairs;
  for (const RunHistory* run : runs) {
    for (const PairRows& rows : pairs_of(*run)) {
      auto found = std::find_if(pairs.begin(), pairs.end(), [&](const StudyPair& p) {
        return p.state == rows.state && p.sensor == rows.sensor;
      });
      if (found == pairs.end()) {
        pairs.push_back({rows.state, rows.sensor, rows.tolerance, {}, {}, {}});
        found = pairs.end() - 1;
      }
      Vector6 sum = Vector6::Zero();
      int n = 0;
      for (std::size_t i = 0; i < rows.rows.size(); ++i) {
        const ServoRow* r = rows.rows[i];
        found->at[{r->cycle, rows.slot[i]}].push_back(r);
        found->all.push_back(r);
        if (r->error) sum += r->error->cast<double>().cwiseAbs2(), ++n;
      }
      if (n > 0) found->seed_rms.emplace_back(run->seed(), (sum / n).cwiseSqrt());
    }
  }
  return pairs;
}

constexpr const char* style = R"(<style>
body { font-family: sans-serif; margin: 1.5em; color: #222; max-width: 1200px; }
h1 { font-size: 1.4em; } h2 { font-size: 1.15em; margin-top: 1.6em; border-bottom: 1px solid #ccc; }
svg.plot { margin: 0.3em 0.6em 0.3em 0; background: #fff; border: 1px solid #eee; }
table.events { border-collapse: collapse; font-size: 0.85em; }
table.events td, table.events th { border: 1px solid #ddd; padding: 2px 6px; text-align: left; }
p.note { color: #555; font-size: 0.9em; }
</style>
)";

}  // namespace

std::string report_page(const ReportTitle& title, const std::vector<const RunHistory*>& runs) {
  const bool study = title.first_seed != title.last_seed || runs.size() > 1;
  const std::string seeds = study ? fmt::format("seeds {} to {}", title.first_seed, title.last_seed)
                                  : fmt::format("seed {}", title.first_seed);
  const std::string heading =
      fmt::format("{}: {}, weighting {}, feedback {}, {} cycle{}", title.program, seeds, title.weighting,
                  title.feedback, title.cycles, title.cycles == 1 ? "" : "s");
  std::string html;
  html.reserve(std::size_t{1} << 20);  // a page is a few hundred KB
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  // No favicon is fetched (an empty one inline): the page asks for nothing.
  html += "<link rel=\"icon\" href=\"data:,\">\n";
  html += fmt::format("<title>slp run {}</title>\n", html_escape(heading));
  html += style;
  html += "</head>\n<body>\n";
  html += fmt::format("<h1>slp run {}</h1>\n", html_escape(heading));
  html += fmt::format("<p class=\"outcome\">{}</p>\n", html_escape(title.outcome));
  html +=
      "<p class=\"note\">The true error is the simulator's: the actuator's true pose minus the state's true "
      "location after each servo (mm for x y z, degrees for o a t), within tolerance inside the green band. "
      "The "
      "uncertainty is the state filter's posterior standard deviation of that error (its ±1 sd dashed). Each "
      "program cycle's servos of a pair are spread across that cycle on the x axis. Hover over a mark or an "
      "event for what it was.</p>\n";
  if (runs.empty()) return html + "<p>Nothing ran.</p>\n</body>\n</html>\n";
  if (!study) {
    const RunHistory& run = *runs.front();
    std::size_t faults = 0;
    for (const RunEvent& e : run.events()) faults += e.kind == EventKind::fault;
    const std::size_t events = run.events().size() + run.rows().size();
    html += fmt::format("<p class=\"counts\">{} servo cycles, {} alarm{}, {} fault{}, {} event{}.</p>\n",
                        run.rows().size(), run.alarms().size(), run.alarms().size() == 1 ? "" : "s", faults,
                        faults == 1 ? "" : "s", events, events == 1 ? "" : "s");
    for (const PairRows& p : pairs_of(run)) append_run_pair_section(html, run, p);
    append_events_section(html, run, "Events");
  } else {
    html += fmt::format(
        "<p class=\"counts\">{} seeds; bands: the spread of the seeds at each servo (min to max, and "
        "10 % to 90 %), the line their median.</p>\n",
        runs.size());
    for (const StudyPair& p : study_pairs(runs)) append_study_pair_section(html, p, runs.size());
    append_events_section(html, *runs.front(), fmt::format("Events of seed {}", runs.front()->seed()));
  }
  html += "</body>\n</html>\n";
  return html;
}

ReportTitle report_title(const std::string& program, const RunOptions& options) {
  ReportTitle title;
  title.program = program == "-" ? "<stdin>" : program;
  title.first_seed = title.last_seed = options.seed;
  title.weighting = options.describe_weighting();
  title.feedback = std::string(to_string(options.effective_feedback()));
  title.cycles = options.cycles;
  return title;
}

int write_run_page(const std::string& program, const RunOptions& options, int cycles_completed, int status,
                   const RunHistory& history, std::ostream& err) {
  ReportTitle title = report_title(program, options);
  title.outcome = status == 0
                      ? fmt::format("{} of {} program cycles completed.", cycles_completed, options.cycles)
                      : fmt::format(
                            "The run stopped in cycle {} of {} (exit status {}); the page shows what "
                            "ran up to the stop.",
                            cycles_completed + 1, options.cycles, status);
  return write_report_page(*options.report_page, report_page(title, {&history}), err);
}

int write_report_page(const std::string& path, const std::string& page, std::ostream& err) {
  try {
    write_file_atomically(path, page);
    return 0;
  } catch (const AtomicWriteError& e) {
    err << fmt::format("{}: error: --report: cannot write: {}\n", path, e.what());
    return 2;
  }
}

}  // namespace slp
