// The hub's throttled log (daemon/hub/throttled_log.h): a burst per window, then counted, and the
// next line written says how many were left out.
#include "daemon/hub/throttled_log.h"

#include <gtest/gtest.h>

namespace vt::daemon::hub {
namespace {

TEST(ThrottledLog, WritesABurstPerWindowAndCountsTheRest) {
  ThrottledLog log("test: ", 3, 60.0);
  testing::internal::CaptureStderr();
  EXPECT_TRUE(log.Log(0.0, "one"));
  EXPECT_TRUE(log.Log(1.0, "two"));
  EXPECT_TRUE(log.Log(2.0, "three"));
  EXPECT_FALSE(log.Log(3.0, "four"));
  EXPECT_FALSE(log.Log(59.0, "five"));
  EXPECT_TRUE(log.Log(60.0, "six"));  // a new window
  const std::string text = testing::internal::GetCapturedStderr();
  EXPECT_EQ(text,
            "test: one\ntest: two\ntest: three\ntest: six (2 more not logged before this one)\n");
  EXPECT_EQ(log.suppressed(), 2);
}

}  // namespace
}  // namespace vt::daemon::hub
