#pragma once
// A small plot writer: one chart as inline SVG text, for the report page (report_page.hpp), with
// nothing to fetch and no script. Lines, shaded bands, points and vertical marks against a numeric
// x axis; axes with "nice" ticks (1, 2, 5 times a power of ten), their labels with units, a title
// and a legend. NaN in a series is a gap in its line.

#include <string>
#include <string_view>
#include <vector>

#include "language/number_text.hpp"

namespace slp {

struct PlotSeries {
  std::string label;  // in the legend
  std::vector<double> x, y;
  std::string color = "#1f77b4";
  bool points = false;  // dots instead of a line
  bool dashed = false;
};

// A shaded area between `low` and `high` (a tolerance band, the spread over seeds).
struct PlotBand {
  std::string label;
  std::vector<double> x, low, high;
  std::string color = "#2ca02c";
  double opacity = 0.18;
};

// A vertical line at `x` (an alarm, a fault) with `label` shown on hovering.
struct PlotMark {
  double x = 0.0;
  std::string label;
  std::string color = "#d62728";
};

struct Plot {
  std::string title;
  std::string x_label;  // with the unit: "program cycle", "simulated time (s)"
  std::string y_label;  // with the unit: "error x (mm)"
  std::vector<PlotBand> bands;
  std::vector<PlotSeries> series;
  std::vector<PlotMark> marks;
  std::string marks_label;  // the legend's entry for the marks ("alarm"), none when empty
  int width = 560;          // px
  int height = 260;
};

// The plot as one <svg> element (class "plot"), its text escaped for HTML.
std::string svg_plot(const Plot& plot);
// The same appended to `out` (the page is built in one string, its capacity kept).
void append_svg_plot(std::string& out, const Plot& plot);

// `text` escaped for HTML and SVG text and attributes (& < > " ').
std::string html_escape(std::string_view text);
void append_html_escaped(std::string& out, std::string_view text);

// The ticks of an axis from `low` to `high`: about `count` of them, at 1, 2 or 5 times a power of
// ten, inside the range.
std::vector<double> nice_ticks(double low, double high, int count);

}  // namespace slp
