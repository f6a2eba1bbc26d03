#include "hal/gpiod_buttons.h"

#include <gpiod.h>
#include <poll.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <limits>
#include <utility>

#include "base/c_handle.h"
#include "base/errno_text.h"

namespace vt::hal {
namespace {

constexpr size_t kStart = 0;
constexpr size_t kStop = 1;
constexpr std::array<Button, 2> kButtons = {Button::kStart, Button::kStop};
// The v1 kernel queue holds 16 events a line; reading that many at a time empties it in one go.
constexpr unsigned kEventsPerRead = 16;
// Reads per line per Poll: enough to drain a queue that refills while it is read, few enough
// that a line stuck signalling cannot hold up the loop.
constexpr int kMaxReadsPerPoll = 8;
constexpr double kMaxRetryIntervalS = 3600.0;

using ChipPtr = CHandle<gpiod_chip, gpiod_chip_close>;
using LinePtr = CHandle<gpiod_line, gpiod_line_release>;

std::string Quoted(std::string_view text) { return "'" + std::string(text) + "'"; }

// "line 17" or "line 'BTN_START'".
std::string LineLabel(const GpioLine& line) {
  return line.offset >= 0 ? "line " + std::to_string(line.offset) : "line " + Quoted(line.name);
}

std::string ChipLabel(const GpiodButtonsOptions& options) {
  return "GPIO chip " + Quoted(options.chip);
}

// "GPIO chip 'gpiochip0' line 17 (start button)".
std::string LineContext(const GpiodButtonsOptions& options, size_t index) {
  const GpioLine& line = index == kStart ? options.start_line : options.stop_line;
  return ChipLabel(options) + " " + LineLabel(line) + " (" +
         std::string(ButtonName(kButtons[index])) + " button)";
}

int RequestFlags(const GpiodButtonsOptions& options) {
  int flags = options.active_low ? GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW : 0;
  switch (options.bias) {
    case GpioBias::kAsIs:
      break;
    case GpioBias::kDisable:
      flags |= GPIOD_LINE_REQUEST_FLAG_BIAS_DISABLE;
      break;
    case GpioBias::kPullUp:
      flags |= GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_UP;
      break;
    case GpioBias::kPullDown:
      flags |= GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_DOWN;
      break;
  }
  return flags;
}

size_t Index(Button button) { return button == Button::kStart ? kStart : kStop; }

// The chip and its two lines, requested for edge events through libgpiod.
class LibgpiodLines : public GpioButtonLines {
 public:
  // Opens the chip and requests both lines; errors name the chip and line.
  static Result<std::unique_ptr<GpioButtonLines>> Open(const GpiodButtonsOptions& options) {
    auto lines = std::make_unique<LibgpiodLines>();
    errno = 0;
    lines->chip_.reset(gpiod_chip_open_lookup(options.chip.c_str()));
    if (lines->chip_ == nullptr) {
      // open_lookup leaves errno at 0 when nothing matched by name, path, label or number.
      const int error = errno != 0 ? errno : ENOENT;
      return Error{"", 0, ChipLabel(options) + ": cannot open: " + ErrnoText(error)};
    }
    const int flags = RequestFlags(options);
    for (size_t i : {kStart, kStop}) {
      const GpioLine& wanted = i == kStart ? options.start_line : options.stop_line;
      const std::string context = LineContext(options, i);
      errno = 0;
      gpiod_line* line = nullptr;
      if (wanted.offset >= 0) {
        line = gpiod_chip_get_line(lines->chip_.get(), static_cast<unsigned>(wanted.offset));
        if (line == nullptr) {
          const int error = errno != 0 ? errno : EINVAL;
          return Error{"", 0,
                       context + ": no such line (the chip has " +
                           std::to_string(gpiod_chip_num_lines(lines->chip_.get())) +
                           "): " + ErrnoText(error)};
        }
      } else {
        line = gpiod_chip_find_line(lines->chip_.get(), wanted.name.c_str());
        if (line == nullptr) {
          const int error = errno != 0 ? errno : ENOENT;
          return Error{"", 0, context + ": no line of that name: " + ErrnoText(error)};
        }
      }
      if (gpiod_line_request_both_edges_events_flags(line, options.consumer.c_str(), flags) != 0) {
        const int error = errno;  // EBUSY: another program holds the line.
        return Error{"", 0, context + ": cannot request edge events: " + ErrnoText(error)};
      }
      lines->lines_[i].reset(line);
    }
    return std::unique_ptr<GpioButtonLines>(std::move(lines));
  }

  std::string ReadEdges(Button button, std::vector<GpioEdge>* edges) override {
    gpiod_line* line = lines_[Index(button)].get();
    std::array<gpiod_line_event, kEventsPerRead> buffer{};
    for (int attempt = 0; attempt < kMaxReadsPerPoll; ++attempt) {
      pollfd fd{gpiod_line_event_get_fd(line), POLLIN, 0};
      const int ready = ::poll(&fd, 1, 0);
      if (ready < 0) {
        if (errno == EINTR) continue;
        return "cannot wait for events: " + ErrnoText(errno);
      }
      if (ready == 0) return {};
      if ((fd.revents & POLLIN) == 0) {
        // The kernel answers hang-up and error once the chip is gone.
        const char* what = (fd.revents & POLLNVAL) != 0  ? "invalid descriptor"
                           : (fd.revents & POLLHUP) != 0 ? "hang-up"
                                                         : "error";
        return std::string("the device is gone (") + what + "): " + ErrnoText(ENODEV);
      }
      // Only after poll() said so: the descriptor blocks.
      const int count = gpiod_line_event_read_multiple(line, buffer.data(), kEventsPerRead);
      if (count < 0) return "cannot read events: " + ErrnoText(errno);
      for (size_t i = 0; i < static_cast<size_t>(count); ++i) {
        const gpiod_line_event& event = buffer[i];
        edges->push_back(
            {static_cast<double>(event.ts.tv_sec) + static_cast<double>(event.ts.tv_nsec) * 1e-9,
             event.event_type == GPIOD_LINE_EVENT_RISING_EDGE});
      }
    }
    return {};
  }

  std::string ReadLevel(Button button, bool* active) override {
    const int value = gpiod_line_get_value(lines_[Index(button)].get());
    if (value < 0) return "cannot read the level: " + ErrnoText(errno);
    *active = value != 0;
    return {};
  }

  double MonotonicNowS() const override {
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    return static_cast<double>(now.tv_sec) + static_cast<double>(now.tv_nsec) * 1e-9;
  }

 private:
  ChipPtr chip_;
  // Released before the chip closes: members are destroyed in reverse order.
  std::array<LinePtr, 2> lines_;
};

}  // namespace

bool GpiodButtonsOptions::Validate(std::string* reason) const {
  auto fail = [reason](std::string why) {
    if (reason != nullptr) *reason = std::move(why);
    return false;
  };
  if (chip.empty()) return fail("no GPIO chip given");
  for (size_t i : {kStart, kStop}) {
    const GpioLine& line = i == kStart ? start_line : stop_line;
    const std::string button(ButtonName(kButtons[i]));
    if (line.offset < 0 && line.name.empty()) {
      return fail("no GPIO line given for the " + button + " button");
    }
    if (line.offset > kMaxGpioLineOffset) {
      return fail("GPIO line offset " + std::to_string(line.offset) + " of the " + button +
                  " button is above " + std::to_string(kMaxGpioLineOffset));
    }
  }
  if (start_line == stop_line) {
    return fail("the start and stop buttons are on the same GPIO " + LineLabel(start_line));
  }
  std::string debounce_reason;
  if (!debounce.Validate(&debounce_reason)) return fail(debounce_reason);
  if (!(retry_interval_s > 0.0 && retry_interval_s <= kMaxRetryIntervalS)) {
    return fail("retry interval must be more than 0 and at most 3600 s");
  }
  if (consumer.empty()) return fail("the GPIO consumer name is empty");
  return true;
}

double EdgeTimeOnCallerClock(double stamp_s, double earliest_monotonic_s, double monotonic_now_s,
                             double now_s) {
  // std::clamp needs lo <= hi; a clock read out of order must not make that false.
  const double clamped_s =
      std::max(std::min(stamp_s, monotonic_now_s), std::min(earliest_monotonic_s, monotonic_now_s));
  return now_s - (monotonic_now_s - clamped_s);
}

class GpiodButtons::State {
 public:
  State(const GpiodButtonsOptions& options, GpioLinesOpener opener)
      : options_(options),
        opener_(std::move(opener)),
        debouncers_{ButtonDebouncer(Button::kStart, options.debounce),
                    ButtonDebouncer(Button::kStop, options.debounce)} {}

  // Opens the lines; on failure keeps the reason for LastError().
  bool Connect() {
    auto lines = opener_(options_);
    if (!lines.ok()) {
      last_error_ = lines.error().Message();
      return false;
    }
    lines_ = std::move(lines).value();
    fresh_ = true;
    last_error_.clear();
    return true;
  }

  ButtonsStatus Poll(double now_s, std::vector<ButtonEvent>* events) {
    const ButtonsStatus current = lines_ ? ButtonsStatus::kOk : ButtonsStatus::kDisconnected;
    if (!std::isfinite(now_s) || (polled_ && now_s < last_now_s_)) return current;
    polled_ = true;
    last_now_s_ = now_s;

    if (!lines_) {
      if (now_s < next_retry_s_) return ButtonsStatus::kDisconnected;
      next_retry_s_ = now_s + options_.retry_interval_s;
      if (!Connect()) return ButtonsStatus::kDisconnected;
    }
    const double monotonic_now_s = lines_->MonotonicNowS();
    for (size_t i : {kStart, kStop}) {
      const Button button = kButtons[i];
      edges_.clear();
      std::string reason = lines_->ReadEdges(button, &edges_);
      bool active = false;
      if (reason.empty()) reason = lines_->ReadLevel(button, &active);
      if (!reason.empty()) {
        Disconnect(LineContext(options_, i) + ": " + reason, now_s);
        return ButtonsStatus::kDisconnected;
      }
      if (fresh_) {
        // Freshly opened: the level is the truth and a hold already in progress is no press.
        debouncers_[i].Reset(now_s, active);
        continue;
      }
      for (const GpioEdge& edge : edges_) {
        debouncers_[i].Edge(
            EdgeTimeOnCallerClock(edge.monotonic_s, earliest_monotonic_s_, monotonic_now_s, now_s),
            edge.active);
      }
      // Catches a change the kernel's full queue dropped; a no-op when the edges agree.
      debouncers_[i].Edge(now_s, active);
    }
    fresh_ = false;
    earliest_monotonic_s_ = monotonic_now_s;

    const auto first_new = static_cast<std::ptrdiff_t>(events != nullptr ? events->size() : 0);
    for (ButtonDebouncer& debouncer : debouncers_) debouncer.Poll(now_s, events);
    if (events != nullptr) {
      std::stable_sort(
          events->begin() + first_new, events->end(),
          [](const ButtonEvent& a, const ButtonEvent& b) { return a.time_s < b.time_s; });
    }
    return ButtonsStatus::kOk;
  }

  std::string Describe() const {
    std::string details = options_.active_low ? "active-low" : "active-high";
    if (options_.bias != GpioBias::kAsIs) {
      details += ", " + std::string(GpioBiasName(options_.bias));
    }
    return "buttons on " + ChipLabel(options_) + ": start " + LineLabel(options_.start_line) +
           ", stop " + LineLabel(options_.stop_line) + " (" + details + ")";
  }

  const std::string& last_error() const { return last_error_; }
  bool connected() const { return lines_ != nullptr; }
  // The first Poll retries at once.
  void RetryAtFirstPoll() { next_retry_s_ = -std::numeric_limits<double>::infinity(); }

 private:
  void Disconnect(std::string reason, double now_s) {
    lines_.reset();
    last_error_ = std::move(reason);
    next_retry_s_ = now_s + options_.retry_interval_s;
  }

  GpiodButtonsOptions options_;
  GpioLinesOpener opener_;
  std::array<ButtonDebouncer, 2> debouncers_;
  std::unique_ptr<GpioButtonLines> lines_;  // Null while disconnected.
  bool fresh_ = false;                      // Opened since the last Poll.
  std::string last_error_;
  double next_retry_s_ = 0.0;          // Caller's clock.
  double earliest_monotonic_s_ = 0.0;  // No edge is dated before this (the previous Poll).
  bool polled_ = false;
  double last_now_s_ = 0.0;
  std::vector<GpioEdge> edges_;  // Scratch, reused by every Poll.
};

GpiodButtons::GpiodButtons(std::unique_ptr<State> state) : state_(std::move(state)) {}
GpiodButtons::~GpiodButtons() = default;
GpiodButtons::GpiodButtons(GpiodButtons&& other) noexcept = default;
GpiodButtons& GpiodButtons::operator=(GpiodButtons&& other) noexcept = default;

Result<std::unique_ptr<GpiodButtons>> GpiodButtons::OpenWith(const GpiodButtonsOptions& options,
                                                             GpioLinesOpener opener,
                                                             bool retry_when_missing) {
  std::string reason;
  if (!options.Validate(&reason)) return Error{"", 0, "GPIO buttons: " + reason};
  auto state = std::make_unique<State>(options, std::move(opener));
  if (!state->Connect()) {
    if (!retry_when_missing) return Error{"", 0, state->last_error()};
    state->RetryAtFirstPoll();
  }
  return std::unique_ptr<GpiodButtons>(new GpiodButtons(std::move(state)));
}

Result<std::unique_ptr<GpiodButtons>> GpiodButtons::Open(const GpiodButtonsOptions& options) {
  return OpenWith(options, LibgpiodLines::Open, false);
}

Result<std::unique_ptr<GpiodButtons>> GpiodButtons::OpenOrRetry(
    const GpiodButtonsOptions& options) {
  return OpenWith(options, LibgpiodLines::Open, true);
}

ButtonsStatus GpiodButtons::Poll(double now_s, std::vector<ButtonEvent>* events) {
  if (!state_) return ButtonsStatus::kDisconnected;
  return state_->Poll(now_s, events);
}

std::string GpiodButtons::Describe() const {
  return state_ ? state_->Describe() : "GPIO buttons (moved from)";
}

std::string GpiodButtons::LastError() const {
  return state_ ? state_->last_error() : "GPIO buttons: used after being moved from";
}

bool GpiodButtons::connected() const { return state_ && state_->connected(); }

}  // namespace vt::hal
