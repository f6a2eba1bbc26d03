#include "daemon/report/svg_plot.h"

#include <gtest/gtest.h>

#include <cmath>

namespace vt::daemon::report {
namespace {

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(ReportNiceTicks, CoversTheRangeWithRoundSteps) {
  const std::vector<double> t = NiceTicks(0, 100, 5);
  ASSERT_GE(t.size(), 3u);
  EXPECT_LE(t.front(), 0);
  EXPECT_GE(t.back(), 100);
  EXPECT_DOUBLE_EQ(t[1] - t[0], 25);
  const std::vector<double> small = NiceTicks(0.72, 0.91, 5);
  EXPECT_LE(small.front(), 0.72);
  EXPECT_GE(small.back(), 0.91);
  EXPECT_NEAR(small[1] - small[0], 0.05, 1e-12);
  EXPECT_EQ(NiceTicks(3, 3, 5).size(), 1u);
}

LineChart Sample() {
  LineChart chart;
  chart.title = "Score <per> repetition & more";
  chart.x_label = "repetition";
  chart.y_label = "score";
  chart.series.push_back({"score", {1, 2, 3, 4}, {50, 60, std::nan(""), 80}, kSeriesColors[0]});
  chart.references.push_back({"prescribed \"0.9\"", 70});
  chart.y_min = 0;
  chart.y_max = 100;
  return chart;
}

TEST(ReportLineChartSvg, DrawsAxesSeriesReferenceAndLegend) {
  const std::string svg = LineChartSvg(Sample(), 600, 250);
  EXPECT_EQ(svg.rfind("<svg ", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_NE(svg.find("viewBox=\"0 0 600 250\""), std::string::npos);
  // The NaN leaves a gap: two polylines, three markers.
  EXPECT_EQ(Count(svg, "<polyline class=\"series\""), 2);
  EXPECT_EQ(Count(svg, "<circle "), 3);
  EXPECT_EQ(Count(svg, "class=\"reference\""), 1);
  EXPECT_NE(svg.find("stroke=\"#0072B2\""), std::string::npos);
  for (const char* tick : {">0<", ">25<", ">100<", ">1<", ">4<"}) {
    EXPECT_NE(svg.find(tick), std::string::npos) << tick;
  }
  EXPECT_NE(svg.find(">repetition<"), std::string::npos);
  EXPECT_NE(svg.find(">score<"), std::string::npos);
}

TEST(ReportLineChartSvg, EscapesEveryText) {
  const std::string svg = LineChartSvg(Sample(), 600, 250);
  EXPECT_NE(svg.find("Score &lt;per&gt; repetition &amp; more"), std::string::npos);
  EXPECT_NE(svg.find("prescribed &quot;0.9&quot;"), std::string::npos);
  EXPECT_EQ(svg.find("<per>"), std::string::npos);
  EXPECT_EQ(svg.find("<script"), std::string::npos);
  EXPECT_EQ(svg.find("href"), std::string::npos);
}

TEST(ReportLineChartSvg, SaysNoDataWithoutAFinitePoint) {
  LineChart chart;
  chart.title = "empty";
  chart.series.push_back({"score", {1}, {std::nan("")}, kSeriesColors[0]});
  const std::string svg = LineChartSvg(chart, 600, 250);
  EXPECT_NE(svg.find(">no data<"), std::string::npos);
  EXPECT_EQ(svg.find("<polyline"), std::string::npos);
}

TEST(ReportBarChartSvg, DrawsOneBarPerCategoryWithItsValue) {
  BarChart chart;
  chart.title = "Sessions per week";
  chart.categories = {"2024-W18", "2024-W19", "2024-W20"};
  chart.values = {2, 0, 3};
  chart.reference = ReferenceLine{"goal 3", 3};
  const std::string svg = BarChartSvg(chart, 600, 250);
  EXPECT_EQ(Count(svg, "<rect class=\"bar\""), 3);
  EXPECT_NE(svg.find(">2024-W19<"), std::string::npos);
  EXPECT_NE(svg.find(">3<"), std::string::npos);
  EXPECT_EQ(Count(svg, "class=\"reference\""), 1);
  EXPECT_NE(svg.find(">goal 3<"), std::string::npos);
}

TEST(ReportBarChartSvg, SaysNoDataWithoutCategories) {
  BarChart chart;
  chart.title = "Sessions per week";
  EXPECT_NE(BarChartSvg(chart, 600, 250).find(">no data<"), std::string::npos);
}

}  // namespace
}  // namespace vt::daemon::report
