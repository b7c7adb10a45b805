#include "interpreter/svg_plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <limits>

namespace slp {

namespace {

// The plot area inside the <svg>: room for the title and legend above, the tick labels and the
// axis labels left and below.
constexpr double left_px = 70, right_px = 14, top_px = 44, bottom_px = 42;

struct Range {
  double low = std::numeric_limits<double>::infinity();
  double high = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    low = std::min(low, v);
    high = std::max(high, v);
  }
  bool empty() const { return low > high; }
  // A range that can be drawn: some width, a little room above and below when `pad`.
  void settle(bool pad) {
    if (empty()) low = 0, high = 1;
    if (high - low < 1e-12 * std::max(1.0, std::abs(high))) {
      const double half = std::max(std::abs(high) * 0.1, 0.5);
      low -= half, high += half;
    } else if (pad) {
      const double margin = 0.05 * (high - low);
      low -= margin, high += margin;
    }
  }
};

// A tick's label: the value rounded to the step, so that 0.1 + 0.2 reads 0.3.
std::string tick_label(double value, double step) {
  if (std::abs(value) < step * 1e-6) return "0";
  return fmt::format("{:.6g}", std::round(value / step) * step);
}

// A series of more points than the plot has room for, thinned to what draws the same: per column of
// `bucket` x units the points with the lowest and the highest y, in their order (a NaN in the
// column kept as one, a gap). Thousands of servos draw as a few hundred points, the same picture.
void thin(std::vector<double>& x, std::vector<double>& y, double low, double bucket) {
  const std::size_t n = std::min(x.size(), y.size());
  std::vector<double> tx, ty;
  std::size_t i = 0;
  while (i < n) {
    const double column = std::floor((x[i] - low) / bucket);
    std::size_t lowest = n, highest = n;
    bool gap = false;
    std::size_t j = i;
    for (; j < n && std::floor((x[j] - low) / bucket) == column; ++j) {
      if (!std::isfinite(y[j])) {
        gap = true;
        continue;
      }
      if (lowest == n || y[j] < y[lowest]) lowest = j;
      if (highest == n || y[j] > y[highest]) highest = j;
    }
    if (lowest != n) {
      const std::size_t first = std::min(lowest, highest), second = std::max(lowest, highest);
      tx.push_back(x[first]), ty.push_back(y[first]);
      if (second != first) tx.push_back(x[second]), ty.push_back(y[second]);
    }
    if (gap) tx.push_back(x[j - 1]), ty.push_back(std::numeric_limits<double>::quiet_NaN());
    i = j;
  }
  x = std::move(tx);
  y = std::move(ty);
}

// The same for a band: per column its lowest low and highest high.
void thin(PlotBand& b, double low, double bucket) {
  const std::size_t n = std::min({b.x.size(), b.low.size(), b.high.size()});
  PlotBand t;
  std::size_t i = 0;
  while (i < n) {
    const double column = std::floor((b.x[i] - low) / bucket);
    double lo = b.low[i], hi = b.high[i];
    std::size_t j = i;
    for (; j < n && std::floor((b.x[j] - low) / bucket) == column; ++j) {
      lo = std::isfinite(lo) && std::isfinite(b.low[j]) ? std::min(lo, b.low[j])
                                                        : std::numeric_limits<double>::quiet_NaN();
      hi = std::isfinite(hi) && std::isfinite(b.high[j]) ? std::max(hi, b.high[j])
                                                         : std::numeric_limits<double>::quiet_NaN();
    }
    t.x.push_back(b.x[i]), t.low.push_back(lo), t.high.push_back(hi);
    i = j;
  }
  b.x = std::move(t.x);
  b.low = std::move(t.low);
  b.high = std::move(t.high);
}

// Whether none of the eight bytes at `p` is one that HTML escapes (& < > " '): a word's bytes tested
// at once (Anderson's bit hacks, exact).
bool plain_html_bytes(const char* p) {
  constexpr std::uint64_t ones = 0x0101010101010101, highs = 0x8080808080808080;
  std::uint64_t w = 0;
  std::memcpy(&w, p, 8);
  const auto has = [w](char c) {
    const std::uint64_t v = w ^ (static_cast<unsigned char>(c) * ones);
    return (v - ones) & ~v & highs;
  };
  return (has('&') | has('<') | has('>') | has('"') | has('\'')) == 0;
}

// One plot's SVG text, appended to `svg` in its order, each part on the coordinates the ranges
// settled: the frame and title, the legend, the axes, the bands, the marks, the lines and points.
class PlotWriter {
 public:
  PlotWriter(std::string& svg, const Plot& plot, const Range& xr, const Range& yr)
      : svg(svg), plot(plot), xr(xr), yr(yr) {}

  void frame_and_title() {
    text("<svg class=\"plot\" xmlns=\"http://www.w3.org/2000/svg\" width=\"");
    append_integer(svg, plot.width);
    text("\" height=\"");
    append_integer(svg, plot.height);
    text("\" viewBox=\"0 0 ");
    append_integer(svg, plot.width);
    text(" ");
    append_integer(svg, plot.height);
    text("\" role=\"img\" aria-label=\"");
    escaped(plot.title);
    text("\">\n<text class=\"title\" x=\"");
    number(left_px);
    text("\" y=\"16\" font-size=\"13\" font-weight=\"bold\">");
    escaped(plot.title);
    text("</text>\n");
  }

  void legend() {
    // The legend: one row under the title, each entry its swatch (drawn at `lx`) and label.
    double lx = left_px;
    const auto legend = [&](const std::string& label) {
      text("<text x=\"");
      number(lx + 16);
      text("\" y=\"35\" font-size=\"11\">");
      escaped(label);
      text("</text></g>\n");
      lx += 24 + 6.2 * static_cast<double>(label.size());
    };
    for (const PlotBand& b : plot.bands) {
      if (b.label.empty()) continue;
      text("<g class=\"legend\"><rect x=\"");
      number(lx);
      text("\" y=\"27\" width=\"12\" height=\"10\" fill=\"");
      text(b.color);
      fmt::format_to(std::back_inserter(svg), "\" fill-opacity=\"{}\"/>", std::min(1.0, b.opacity * 2));
      legend(b.label);
    }
    for (const PlotSeries& s : plot.series) {
      if (s.label.empty()) continue;
      if (s.points) {
        text("<g class=\"legend\"><circle cx=\"");
        number(lx + 6);
        text("\" cy=\"31\" r=\"3\" fill=\"");
        text(s.color);
        text("\"/>");
      } else {
        text("<g class=\"legend\"><line x1=\"");
        number(lx);
        text("\" y1=\"31\" x2=\"");
        number(lx + 12);
        text("\" y2=\"31\" stroke=\"");
        text(s.color);
        text("\" stroke-width=\"2\"");
        if (s.dashed) text(" stroke-dasharray=\"4 2\"");
        text("/>");
      }
      legend(s.label);
    }
    if (!plot.marks.empty() && !plot.marks_label.empty()) {
      text("<g class=\"legend\"><line x1=\"");
      number(lx + 6);
      text("\" y1=\"26\" x2=\"");
      number(lx + 6);
      text("\" y2=\"37\" stroke=\"");
      text(plot.marks.front().color);
      text("\" stroke-width=\"2\"/>");
      legend(plot.marks_label);
    }
  }

  void axes() {
    // The axes: a frame, grid lines at the ticks, their labels, the axis labels.
    text("<rect class=\"frame\" x=\"");
    number(left_px);
    text("\" y=\"");
    number(top_px);
    text("\" width=\"");
    number(plot_w);
    text("\" height=\"");
    number(plot_h);
    text("\" fill=\"none\" stroke=\"#444\"/>\n");
    const std::vector<double> x_ticks = nice_ticks(xr.low, xr.high, 8);
    const std::vector<double> y_ticks = nice_ticks(yr.low, yr.high, 5);
    const double x_step = x_ticks.size() > 1 ? x_ticks[1] - x_ticks[0] : 1.0;
    const double y_step = y_ticks.size() > 1 ? y_ticks[1] - y_ticks[0] : 1.0;
    text("<g class=\"axis x\" font-size=\"10\" text-anchor=\"middle\">\n");
    for (const double t : x_ticks) {
      text("<line x1=\"");
      number(px(t));
      text("\" y1=\"");
      number(top_px);
      text("\" x2=\"");
      number(px(t));
      text("\" y2=\"");
      number(top_px + plot_h);
      text("\" stroke=\"#ddd\"/><text x=\"");
      number(px(t));
      text("\" y=\"");
      number(top_px + plot_h + 13);
      text("\">");
      text(tick_label(t, x_step));
      text("</text>\n");
    }
    text("<text class=\"label\" x=\"");
    number(left_px + plot_w / 2);
    text("\" y=\"");
    number(h - 6);
    text("\" font-size=\"11\">");
    escaped(plot.x_label);
    text("</text>\n</g>\n<g class=\"axis y\" font-size=\"10\" text-anchor=\"end\">\n");
    for (const double t : y_ticks) {
      text("<line x1=\"");
      number(left_px);
      text("\" y1=\"");
      number(py(t));
      text("\" x2=\"");
      number(left_px + plot_w);
      text("\" y2=\"");
      number(py(t));
      text("\" stroke=\"#ddd\"/><text x=\"");
      number(left_px - 4);
      text("\" y=\"");
      number(py(t) + 3);
      text("\">");
      text(tick_label(t, y_step));
      text("</text>\n");
    }
    text("<text class=\"label\" x=\"14\" y=\"");
    number(top_px + plot_h / 2);
    text("\" font-size=\"11\" text-anchor=\"middle\" transform=\"rotate(-90 14 ");
    number(top_px + plot_h / 2);
    text(")\">");
    escaped(plot.y_label);
    text("</text>\n</g>\n");
  }

  void bands(const std::vector<const PlotBand*>& bands) {
    for (const PlotBand* b : bands) {
      std::size_t i = 0;
      while (i < b->x.size()) {
        const std::size_t first = i;
        for (; i < b->x.size() && i < b->low.size() && i < b->high.size(); ++i) {
          if (!std::isfinite(b->low[i]) || !std::isfinite(b->high[i])) break;
        }
        const std::size_t end = i;
        ++i;
        if (end == first) continue;
        text("<path class=\"band\" d=\"");
        for (std::size_t k = first; k < end; ++k) {
          text(k == first ? "M" : "L");
          number(px(b->x[k]));
          text(" ");
          number(py(b->high[k]));
          text(" ");
        }
        for (std::size_t k = end; k-- > first;) {
          text("L");
          number(px(b->x[k]));
          text(" ");
          number(py(b->low[k]));
          text(" ");
        }
        text("Z\" fill=\"");
        text(b->color);
        fmt::format_to(std::back_inserter(svg), "\" fill-opacity=\"{}\" stroke=\"none\"/>\n", b->opacity);
      }
    }
  }

  void marks() {
    for (const PlotMark& m : plot.marks) {
      text("<line class=\"mark\" x1=\"");
      number(px(m.x));
      text("\" y1=\"");
      number(top_px);
      text("\" x2=\"");
      number(px(m.x));
      text("\" y2=\"");
      number(top_px + plot_h);
      text("\" stroke=\"");
      text(m.color);
      text("\" stroke-width=\"1.5\" stroke-opacity=\"0.7\"><title>");
      escaped(m.label);
      text("</title></line>\n");
    }
  }

  void lines(const std::vector<const PlotSeries*>& series) {
    for (const PlotSeries* s : series) {
      const std::size_t n = std::min(s->x.size(), s->y.size());
      if (s->points) {
        text("<g class=\"series\" fill=\"");
        text(s->color);
        text("\">");
        for (std::size_t i = 0; i < n; ++i) {
          if (!std::isfinite(s->y[i])) continue;
          text("<circle cx=\"");
          number(px(s->x[i]));
          text("\" cy=\"");
          number(py(s->y[i]));
          text("\" r=\"2.5\"/>");
        }
        text("</g>\n");
        continue;
      }
      const std::size_t path = svg.size();
      text("<path class=\"series\" d=\"");
      const std::size_t points = svg.size();
      bool pen_down = false;
      for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(s->y[i])) {
          pen_down = false;
          continue;
        }
        text(pen_down ? "L" : "M");
        number(px(s->x[i]));
        text(" ");
        number(py(s->y[i]));
        text(" ");
        pen_down = true;
      }
      if (svg.size() == points) {  // nothing to draw
        svg.resize(path);
        continue;
      }
      svg.pop_back();
      text("\" fill=\"none\" stroke=\"");
      text(s->color);
      text("\" stroke-width=\"1.6\"");
      if (s->dashed) text(" stroke-dasharray=\"4 2\"");
      text("/>\n");
    }
  }

 private:
  double px(double x) const { return left_px + (x - xr.low) / (xr.high - xr.low) * plot_w; }
  double py(double y) const { return top_px + (yr.high - y) / (yr.high - yr.low) * plot_h; }
  // The text appended piece by piece: as it is, a coordinate to 0.1 px, escaped for HTML.
  void text(std::string_view t) { svg.append(t); }
  void number(double v) { append_fixed(svg, v, 1); }
  void escaped(std::string_view t) { append_html_escaped(svg, t); }

  std::string& svg;
  const Plot& plot;
  const Range xr, yr;
  const double w = plot.width, h = plot.height;
  const double plot_w = w - left_px - right_px, plot_h = h - top_px - bottom_px;
};

}  // namespace

std::string html_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  append_html_escaped(out, text);
  return out;
}

void append_html_escaped(std::string& out, std::string_view text) {
  // Runs of plain characters are appended whole.
  std::size_t plain = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    while (i + 8 <= text.size() && plain_html_bytes(text.data() + i)) i += 8;  // eight at a time
    if (i == text.size()) break;
    const char* entity = nullptr;
    switch (text[i]) {
      case '&':
        entity = "&amp;";
        break;
      case '<':
        entity = "&lt;";
        break;
      case '>':
        entity = "&gt;";
        break;
      case '"':
        entity = "&quot;";
        break;
      case '\'':
        entity = "&#39;";
        break;
      default:
        continue;
    }
    out.append(text.substr(plain, i - plain));
    out += entity;
    plain = i + 1;
  }
  out.append(text.substr(plain));
}

std::vector<double> nice_ticks(double low, double high, int count) {
  std::vector<double> ticks;
  if (!(high > low) || count < 1) return ticks;
  const double raw = (high - low) / count;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  double step = power;
  for (const double f : {1.0, 2.0, 5.0, 10.0}) {
    step = f * power;
    if (step >= raw) break;
  }
  for (double t = std::ceil(low / step) * step; t <= high + step * 1e-9; t += step) {
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
    if (ticks.size() > 100) break;
  }
  return ticks;
}

std::string svg_plot(const Plot& plot) {
  std::string svg;
  append_svg_plot(svg, plot);
  return svg;
}

void append_svg_plot(std::string& svg, const Plot& plot) {
  Range xr, yr;
  for (const PlotSeries& s : plot.series) {
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (std::isfinite(s.y[i])) xr.add(s.x[i]), yr.add(s.y[i]);
    }
  }
  for (const PlotBand& b : plot.bands) {
    for (std::size_t i = 0; i < b.x.size(); ++i) {
      xr.add(b.x[i]);
      if (i < b.low.size()) yr.add(b.low[i]);
      if (i < b.high.size()) yr.add(b.high[i]);
    }
  }
  for (const PlotMark& m : plot.marks) xr.add(m.x);
  xr.settle(false);
  yr.settle(true);
  const double plot_w = plot.width - left_px - right_px;
  // At most two points a pixel column (its lowest and its highest): the series and bands of more
  // are drawn from thinned copies, the others as given.
  const double bucket = (xr.high - xr.low) / plot_w;
  std::vector<PlotSeries> thinned_series;
  std::vector<PlotBand> thinned_bands;
  thinned_series.reserve(plot.series.size());
  thinned_bands.reserve(plot.bands.size());
  std::vector<const PlotSeries*> series;
  std::vector<const PlotBand*> bands;
  for (const PlotSeries& s : plot.series) {
    if (s.x.size() > 2 * plot_w) {
      thinned_series.push_back(s);
      thin(thinned_series.back().x, thinned_series.back().y, xr.low, bucket);
      series.push_back(&thinned_series.back());
    } else {
      series.push_back(&s);
    }
  }
  for (const PlotBand& b : plot.bands) {
    if (b.x.size() > 2 * plot_w) {
      thinned_bands.push_back(b);
      thin(thinned_bands.back(), xr.low, bucket);
      bands.push_back(&thinned_bands.back());
    } else {
      bands.push_back(&b);
    }
  }
  PlotWriter writer(svg, plot, xr, yr);
  writer.frame_and_title();
  writer.legend();
  writer.axes();
  writer.bands(bands);  // bands first, then marks, then the lines over them
  writer.marks();
  writer.lines(series);
  svg += "</svg>\n";
}

}  // namespace slp
