// The devices the configuration names, opened for the service: the body source and the buttons
// (DESIGN.md: real backends and development ones, chosen by configuration). Start-up only: the
// errors name the device and are the service's reason not to start.
#pragma once

#include <memory>
#include <vector>

#include "base/result.h"
#include "config/daemon_config.h"
#include "hal/body_source.h"
#include "hal/buttons.h"
#include "hal/openni_body_source.h"
#include "hal/usb_hotplug.h"
#include "motion/exercise.h"

namespace vt::daemon {

// The body source of `config`. A simulated patient copies `exercise` (required for it, and it
// must outlive the source; unused by the other kinds).
Result<std::unique_ptr<hal::BodySource>> OpenBodySource(const config::BodySourceConfig& config,
                                                        const motion::Exercise* exercise);

// The USB hotplug watch for a live OpenNI2 sensor (`config` kind "openni" with a device, not an
// .oni recording); null otherwise, or when libusb cannot watch here (logged: the source then
// finds a replugged sensor by its own retries, every second).
std::unique_ptr<hal::UsbHotplugWatch> OpenSensorHotplug(const config::BodySourceConfig& config);

// Tells `source` what `events` say of its sensor: unplugged (it reports kDisconnected at once)
// or plugged in (it reopens at the next Poll).
void ForwardHotplugEvents(const std::vector<hal::UsbEvent>& events, hal::OpenNiBodySource* source);

// The buttons of `config`; null for kind "none". A GPIO chip that is missing at start is not an
// error: the buttons start disconnected and are retried (hal::GpiodButtons::OpenOrRetry).
Result<std::unique_ptr<hal::Buttons>> OpenButtons(const config::ButtonsConfig& config);

}  // namespace vt::daemon
