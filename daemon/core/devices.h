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
#include "motion/prepared_exercise.h"

namespace vt::daemon {

// The body source of `config`. A simulated patient copies `exercise` (required for it; unused by
// the other kinds).
Result<std::unique_ptr<hal::BodySource>> OpenBodySource(
    const config::BodySourceConfig& config,
    std::shared_ptr<const motion::PreparedExercise> exercise);

// The USB hotplug watch for a live OpenNI2 sensor (`config` kind "openni" with a device, not an
// .oni recording); null otherwise, or when libusb cannot watch here (logged: the source then
// finds a replugged sensor by its own retries, every second).
std::unique_ptr<hal::UsbHotplugWatch> OpenSensorHotplug(const config::BodySourceConfig& config);

// Tells `source` what `events` say of its sensor (BodySource::OnDeviceEvent: an OpenNI2 source
// reports kDisconnected at once when unplugged and reopens at the next Poll when plugged in).
void ForwardHotplugEvents(const std::vector<hal::UsbEvent>& events, hal::BodySource* source);

// The buttons of `config`; null for kind "none". A GPIO chip that is missing at start is not an
// error: the buttons start disconnected and are retried (hal::GpiodButtons::OpenOrRetry).
Result<std::unique_ptr<hal::Buttons>> OpenButtons(const config::ButtonsConfig& config);

}  // namespace vt::daemon
