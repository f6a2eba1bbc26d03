#include "config/number_range.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace vt::config {
namespace {

TEST(Range, ClosedIncludesBothEnds) {
  const Range range = Range::Closed(1, 240);
  EXPECT_TRUE(range.Contains(1));
  EXPECT_TRUE(range.Contains(240));
  EXPECT_FALSE(range.Contains(0.999));
  EXPECT_FALSE(range.Contains(240.001));
  EXPECT_EQ(range.ToString(), "[1, 240]");
}

TEST(Range, OpenClosedExcludesItsLowerEnd) {
  const Range range = Range::OpenClosed(0, 1);
  EXPECT_FALSE(range.Contains(0));
  EXPECT_TRUE(range.Contains(1e-9));
  EXPECT_TRUE(range.Contains(1));
  EXPECT_EQ(range.ToString(), "(0, 1]");
}

TEST(Range, AtLeastHasNoUpperBoundButRejectsInfinity) {
  const Range range = Range::AtLeast(0);
  EXPECT_TRUE(range.Contains(1e300));
  EXPECT_FALSE(range.Contains(-1e-12));
  EXPECT_FALSE(range.Contains(std::numeric_limits<double>::infinity()));
  EXPECT_EQ(range.ToString(), "[0, inf)");
}

TEST(Range, NeverContainsNan) { EXPECT_FALSE(Range::Closed(-1e308, 1e308).Contains(std::nan(""))); }

TEST(FormatNumber, WritesTheShortestRoundTrip) {
  EXPECT_EQ(FormatNumber(0.1), "0.1");
  EXPECT_EQ(FormatNumber(1.5), "1.5");
  EXPECT_EQ(FormatNumber(240), "240");
  EXPECT_EQ(FormatNumber(-3), "-3");
  EXPECT_EQ(FormatNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(FormatNumber(std::nan("")), "nan");
}

}  // namespace
}  // namespace vt::config
