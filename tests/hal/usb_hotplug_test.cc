// The libusb hotplug watch. This machine has no USB bus, so it checks that the watch starts (or
// says clearly why not), finds no sensor, and polls without blocking.
#include "hal/usb_hotplug.h"

#include <gtest/gtest.h>

#include <chrono>

namespace vt::hal {
namespace {

TEST(UsbHotplugWatch, StartsOrSaysWhyAndFindsNoSensorHere) {
  auto watch = UsbHotplugWatch::Create();
  if (!watch.ok()) {
    EXPECT_NE(watch.error().Message().find("libusb"), std::string::npos);
    GTEST_SKIP() << watch.error().Message();
  }
  if (!(*watch)->present().empty()) GTEST_SKIP() << (*watch)->Describe();
  EXPECT_EQ((*watch)->Describe(), "no depth sensor on USB");
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < 10; ++i) EXPECT_TRUE((*watch)->Poll().empty());
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(500));
}

TEST(UsbHotplugWatch, KnowsTheKinectV1HasNoDebianDriver) {
  bool kinect = false;
  for (const UsbId& id : kDepthSensorIds) {
    if (id.vendor == 0x045e && id.product == 0x02ae) kinect = !id.openni2_driver;
  }
  EXPECT_TRUE(kinect);
}

}  // namespace
}  // namespace vt::hal
