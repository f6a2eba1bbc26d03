// Buttons on two GPIO lines through libgpiod 1.6 (the v1 API that Debian 12 ships): the real
// backend of the kiosk and bedside units (DESIGN.md, "hal/"). The vendor header stays in the .cc.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/result.h"
#include "hal/button_debouncer.h"
#include "hal/buttons.h"
#include "hal/gpio_options.h"

namespace vt::hal {

// The wiring (hal/gpio_options.h, which config/ fills) and how the buttons are read. The two
// lines must differ.
struct GpiodButtonsOptions : GpioButtonWiring {
  DebounceOptions debounce;
  // How often Poll tries to open the device again while it is gone, seconds, in (0, 3600].
  double retry_interval_s = 1.0;
  // The consumer name the kernel shows for the lines (`gpioinfo`); not empty.
  std::string consumer = "vtherapistd";

  // Whether the rules above hold; when not, says why in `reason` (may be null).
  bool Validate(std::string* reason) const;
};

// One raw edge of a button's line, as the kernel queued it.
struct GpioEdge {
  double monotonic_s = 0.0;  // The kernel's stamp, seconds (CLOCK_MONOTONIC since Linux 5.7).
  bool active = false;       // The line went to its active level (pushed), active_low applied.
};

// The two requested lines GpiodButtons reads: libgpiod's in production, a fake in tests (the
// seam that lets polling, faults and reconnection be tested without GPIO hardware).
class GpioButtonLines {
 public:
  virtual ~GpioButtonLines() = default;
  // Appends `button`'s queued edges, oldest first, without blocking; returns why it could not
  // (e.g. "cannot read events: No such device"), or empty.
  virtual std::string ReadEdges(Button button, std::vector<GpioEdge>* edges) = 0;
  // Sets `*active` to `button`'s level now (true = pushed); returns why it could not, or empty.
  virtual std::string ReadLevel(Button button, bool* active) = 0;
  // The clock the edges are stamped with, now, seconds.
  virtual double MonotonicNowS() const = 0;
};

// Opens the lines `options` name; errors name the chip, the line and the cause.
using GpioLinesOpener =
    std::function<Result<std::unique_ptr<GpioButtonLines>>(const GpiodButtonsOptions& options)>;

// Where an edge stamped `stamp_s` falls on the caller's clock, given that the caller's `now_s`
// is `monotonic_now_s` on the stamp's clock and that the edge came after `earliest_monotonic_s`:
// now_s minus the edge's age, the stamp first clamped to [earliest_monotonic_s, monotonic_now_s]
// so that a stamp from another clock still lands in the right interval.
double EdgeTimeOnCallerClock(double stamp_s, double earliest_monotonic_s, double monotonic_now_s,
                             double now_s);

// The start and stop buttons on GPIO lines, edges debounced in software (ButtonDebouncer).
//
// Timing: the kernel stamps each edge with CLOCK_MONOTONIC (kernels before 5.7 used the real-time
// clock). Poll maps a stamp onto the caller's clock by its age (EdgeTimeOnCallerClock), clamped
// between the previous Poll and now, so a stamp from another clock lands within one tick instead
// of anywhere. The first Poll after the lines open reads their levels and drops the edges queued
// before it. The kernel queues only 16 edges a line; should a bounce overflow it between two
// Polls, Poll reads the line's level as well and feeds any change the queue lost, dated at that
// Poll.
//
// Faults: a failed read (the chip was unbound or unplugged: ENODEV) makes that Poll and the
// following ones return kDisconnected with LastError() naming the chip, the line and the cause;
// Poll then tries to open the device again every retry_interval_s and returns kOk once it can.
// A press in progress across a fault, or a button held when the device opens, gives no event.
// Move-only; a moved-from object only answers kDisconnected. Not thread-safe.
class GpiodButtons : public Buttons {
 public:
  // Opens the chip and requests both lines for edge events now. Errors name the chip, the
  // line and the button, with the system's reason (errno text); invalid options are errors too.
  static Result<std::unique_ptr<GpiodButtons>> Open(const GpiodButtonsOptions& options);

  // Like Open, but a device that cannot be opened is not an error: the buttons start out
  // disconnected (LastError() says why) and Poll tries again from its first call, so a unit booted
  // with the buttons unplugged works once they are plugged in. Only invalid options fail.
  static Result<std::unique_ptr<GpiodButtons>> OpenOrRetry(const GpiodButtonsOptions& options);

  // Open (or, with `retry_when_missing`, OpenOrRetry) with lines from `opener` instead of
  // libgpiod's; for tests and other line drivers.
  static Result<std::unique_ptr<GpiodButtons>> OpenWith(const GpiodButtonsOptions& options,
                                                        GpioLinesOpener opener,
                                                        bool retry_when_missing);

  ~GpiodButtons() override;
  GpiodButtons(GpiodButtons&& other) noexcept;
  GpiodButtons& operator=(GpiodButtons&& other) noexcept;

  // Reads the queued edges without blocking, debounces them and appends the presses recognised
  // by `now_s`; see the class comment for timing, faults and reconnection.
  ButtonsStatus Poll(double now_s, std::vector<ButtonEvent>* events) override;

  // E.g. "buttons on GPIO chip 'gpiochip0': start line 17, stop line 'BTN_STOP' (active-low,
  // pull-up)".
  std::string Describe() const override;

  // Why the buttons are disconnected (the fault, or the latest failed reopening); empty when
  // connected.
  std::string LastError() const override;

  // Whether the lines are open now.
  bool connected() const;

 private:
  class State;
  explicit GpiodButtons(std::unique_ptr<State> state);

  std::unique_ptr<State> state_;  // Null once moved from.
};

}  // namespace vt::hal
