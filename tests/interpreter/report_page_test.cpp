// The report page of `slp run --report` (interpreter/report_page.hpp) and its plot writer
// (interpreter/svg_plot.hpp): what they draw, read back from their text. The page in a real browser
// is tests/report/browser_test.sh's.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

#include "interpreter/report_page.hpp"
#include "interpreter/svg_plot.hpp"

namespace slp {

// Occurrences of `what` in `text`.
std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

namespace {

// A history of `cycles` servos of (START, camera) measuring x, with an error that shrinks, and
// an alarm of the camera in cycle 2 and a fault in cycle 3.
RunHistory history(std::uint64_t seed, int cycles) {
  RunHistory h(seed);
  State start("START", Correction{}, Vector6::Constant(0.01), Vector6::Constant(0.1));
  Sensor camera("camera", SensorMounting::static_sensor, 1, 1, 1, {"btow"}, {AttributeCorrection{}},
                Vector6::Zero());
  for (int c = 1; c <= cycles; ++c) {
    ServoRecord r;
    r.program_cycle = c;
    r.pair_cycle = c;
    r.state = &start;
    r.sensor = &camera;
    r.iterations = 1;
    r.readings = 30 + c;
    r.gain = Vector6::Zero();
    r.gain[0] = 0.9 / c;
    r.error = Vector6::Constant(0.2 / c + 0.01 * static_cast<double>(seed));
    r.sd = Vector6::Constant(std::numeric_limits<double>::quiet_NaN());
    (*r.sd)[0] = 0.05;
    h.servo_cycle(r);
  }
  Alarm alarm;
  alarm.program_cycle = 2;
  alarm.name = "camera";
  alarm.value = 1.0;
  alarm.initial = 0.1;
  h.alarm(alarm);
  h.event({EventKind::servo_begin, 1, 0.5, "p.slp:4:1", "servo of (START, camera)", {}});
  h.event({EventKind::fault, 3, 9.0, "p.slp:7:3", "sensor `camera` does not answer", {}});
  return h;
}

}  // namespace

TEST_CASE("ticks fall at 1, 2 or 5 times a power of ten inside the range", "[report]") {
  const std::vector<double> ticks = nice_ticks(0.0, 1.0, 5);
  REQUIRE(ticks.size() == 6);
  CHECK(ticks.front() == 0.0);
  CHECK(ticks[1] == Approx(0.2));
  CHECK(ticks.back() == Approx(1.0));
  const std::vector<double> across = nice_ticks(-0.13, 0.27, 4);
  REQUIRE(across.size() == 4);
  CHECK(across.front() == Approx(-0.1));
  CHECK(across[1] == 0.0);
  CHECK(across.back() == Approx(0.2));
  CHECK(nice_ticks(1.0, 1.0, 5).empty());
}

TEST_CASE("a plot draws its axes, legend, bands and lines, a NaN a gap, its text escaped", "[report]") {
  Plot plot;
  plot.title = "error <x> & \"y\"";
  plot.x_label = "program cycle";
  plot.y_label = "x (mm)";
  const double nan = std::numeric_limits<double>::quiet_NaN();
  plot.series.push_back({"true error", {1, 2, 3, 4, 5}, {0.1, 0.2, nan, 0.1, 0.0}, "#1f77b4", false, false});
  plot.bands.push_back({"tolerance ±", {1, 5}, {-0.1, -0.1}, {0.1, 0.1}, "#2ca02c", 0.2});
  plot.marks.push_back({2.0, "cycle 2: an alarm", "#e377c2"});
  plot.marks_label = "alarm";
  const std::string svg = svg_plot(plot);
  CHECK(svg.rfind("<svg class=\"plot\"", 0) == 0);
  CHECK(svg.find("error &lt;x&gt; &amp; &quot;y&quot;") != std::string::npos);
  CHECK(svg.find("<text class=\"label\"") != std::string::npos);
  CHECK(svg.find(">program cycle<") != std::string::npos);
  CHECK(svg.find(">x (mm)<") != std::string::npos);
  CHECK(count(svg, "class=\"legend\"") == 3);  // the band, the line, the marks
  CHECK(count(svg, "class=\"band\"") == 1);
  CHECK(count(svg, "class=\"mark\"") == 1);
  CHECK(svg.find("<title>cycle 2: an alarm</title>") != std::string::npos);
  // The line's NaN splits it in two pieces: two moves in its path.
  const auto series = svg.find("<path class=\"series\" d=\"");
  REQUIRE(series != std::string::npos);
  const std::string d = svg.substr(series, svg.find('"', series + 25) - series);
  CHECK(count(d, "M") == 2);
  CHECK(count(d, "L") == 2);
}

TEST_CASE("the page of a run: a title with program, seed and weighting, plots per pair, marks, events",
          "[report]") {
  const RunHistory run = history(7, 4);
  ReportTitle title;
  title.program = "p.slp";
  title.first_seed = title.last_seed = 7;
  title.weighting = "adaptive";
  title.feedback = "default";
  title.cycles = 4;
  title.outcome = "The run stopped in cycle 3 of 4.";
  const std::string page = report_page(title, {&run});
  CHECK(page.rfind("<!DOCTYPE html>", 0) == 0);
  CHECK(page.find("<title>slp run p.slp: seed 7, weighting adaptive, feedback default, 4 cycles</title>") !=
        std::string::npos);
  CHECK(page.find("The run stopped in cycle 3 of 4.") != std::string::npos);
  CHECK(page.find("<h2>(START, camera)</h2>") != std::string::npos);
  // x only: the uncertainty is known there alone.
  CHECK(page.find("true error and uncertainty in x") != std::string::npos);
  CHECK(page.find("true error and uncertainty in y") == std::string::npos);
  CHECK(page.find("gain K") != std::string::npos);
  CHECK(page.find("readings and moves per servo") != std::string::npos);
  CHECK(count(page, "<svg class=\"plot\"") == 4);
  // The alarm of the pair's sensor and the fault mark every plot of the pair.
  CHECK(count(page, "class=\"mark\"") == 8);
  CHECK(page.find(">alarm / fault<") != std::string::npos);
  CHECK(page.find("<svg class=\"timeline\"") != std::string::npos);
  // The begin and the fault, and the four servos' ends (from their rows) at one time: one dot.
  CHECK(count(page, "<circle class=\"event") == 3);
  CHECK(page.find("servo of (START, camera) ended: 31 readings, 1 move (and 3 more here)") !=
        std::string::npos);
  CHECK(page.find("sensor `camera` does not answer") != std::string::npos);
  CHECK(page.find("<script") == std::string::npos);
}

TEST_CASE("a fused pair's page draws its sensor's share of the estimate per component it shares",
          "[report]") {
  RunHistory run(1);
  State start("START", Correction{}, Vector6::Constant(0.01), Vector6::Constant(0.1));
  Sensor camera("camera", SensorMounting::static_sensor, 1, 1, 1, {"btow"}, {AttributeCorrection{}},
                Vector6::Zero());
  for (int c = 1; c <= 3; ++c) {
    ServoRecord r;
    r.program_cycle = r.pair_cycle = c;
    r.state = &start;
    r.sensor = &camera;
    r.gain = Vector6::Zero();
    r.gain[0] = r.gain[1] = 0.5;
    r.share = Vector6::Constant(std::numeric_limits<double>::quiet_NaN());
    (*r.share)[0] = 0.25 * c;  // x and y fused, the rest measured by no sensor of the group
    (*r.share)[1] = 0.5;
    run.servo_cycle(r);
  }
  const std::string page = report_page(ReportTitle{}, {&run});
  const auto plot = page.find("aria-label=\"(START, camera): share of the fused estimate\"");
  REQUIRE(plot != std::string::npos);
  const std::string svg = page.substr(plot, page.find("</svg>", plot) - plot);
  CHECK(svg.find(">share (0 to 1)<") != std::string::npos);
  CHECK(svg.find(">share x<") != std::string::npos);
  CHECK(svg.find(">share y<") != std::string::npos);
  CHECK(svg.find(">share z<") == std::string::npos);
  CHECK(count(svg, "<path class=\"series\"") == 2);
  // An unfused pair has no such plot.
  const RunHistory plain = history(1, 3);
  CHECK(report_page(ReportTitle{}, {&plain}).find("share of the fused estimate") == std::string::npos);
}

TEST_CASE("the page of a study shows the spread over the seeds", "[report]") {
  const RunHistory one = history(1, 3), two = history(2, 3);
  ReportTitle title;
  title.program = "p.slp";
  title.first_seed = 1;
  title.last_seed = 2;
  title.weighting = "adaptive";
  title.feedback = "default";
  title.cycles = 3;
  const std::string page = report_page(title, {&one, &two});
  CHECK(page.find("p.slp: seeds 1 to 2, weighting adaptive") != std::string::npos);
  CHECK(page.find("(START, camera) over 2 seeds") != std::string::npos);
  CHECK(page.find(">min to max<") != std::string::npos);
  CHECK(page.find("RMS of the true error per seed") != std::string::npos);
  CHECK(page.find("Events of seed 1") != std::string::npos);
}

}  // namespace slp

namespace slp {

TEST_CASE("a plot of many thousand points draws a few hundred, its extremes kept", "[report]") {
  Plot plot;
  PlotSeries s{"many", {}, {}, "#1f77b4", false, false};
  for (int i = 0; i < 30000; ++i) {
    s.x.push_back(i);
    s.y.push_back(i == 12345 ? 7.0 : i == 23456 ? -3.0 : std::sin(i * 0.01));
  }
  plot.series.push_back(s);
  const std::string svg = svg_plot(plot);
  const auto path = svg.find("<path class=\"series\"");
  REQUIRE(path != std::string::npos);
  const std::string d = svg.substr(path, svg.find("/>", path) - path);
  const std::size_t points = count(d, "L") + count(d, "M");
  CHECK(points > 400);
  CHECK(points < 2000);
  // The extremes 7 and -3 are still drawn: the line spans the data's height, the plot's less its
  // margins of 5 % above and below (174 px / 1.1).
  double top = 1e9, bottom = -1e9;
  std::istringstream in(d.substr(d.find("d=\"") + 3));
  for (std::string word; in >> word;) {
    if (word[0] != 'M' && word[0] != 'L') continue;
    double y = 0;
    in >> y;
    top = std::min(top, y);
    bottom = std::max(bottom, y);
  }
  CHECK(bottom - top == Approx(174.0 / 1.1).margin(0.2));
}

}  // namespace slp

namespace slp {

TEST_CASE("text is escaped for HTML, appended to a page", "[report]") {
  std::string escaped = "a";
  append_html_escaped(escaped, "<b> & \"c\" 'd'");
  CHECK(escaped == "a&lt;b&gt; &amp; &quot;c&quot; &#39;d&#39;");
  // Long text is scanned eight bytes at a time: each special byte at each place of a word.
  const std::pair<char, std::string> entities[] = {
      {'&', "&amp;"}, {'<', "&lt;"}, {'>', "&gt;"}, {'"', "&quot;"}, {'\'', "&#39;"}};
  for (const auto& [c, entity] : entities) {
    for (std::size_t at = 0; at <= 20; ++at) {
      const std::string text = std::string(at, 'x') + c + std::string(20 - at, '%');
      INFO(at);
      CHECK(html_escape(text) == std::string(at, 'x') + entity + std::string(20 - at, '%'));
    }
  }
  CHECK(html_escape("no entity in this long text, \xC3\xA9 and ~ included") ==
        "no entity in this long text, \xC3\xA9 and ~ included");
}

}  // namespace slp
