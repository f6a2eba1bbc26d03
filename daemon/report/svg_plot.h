// Line and bar charts as inline SVG for the clinician's report (issue #8): axes with ticks and
// labels, a legend, reference lines for prescribed values. No script, no external resource, all
// text escaped, so the report reads the same in any browser and on paper.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace vt::daemon::report {

// High-contrast colours that stay apart for colour-blind readers (Okabe and Ito) and in grey
// print, by their order of use.
inline constexpr const char* kSeriesColors[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7"};
// Reference lines (prescribed values, targets): black, dashed.
inline constexpr const char* kReferenceColor = "#000000";

// One line of a chart: points (x, y); a NaN y leaves a gap (not measured).
struct PlotSeries {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;  // same size as x
  std::string color = kSeriesColors[0];
};

// A horizontal line across the chart at `y` (e.g. "prescribed 0.9").
struct ReferenceLine {
  std::string label;
  double y = 0;
};

struct LineChart {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<PlotSeries> series;
  std::vector<ReferenceLine> references;
  // The y range always includes these (e.g. 0 and 100 for scores).
  std::optional<double> y_min;
  std::optional<double> y_max;
  // Ticks on whole numbers only (repetition and session numbers).
  bool integer_x = true;
};

struct BarChart {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<std::string> categories;
  std::vector<double> values;  // one per category, >= 0
  std::string color = kSeriesColors[0];
  std::optional<ReferenceLine> reference;
};

// About `count` round tick values (1, 2, 2.5 or 5 times a power of ten apart) covering
// [lo, hi]; lo < hi, count >= 2. The first tick is <= lo and the last >= hi.
std::vector<double> NiceTicks(double lo, double hi, int count);

// The chart as an <svg> element of `width` x `height` CSS pixels (it scales with its
// container); a chart without any finite point says "no data".
std::string LineChartSvg(const LineChart& chart, int width, int height);
std::string BarChartSvg(const BarChart& chart, int width, int height);

}  // namespace vt::daemon::report
