#include "daemon/report/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "daemon/report/text_escape.h"

namespace vt::daemon::report {
namespace {

// Space around the plot area, CSS pixels: the title and legend above, tick labels and axis
// titles left and below.
constexpr double kMarginLeft = 64;
constexpr double kMarginRight = 16;
constexpr double kMarginTop = 50;
constexpr double kMarginBottom = 44;

// A number for a label: at most `decimals` decimals, no trailing zeros.
std::string Number(double value, int decimals = 2) {
  if (std::fabs(value) < 1e-9) value = 0;  // no "-0"
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  std::string out = text;
  if (out.find('.') != std::string::npos) {
    while (out.back() == '0') out.pop_back();
    if (out.back() == '.') out.pop_back();
  }
  return out;
}

// A coordinate in the SVG, one decimal.
std::string Coord(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", value);
  return text;
}

struct Frame {
  double width = 0, height = 0;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;  // data range
  double Left() const { return kMarginLeft; }
  double Right() const { return width - kMarginRight; }
  double Top() const { return kMarginTop; }
  double Bottom() const { return height - kMarginBottom; }
  double X(double x) const { return Left() + (x - x0) / (x1 - x0) * (Right() - Left()); }
  double Y(double y) const { return Bottom() - (y - y0) / (y1 - y0) * (Bottom() - Top()); }
};

std::string Open(const std::string& title, int width, int height) {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"chart\" role=\"img\" width=\"" +
         std::to_string(width) + "\" height=\"" + std::to_string(height) + "\" viewBox=\"0 0 " +
         std::to_string(width) + " " + std::to_string(height) + "\" font-family=\"sans-serif\">" +
         "<title>" + EscapeXml(title) + "</title>" + "<rect width=\"" + std::to_string(width) +
         "\" height=\"" + std::to_string(height) + "\" fill=\"#ffffff\"/>" +
         "<text x=\"8\" y=\"18\" font-size=\"14\" font-weight=\"bold\" fill=\"#000000\">" +
         EscapeXml(title) + "</text>";
}

std::string Text(double x, double y, const std::string& text, const char* anchor, int size = 11,
                 const std::string& extra = "") {
  return "<text x=\"" + Coord(x) + "\" y=\"" + Coord(y) + "\" font-size=\"" + std::to_string(size) +
         "\" text-anchor=\"" + anchor + "\" fill=\"#000000\"" + extra + ">" + EscapeXml(text) +
         "</text>";
}

// The y axis with gridlines and tick labels, the x axis line and both axis titles.
std::string Axes(const Frame& f, const std::vector<double>& y_ticks, const std::string& x_label,
                 const std::string& y_label) {
  std::string out;
  for (double tick : y_ticks) {
    const double y = f.Y(tick);
    out += "<line x1=\"" + Coord(f.Left()) + "\" y1=\"" + Coord(y) + "\" x2=\"" + Coord(f.Right()) +
           "\" y2=\"" + Coord(y) + "\" stroke=\"#d0d0d0\" stroke-width=\"1\"/>";
    out += Text(f.Left() - 6, y + 4, Number(tick), "end");
  }
  out += "<line x1=\"" + Coord(f.Left()) + "\" y1=\"" + Coord(f.Top()) + "\" x2=\"" +
         Coord(f.Left()) + "\" y2=\"" + Coord(f.Bottom()) + "\" stroke=\"#000000\"/>";
  out += "<line x1=\"" + Coord(f.Left()) + "\" y1=\"" + Coord(f.Bottom()) + "\" x2=\"" +
         Coord(f.Right()) + "\" y2=\"" + Coord(f.Bottom()) + "\" stroke=\"#000000\"/>";
  out += Text((f.Left() + f.Right()) / 2, f.height - 8, x_label, "middle", 12);
  const double cy = (f.Top() + f.Bottom()) / 2;
  out += Text(14, cy, y_label, "middle", 12, " transform=\"rotate(-90 14 " + Coord(cy) + ")\"");
  return out;
}

// A legend entry at (x, y): a short line (dashed for references) and the label. Returns the
// entry's width.
double LegendEntry(std::string* out, double x, double y, const std::string& label,
                   const std::string& color, bool dashed) {
  *out += "<line x1=\"" + Coord(x) + "\" y1=\"" + Coord(y - 4) + "\" x2=\"" + Coord(x + 22) +
          "\" y2=\"" + Coord(y - 4) + "\" stroke=\"" + color + "\" stroke-width=\"3\"" +
          (dashed ? " stroke-dasharray=\"6 4\"" : "") + "/>";
  *out += Text(x + 27, y, label, "start");
  // Labels are not measured (no fonts here); 6.2 px per character at 11 px is generous.
  return 27 + 6.2 * static_cast<double>(label.size()) + 16;
}

std::string NoData(const Frame& f) {
  return Text((f.Left() + f.Right()) / 2, (f.Top() + f.Bottom()) / 2, "no data", "middle", 13);
}

}  // namespace

std::vector<double> NiceTicks(double lo, double hi, int count) {
  std::vector<double> ticks;
  if (!(hi > lo) || count < 2) return {lo};
  const double raw = (hi - lo) / (count - 1);
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  double step = power * 10;
  for (double m : {1.0, 2.0, 2.5, 5.0}) {
    if (m * power >= raw) {
      step = m * power;
      break;
    }
  }
  const double first = std::floor(lo / step + 1e-9) * step;
  for (double t = first; t < hi + step - 1e-9 * step; t += step) ticks.push_back(t);
  if (ticks.back() < hi - 1e-9 * step) ticks.push_back(ticks.back() + step);
  return ticks;
}

std::string LineChartSvg(const LineChart& chart, int width, int height) {
  Frame f;
  f.width = width;
  f.height = height;
  double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo;
  double ylo = xlo, yhi = -xlo;
  bool any = false;
  for (const PlotSeries& s : chart.series) {
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      any = true;
      xlo = std::min(xlo, s.x[i]);
      xhi = std::max(xhi, s.x[i]);
      ylo = std::min(ylo, s.y[i]);
      yhi = std::max(yhi, s.y[i]);
    }
  }
  for (const ReferenceLine& r : chart.references) {
    if (!std::isfinite(r.y)) continue;
    ylo = std::min(ylo, r.y);
    yhi = std::max(yhi, r.y);
  }
  if (chart.y_min) ylo = std::min(ylo, *chart.y_min);
  if (chart.y_max) yhi = std::max(yhi, *chart.y_max);
  std::string out = Open(chart.title, width, height);
  if (!any) {
    xlo = 0;
    xhi = 1;
  }
  if (!std::isfinite(ylo)) ylo = 0, yhi = 1;
  if (yhi - ylo < 1e-9) {
    const double pad = std::max(std::fabs(ylo) * 0.1, 0.5);
    ylo -= pad;
    yhi += pad;
  }
  const std::vector<double> y_ticks = NiceTicks(ylo, yhi, 5);
  f.y0 = y_ticks.front();
  f.y1 = y_ticks.back();
  // Half a step of room at both ends, so the first and last points are not on the axes.
  f.x0 = xlo - 0.5;
  f.x1 = xhi + 0.5;
  out += Axes(f, y_ticks, chart.x_label, chart.y_label);
  std::vector<double> x_ticks;
  if (chart.integer_x) {
    const double step = std::max(1.0, std::ceil((xhi - xlo + 1) / 12));
    for (double x = std::ceil(xlo); x <= xhi + 1e-9; x += step) x_ticks.push_back(x);
  } else {
    x_ticks = NiceTicks(xlo, xhi > xlo ? xhi : xlo + 1, 6);
  }
  for (double tick : x_ticks) {
    if (tick < f.x0 || tick > f.x1) continue;
    const double x = f.X(tick);
    out += "<line x1=\"" + Coord(x) + "\" y1=\"" + Coord(f.Bottom()) + "\" x2=\"" + Coord(x) +
           "\" y2=\"" + Coord(f.Bottom() + 4) + "\" stroke=\"#000000\"/>";
    out += Text(x, f.Bottom() + 16, Number(tick), "middle");
  }
  if (!any) out += NoData(f);
  for (const ReferenceLine& r : chart.references) {
    if (!std::isfinite(r.y)) continue;
    out += "<line class=\"reference\" x1=\"" + Coord(f.Left()) + "\" y1=\"" + Coord(f.Y(r.y)) +
           "\" x2=\"" + Coord(f.Right()) + "\" y2=\"" + Coord(f.Y(r.y)) + "\" stroke=\"" +
           kReferenceColor + "\" stroke-width=\"2\" stroke-dasharray=\"6 4\"/>";
  }
  for (const PlotSeries& s : chart.series) {
    std::string segment;
    auto flush = [&] {
      if (!segment.empty()) {
        out += "<polyline class=\"series\" fill=\"none\" stroke=\"" + s.color +
               "\" stroke-width=\"3\" stroke-linejoin=\"round\" points=\"" + segment + "\"/>";
      }
      segment.clear();
    };
    std::string markers;
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        flush();
        continue;
      }
      const std::string px = Coord(f.X(s.x[i])), py = Coord(f.Y(s.y[i]));
      segment += (segment.empty() ? "" : " ") + px + "," + py;
      markers += "<circle cx=\"" + px + "\" cy=\"" + py + "\" r=\"4\" fill=\"" + s.color + "\"/>";
    }
    flush();
    out += markers;
  }
  double lx = 8;
  for (const PlotSeries& s : chart.series) lx += LegendEntry(&out, lx, 38, s.label, s.color, false);
  for (const ReferenceLine& r : chart.references) {
    lx += LegendEntry(&out, lx, 38, r.label, kReferenceColor, true);
  }
  return out + "</svg>";
}

std::string BarChartSvg(const BarChart& chart, int width, int height) {
  Frame f;
  f.width = width;
  f.height = height;
  double yhi = 0;
  for (double v : chart.values) {
    if (std::isfinite(v)) yhi = std::max(yhi, v);
  }
  if (chart.reference && std::isfinite(chart.reference->y)) {
    yhi = std::max(yhi, chart.reference->y);
  }
  if (yhi <= 0) yhi = 1;
  const std::vector<double> y_ticks = NiceTicks(0, yhi, 5);
  f.y0 = 0;
  f.y1 = y_ticks.back();
  const size_t n = chart.categories.size();
  f.x0 = 0;
  f.x1 = n > 0 ? static_cast<double>(n) : 1;
  std::string out = Open(chart.title, width, height);
  out += Axes(f, y_ticks, chart.x_label, chart.y_label);
  if (n == 0) out += NoData(f);
  const double slot = (f.Right() - f.Left()) / f.x1;
  // Many categories: label every k-th so the labels do not overlap (about 60 px each).
  const size_t label_every = std::max<size_t>(1, static_cast<size_t>(std::ceil(60.0 / slot)));
  for (size_t i = 0; i < n; ++i) {
    const double v =
        i < chart.values.size() && std::isfinite(chart.values[i]) ? chart.values[i] : 0;
    const double x = f.X(static_cast<double>(i)) + slot * 0.15;
    const double top = f.Y(v);
    out += "<rect class=\"bar\" x=\"" + Coord(x) + "\" y=\"" + Coord(top) + "\" width=\"" +
           Coord(slot * 0.7) + "\" height=\"" + Coord(f.Bottom() - top) + "\" fill=\"" +
           chart.color + "\"/>";
    out += Text(x + slot * 0.35, top - 4, Number(v), "middle");
    if (i % label_every == 0) {
      out += Text(x + slot * 0.35, f.Bottom() + 16, chart.categories[i], "middle");
    }
  }
  double lx = 8;
  if (chart.reference && std::isfinite(chart.reference->y)) {
    const double y = f.Y(chart.reference->y);
    out += "<line class=\"reference\" x1=\"" + Coord(f.Left()) + "\" y1=\"" + Coord(y) +
           "\" x2=\"" + Coord(f.Right()) + "\" y2=\"" + Coord(y) + "\" stroke=\"" +
           kReferenceColor + "\" stroke-width=\"2\" stroke-dasharray=\"6 4\"/>";
    LegendEntry(&out, lx, 38, chart.reference->label, kReferenceColor, true);
  }
  return out + "</svg>";
}

}  // namespace vt::daemon::report
