#include "interpreter/svg_plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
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

std::string number(double v) { return fmt::format("{:.1f}", v); }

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

}  // namespace

std::string html_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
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

std::string svg_plot(const Plot& given) {
  Plot plot = given;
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
  const double w = plot.width, h = plot.height;
  const double plot_w = w - left_px - right_px, plot_h = h - top_px - bottom_px;
  const auto px = [&](double x) { return left_px + (x - xr.low) / (xr.high - xr.low) * plot_w; };
  // At most two points a pixel column (its lowest and its highest).
  const double bucket = (xr.high - xr.low) / plot_w;
  for (PlotSeries& s : plot.series) {
    if (s.x.size() > 2 * plot_w) thin(s.x, s.y, xr.low, bucket);
  }
  for (PlotBand& b : plot.bands) {
    if (b.x.size() > 2 * plot_w) thin(b, xr.low, bucket);
  }
  const auto py = [&](double y) { return top_px + (yr.high - y) / (yr.high - yr.low) * plot_h; };

  std::string svg = fmt::format(
      "<svg class=\"plot\" xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" "
      "viewBox=\"0 0 {0} {1}\" role=\"img\" aria-label=\"{2}\">\n",
      plot.width, plot.height, html_escape(plot.title));
  svg +=
      fmt::format("<text class=\"title\" x=\"{}\" y=\"16\" font-size=\"13\" font-weight=\"bold\">{}</text>\n",
                  number(left_px), html_escape(plot.title));
  // The legend: one row under the title, each entry its swatch and label.
  double lx = left_px;
  const auto legend = [&](const std::string& label, const std::string& swatch) {
    svg += fmt::format("<g class=\"legend\">{}<text x=\"{}\" y=\"35\" font-size=\"11\">{}</text></g>\n",
                       swatch, number(lx + 16), html_escape(label));
    lx += 24 + 6.2 * static_cast<double>(label.size());
  };
  for (const PlotBand& b : plot.bands) {
    if (b.label.empty()) continue;
    legend(b.label, fmt::format("<rect x=\"{}\" y=\"27\" width=\"12\" height=\"10\" fill=\"{}\" "
                                "fill-opacity=\"{}\"/>",
                                number(lx), b.color, std::min(1.0, b.opacity * 2)));
  }
  for (const PlotSeries& s : plot.series) {
    if (s.label.empty()) continue;
    legend(s.label, s.points ? fmt::format("<circle cx=\"{}\" cy=\"31\" r=\"3\" fill=\"{}\"/>",
                                           number(lx + 6), s.color)
                             : fmt::format("<line x1=\"{}\" y1=\"31\" x2=\"{}\" y2=\"31\" stroke=\"{}\" "
                                           "stroke-width=\"2\"{}/>",
                                           number(lx), number(lx + 12), s.color,
                                           s.dashed ? " stroke-dasharray=\"4 2\"" : ""));
  }
  if (!plot.marks.empty() && !plot.marks_label.empty()) {
    legend(plot.marks_label,
           fmt::format("<line x1=\"{0}\" y1=\"26\" x2=\"{0}\" y2=\"37\" stroke=\"{1}\" stroke-width=\"2\"/>",
                       number(lx + 6), plot.marks.front().color));
  }

  // The axes: a frame, grid lines at the ticks, their labels, the axis labels.
  svg += fmt::format(
      "<rect class=\"frame\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#444\"/>\n",
      number(left_px), number(top_px), number(plot_w), number(plot_h));
  const std::vector<double> x_ticks = nice_ticks(xr.low, xr.high, 8);
  const std::vector<double> y_ticks = nice_ticks(yr.low, yr.high, 5);
  const double x_step = x_ticks.size() > 1 ? x_ticks[1] - x_ticks[0] : 1.0;
  const double y_step = y_ticks.size() > 1 ? y_ticks[1] - y_ticks[0] : 1.0;
  svg += "<g class=\"axis x\" font-size=\"10\" text-anchor=\"middle\">\n";
  for (const double t : x_ticks) {
    svg += fmt::format(
        "<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"#ddd\"/><text x=\"{0}\" "
        "y=\"{3}\">{4}</text>\n",
        number(px(t)), number(top_px), number(top_px + plot_h), number(top_px + plot_h + 13),
        tick_label(t, x_step));
  }
  svg += fmt::format("<text class=\"label\" x=\"{}\" y=\"{}\" font-size=\"11\">{}</text>\n</g>\n",
                     number(left_px + plot_w / 2), number(h - 6), html_escape(plot.x_label));
  svg += "<g class=\"axis y\" font-size=\"10\" text-anchor=\"end\">\n";
  for (const double t : y_ticks) {
    svg += fmt::format(
        "<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"#ddd\"/><text x=\"{3}\" "
        "y=\"{4}\">{5}</text>\n",
        number(left_px), number(py(t)), number(left_px + plot_w), number(left_px - 4), number(py(t) + 3),
        tick_label(t, y_step));
  }
  svg += fmt::format(
      "<text class=\"label\" x=\"14\" y=\"{0}\" font-size=\"11\" text-anchor=\"middle\" "
      "transform=\"rotate(-90 14 {0})\">{1}</text>\n</g>\n",
      number(top_px + plot_h / 2), html_escape(plot.y_label));

  // Bands first, then marks, then the series over them. A NaN ends a piece of a band or a line.
  for (const PlotBand& b : plot.bands) {
    std::size_t i = 0;
    while (i < b.x.size()) {
      std::vector<std::size_t> piece;
      for (; i < b.x.size() && i < b.low.size() && i < b.high.size(); ++i) {
        if (!std::isfinite(b.low[i]) || !std::isfinite(b.high[i])) break;
        piece.push_back(i);
      }
      ++i;
      if (piece.empty()) continue;
      std::string d;
      for (const std::size_t k : piece)
        d += fmt::format("{}{} {} ", d.empty() ? "M" : "L", number(px(b.x[k])), number(py(b.high[k])));
      for (auto k = piece.rbegin(); k != piece.rend(); ++k)
        d += fmt::format("L{} {} ", number(px(b.x[*k])), number(py(b.low[*k])));
      svg += fmt::format("<path class=\"band\" d=\"{}Z\" fill=\"{}\" fill-opacity=\"{}\" stroke=\"none\"/>\n",
                         d, b.color, b.opacity);
    }
  }
  for (const PlotMark& m : plot.marks) {
    svg += fmt::format(
        "<line class=\"mark\" x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"{3}\" "
        "stroke-width=\"1.5\" "
        "stroke-opacity=\"0.7\"><title>{4}</title></line>\n",
        number(px(m.x)), number(top_px), number(top_px + plot_h), m.color, html_escape(m.label));
  }
  for (const PlotSeries& s : plot.series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    if (s.points) {
      svg += fmt::format("<g class=\"series\" fill=\"{}\">", s.color);
      for (std::size_t i = 0; i < n; ++i) {
        if (std::isfinite(s.y[i]))
          svg +=
              fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"2.5\"/>", number(px(s.x[i])), number(py(s.y[i])));
      }
      svg += "</g>\n";
      continue;
    }
    std::string d;
    bool pen_down = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.y[i])) {
        pen_down = false;
        continue;
      }
      d += fmt::format("{}{} {} ", pen_down ? "L" : "M", number(px(s.x[i])), number(py(s.y[i])));
      pen_down = true;
    }
    if (d.empty()) continue;
    d.pop_back();
    svg +=
        fmt::format("<path class=\"series\" d=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.6\"{}/>\n",
                    d, s.color, s.dashed ? " stroke-dasharray=\"4 2\"" : "");
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace slp
