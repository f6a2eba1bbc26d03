#include "daemon/core/devices.h"

#include <cstdio>

#include "hal/gpiod_buttons.h"
#include "hal/openni_body_source.h"
#include "hal/replay_body_source.h"
#include "hal/scripted_buttons.h"
#include "hal/simulated_body_source.h"

namespace vt::daemon {
namespace {

// The tracker's body-part model, or null: none configured, or one that cannot be read (logged;
// the tracker then fits the body model alone rather than leaving the patient untracked).
std::shared_ptr<const vision::PartForest> LoadTrackerModel(const std::string& path) {
  if (path.empty()) return nullptr;
  auto model = vision::PartForest::Load(path);
  if (!model) {
    std::fprintf(stderr, "vtherapistd: %s; tracking without the body-part model\n",
                 model.error().Message().c_str());
    return nullptr;
  }
  return std::make_shared<const vision::PartForest>(std::move(model).value());
}

}  // namespace

Result<std::unique_ptr<hal::BodySource>> OpenBodySource(
    const config::BodySourceConfig& config,
    std::shared_ptr<const motion::PreparedExercise> exercise) {
  switch (config.kind) {
    case config::BodySourceKind::kSimulated: {
      motion::PatientProfile profile = config.patient;
      profile.seed = config.seed;
      auto source = hal::SimulatedBodySource::Create(std::move(exercise), profile);
      if (!source) return source.error();
      return std::unique_ptr<hal::BodySource>(std::move(*source));
    }
    case config::BodySourceKind::kReplay: {
      hal::ReplayOptions options;
      options.loop = config.loop;
      auto source = hal::ReplayBodySource::Open(config.file, options);
      if (!source) return source.error();
      return std::unique_ptr<hal::BodySource>(std::move(*source));
    }
    case config::BodySourceKind::kOpenNi: {
      // Opened at the first Poll and reopened after a failure: a sensor missing at start is
      // "Sensor disconnected" on the screen, not a service that will not start.
      hal::OpenNiBodySourceOptions options;
      options.tracker.parts = LoadTrackerModel(config.tracker_model);
      return std::unique_ptr<hal::BodySource>(
          std::make_unique<hal::OpenNiBodySource>(config.uri, options));
    }
  }
  return Error{"", 0, "unknown body source"};
}

std::unique_ptr<hal::UsbHotplugWatch> OpenSensorHotplug(const config::BodySourceConfig& config) {
  if (config.kind != config::BodySourceKind::kOpenNi) return nullptr;
  const std::string& uri = config.uri;
  if (uri.size() >= 4 && uri.compare(uri.size() - 4, 4, ".oni") == 0) return nullptr;
  auto watch = hal::UsbHotplugWatch::Create();
  if (!watch) {
    std::fprintf(stderr,
                 "vtherapistd: no USB hotplug (%s): a replugged sensor is found by "
                 "retrying every second\n",
                 watch.error().Message().c_str());
    return nullptr;
  }
  return std::move(*watch);
}

void ForwardHotplugEvents(const std::vector<hal::UsbEvent>& events, hal::BodySource* source) {
  for (const hal::UsbEvent& event : events) {
    std::fprintf(stderr, "vtherapistd: USB: %s %s\n", event.id.name,
                 event.arrived ? "plugged in" : "unplugged");
    if (source == nullptr) continue;
    source->OnDeviceEvent(event.arrived ? hal::DeviceEvent::kPlugged
                                        : hal::DeviceEvent::kUnplugged);
  }
}

Result<std::unique_ptr<hal::Buttons>> OpenButtons(const config::ButtonsConfig& config) {
  hal::DebounceOptions debounce;
  debounce.debounce_s = config.debounce_ms / 1000.0;
  debounce.long_press_s = config.long_press_ms / 1000.0;
  switch (config.kind) {
    case config::ButtonsKind::kNone:
      return std::unique_ptr<hal::Buttons>();
    case config::ButtonsKind::kScripted: {
      auto buttons = hal::ScriptedButtons::Open(config.script, debounce);
      if (!buttons) return buttons.error();
      return std::unique_ptr<hal::Buttons>(std::move(*buttons));
    }
    case config::ButtonsKind::kGpiod: {
      hal::GpiodButtonsOptions options;
      // The wiring as the configuration filled it: one type, no translation.
      static_cast<hal::GpioButtonWiring&>(options) = config;
      options.debounce = debounce;
      auto buttons = hal::GpiodButtons::OpenOrRetry(options);
      if (!buttons) return buttons.error();
      return std::unique_ptr<hal::Buttons>(std::move(*buttons));
    }
  }
  return Error{"", 0, "unknown buttons kind"};
}

}  // namespace vt::daemon
