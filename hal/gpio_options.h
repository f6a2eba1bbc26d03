// How the two buttons are wired to GPIO, vendor-free (no libgpiod header): the one place these
// settings, their ranges and their defaults are defined. config/ fills it from [buttons];
// hal/gpiod_buttons.h opens it.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace vt::hal {

// The pull resistor a line is requested with. kAsIs keeps whatever the board (device tree,
// firmware) set up; the others need a kernel of 5.5 or later.
enum class GpioBias { kAsIs, kDisable, kPullUp, kPullDown };

// "as-is", "disable", "pull-up" or "pull-down", as configuration files spell it.
constexpr std::string_view GpioBiasName(GpioBias bias) {
  switch (bias) {
    case GpioBias::kAsIs:
      return "as-is";
    case GpioBias::kDisable:
      return "disable";
    case GpioBias::kPullUp:
      return "pull-up";
    case GpioBias::kPullDown:
      return "pull-down";
  }
  return "unknown";
}

// The bias GpioBiasName spells `name`, if any.
constexpr std::optional<GpioBias> GpioBiasFromName(std::string_view name) {
  for (GpioBias bias :
       {GpioBias::kAsIs, GpioBias::kDisable, GpioBias::kPullUp, GpioBias::kPullDown}) {
    if (GpioBiasName(bias) == name) return bias;
  }
  return std::nullopt;
}

// Highest line offset accepted: above any chip this appliance is built on, low enough to catch a
// pin number typed with an extra digit.
inline constexpr int kMaxGpioLineOffset = 4095;

// One line, by name (as the device tree or `gpioinfo` calls it) or by offset on the chip.
struct GpioLine {
  std::string name;  // empty when given by offset
  int offset = -1;   // [0, kMaxGpioLineOffset]; -1 when given by name

  bool operator==(const GpioLine&) const = default;
};

// The chip, the two buttons' lines and how they read.
struct GpioButtonWiring {
  // The chip: its name ("gpiochip0"), its /dev path, its label ("pinctrl-bcm2711") or its number
  // ("0"), as gpiod_chip_open_lookup() and `gpiodetect` understand it.
  std::string chip = "gpiochip0";
  GpioLine start_line;
  GpioLine stop_line;
  // The button pulls the line low when pushed (a switch to ground with a pull-up): the usual
  // wiring.
  bool active_low = true;
  GpioBias bias = GpioBias::kAsIs;

  bool operator==(const GpioButtonWiring&) const = default;
};

}  // namespace vt::hal
