// USB hotplug on the depth sensors' vendor/product ids, through libusb: tells the body source
// when its sensor is unplugged and plugged back. No libusb header leaks out of this backend.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "base/result.h"

namespace vt::hal {

struct UsbId {
  uint16_t vendor = 0;
  uint16_t product = 0;
  const char* name = "";
  // Whether Debian's OpenNI2 has a driver for it (the Kinect v1 has none there).
  bool openni2_driver = true;
};

// The sensors the appliance knows: PrimeSense-based (Carmine, Asus Xtion), and the Microsoft
// Kinect v1, watched so the status screen can say it is unsupported rather than absent.
inline constexpr UsbId kDepthSensorIds[] = {
    {0x1d27, 0x0600, "PrimeSense Carmine / Asus Xtion", true},
    {0x1d27, 0x0601, "PrimeSense Carmine 1.09 / Xtion Pro Live", true},
    {0x1d27, 0x0609, "PrimeSense Carmine 1.09", true},
    {0x045e, 0x02ae, "Microsoft Kinect v1 (no driver in Debian's OpenNI2)", false},
};

struct UsbEvent {
  bool arrived = false;  // True: plugged in; false: unplugged.
  UsbId id;
};

// Watches the bus for kDepthSensorIds. Move-only through unique_ptr; used from one thread.
class UsbHotplugWatch {
 public:
  // Starts libusb and registers the hotplug callbacks; the error says why when libusb cannot
  // start or has no hotplug support here.
  static Result<std::unique_ptr<UsbHotplugWatch>> Create();
  ~UsbHotplugWatch();
  UsbHotplugWatch(const UsbHotplugWatch&) = delete;
  UsbHotplugWatch& operator=(const UsbHotplugWatch&) = delete;

  // Handles pending libusb events without blocking and returns what arrived or left since the
  // last call, oldest first.
  std::vector<UsbEvent> Poll();

  // The watched sensors present on the bus now (enumerated at Create and kept up to date by
  // Poll).
  const std::vector<UsbId>& present() const;

  // A line for the status screen: "no depth sensor on USB", "Microsoft Kinect v1 ... found:
  // unsupported", or the sensor's name.
  std::string Describe() const;

 private:
  struct Impl;
  explicit UsbHotplugWatch(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace vt::hal
