// The devices the configuration names, opened for the service: the body source and the buttons
// (DESIGN.md: real backends and development ones, chosen by configuration). Start-up only: the
// errors name the device and are the service's reason not to start.
#pragma once

#include <memory>

#include "config/daemon_config.h"
#include "hal/body_source.h"
#include "hal/buttons.h"
#include "motion/exercise.h"
#include "motion/result.h"

namespace vt::daemon {

// The body source of `config`. A simulated patient copies `exercise` (required for it, and it
// must outlive the source; unused by the other kinds).
motion::Result<std::unique_ptr<hal::BodySource>> OpenBodySource(
    const config::BodySourceConfig& config, const motion::Exercise* exercise);

// The buttons of `config`; null for kind "none". A GPIO chip that is missing at start is not an
// error: the buttons start disconnected and are retried (hal::GpiodButtons::OpenOrRetry).
motion::Result<std::unique_ptr<hal::Buttons>> OpenButtons(const config::ButtonsConfig& config);

}  // namespace vt::daemon
