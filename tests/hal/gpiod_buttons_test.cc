// The build machine has no GPIO chip (and gpio-sim cannot load), so libgpiod itself is tested
// for what runs without one: option rules, the errors of a missing chip, the disconnected state.
// Polling, debouncing, faults and reconnection are tested through fake lines (GpioButtonLines).
#include "hal/gpiod_buttons.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "test_support.h"

namespace vt::hal {
namespace {

// A chip no machine has: neither a name, a path, a label nor a number.
constexpr char kMissingChip[] = "vt-test-no-such-gpiochip";

GpiodButtonsOptions ValidOptions() {
  GpiodButtonsOptions options;
  options.chip = kMissingChip;
  options.start_line = {"", 17};
  options.stop_line = {"BTN_STOP", -1};
  return options;
}

// Why `options` are invalid, or "(valid)".
std::string Invalid(const GpiodButtonsOptions& options) {
  std::string reason;
  return options.Validate(&reason) ? "(valid)" : reason;
}

TEST(GpiodButtonsOptions, AcceptsLinesByOffsetOrName) {
  EXPECT_EQ(Invalid(ValidOptions()), "(valid)");
  GpiodButtonsOptions options = ValidOptions();
  options.start_line = {"BTN_START", -1};
  options.stop_line = {"", 0};
  options.active_low = true;
  options.bias = GpioBias::kPullUp;
  EXPECT_EQ(Invalid(options), "(valid)");
  EXPECT_TRUE(options.Validate(nullptr));
}

TEST(GpiodButtonsOptions, NeedsAChipAndBothLines) {
  EXPECT_EQ(Invalid(GpiodButtonsOptions{}), "no GPIO line given for the start button");
  GpiodButtonsOptions options = ValidOptions();
  options.stop_line = {};
  EXPECT_EQ(Invalid(options), "no GPIO line given for the stop button");
  options = ValidOptions();
  options.chip.clear();
  EXPECT_EQ(Invalid(options), "no GPIO chip given");
  EXPECT_FALSE(options.Validate(nullptr));
}

TEST(GpiodButtonsOptions, RejectsBothButtonsOnOneLine) {
  GpiodButtonsOptions options = ValidOptions();
  options.stop_line = {"", 17};
  EXPECT_EQ(Invalid(options), "the start and stop buttons are on the same GPIO line 17");
  options.start_line = options.stop_line = {"BTN", -1};
  EXPECT_EQ(Invalid(options), "the start and stop buttons are on the same GPIO line 'BTN'");
}

TEST(GpiodButtonsOptions, RejectsAnOffsetTooLarge) {
  GpiodButtonsOptions options = ValidOptions();
  // The one range, hal/gpio_options.h's, which the configuration's reader also applies.
  options.stop_line = {"", kMaxGpioLineOffset + 1};
  EXPECT_EQ(Invalid(options), "GPIO line offset 4096 of the stop button is above 4095");
  options.stop_line = {"", kMaxGpioLineOffset};
  EXPECT_EQ(Invalid(options), "(valid)");
}

TEST(GpiodButtonsOptions, RejectsBadTimesAndAnEmptyConsumer) {
  GpiodButtonsOptions options = ValidOptions();
  options.debounce.debounce_s = -0.01;
  EXPECT_EQ(Invalid(options), "debounce time must be between 0 and 1 s");
  options = ValidOptions();
  options.debounce.long_press_s = 0.01;
  EXPECT_NE(Invalid(options).find("long-press time"), std::string::npos);
  for (double interval : {0.0, -1.0, 3601.0, std::numeric_limits<double>::quiet_NaN()}) {
    options = ValidOptions();
    options.retry_interval_s = interval;
    EXPECT_EQ(Invalid(options), "retry interval must be more than 0 and at most 3600 s");
  }
  options = ValidOptions();
  options.consumer.clear();
  EXPECT_EQ(Invalid(options), "the GPIO consumer name is empty");
}

TEST(GpioBias, NamesRoundTrip) {
  for (GpioBias bias :
       {GpioBias::kAsIs, GpioBias::kDisable, GpioBias::kPullUp, GpioBias::kPullDown}) {
    EXPECT_EQ(GpioBiasFromName(GpioBiasName(bias)), bias);
  }
  EXPECT_EQ(GpioBiasName(GpioBias::kPullUp), "pull-up");
  EXPECT_EQ(GpioBiasFromName("pullup"), std::nullopt);
}

TEST(GpiodButtons, OpenRejectsInvalidOptions) {
  GpiodButtonsOptions options = ValidOptions();
  options.start_line = {};
  const auto buttons = GpiodButtons::Open(options);
  ASSERT_FALSE(buttons.ok());
  EXPECT_EQ(buttons.error().Message(), "GPIO buttons: no GPIO line given for the start button");
  EXPECT_FALSE(GpiodButtons::OpenOrRetry(options).ok());
}

TEST(GpiodButtons, OpenOnAMissingChipFailsNamingIt) {
  const auto buttons = GpiodButtons::Open(ValidOptions());
  ASSERT_FALSE(buttons.ok());
  EXPECT_EQ(buttons.error().Message(), "GPIO chip '" + std::string(kMissingChip) +
                                           "': cannot open: No such file or directory");
}

TEST(GpiodButtons, OpenOnAMissingChipPathFailsNamingIt) {
  GpiodButtonsOptions options = ValidOptions();
  options.chip = test::TempDir("gpiod_missing").string() + "/gpiochip7";
  const auto buttons = GpiodButtons::Open(options);
  ASSERT_FALSE(buttons.ok());
  EXPECT_NE(buttons.error().Message().find("GPIO chip '" + options.chip + "': cannot open: "),
            std::string::npos)
      << buttons.error().Message();
}

TEST(GpiodButtons, OpenOnAFileThatIsNoChipFailsNamingIt) {
  GpiodButtonsOptions options = ValidOptions();
  options.chip = "/dev/null";
  const auto buttons = GpiodButtons::Open(options);
  ASSERT_FALSE(buttons.ok());
  EXPECT_NE(buttons.error().Message().find("GPIO chip '/dev/null': cannot open: "),
            std::string::npos)
      << buttons.error().Message();
}

TEST(GpiodButtons, OpenOrRetryStartsDisconnectedAndKeepsSayingWhy) {
  auto opened = GpiodButtons::OpenOrRetry(ValidOptions());
  ASSERT_TRUE(opened.ok()) << opened.error().Message();
  GpiodButtons& buttons = **opened;
  EXPECT_FALSE(buttons.connected());
  const std::string why =
      "GPIO chip '" + std::string(kMissingChip) + "': cannot open: No such file or directory";
  EXPECT_EQ(buttons.LastError(), why);
  std::vector<ButtonEvent> events;
  // The first Poll retries at once, later ones about once a second; none throws or blocks.
  for (int tick = 0; tick < 90; ++tick) {
    ASSERT_EQ(buttons.Poll(100.0 + tick / 30.0, &events), ButtonsStatus::kDisconnected);
  }
  EXPECT_EQ(buttons.Poll(std::numeric_limits<double>::quiet_NaN(), &events),
            ButtonsStatus::kDisconnected);
  EXPECT_EQ(buttons.Poll(200.0, nullptr), ButtonsStatus::kDisconnected);
  EXPECT_TRUE(events.empty());
  EXPECT_EQ(buttons.LastError(), why);
  EXPECT_FALSE(buttons.connected());
}

TEST(GpiodButtons, DescribesTheChipLinesAndWiring) {
  GpiodButtonsOptions options = ValidOptions();
  options.active_low = true;
  options.bias = GpioBias::kPullUp;
  auto opened = GpiodButtons::OpenOrRetry(options);
  ASSERT_TRUE(opened.ok()) << opened.error().Message();
  EXPECT_EQ((*opened)->Describe(), "buttons on GPIO chip '" + std::string(kMissingChip) +
                                       "': start line 17, stop line 'BTN_STOP' "
                                       "(active-low, pull-up)");
}

TEST(GpiodButtons, AMovedFromObjectOnlyAnswersDisconnected) {
  auto opened = GpiodButtons::OpenOrRetry(ValidOptions());
  ASSERT_TRUE(opened.ok()) << opened.error().Message();
  GpiodButtons moved(std::move(**opened));
  GpiodButtons& original = **opened;
  std::vector<ButtonEvent> events;
  // NOLINTNEXTLINE(bugprone-use-after-move): what happens after a move is the point.
  EXPECT_EQ(original.Poll(1.0, &events), ButtonsStatus::kDisconnected);
  EXPECT_EQ(original.LastError(), "GPIO buttons: used after being moved from");
  EXPECT_EQ(original.Describe(), "GPIO buttons (moved from)");
  EXPECT_FALSE(original.connected());
  EXPECT_NE(moved.LastError().find(kMissingChip), std::string::npos);
  EXPECT_EQ(moved.Poll(1.0, &events), ButtonsStatus::kDisconnected);
  EXPECT_TRUE(events.empty());
}

// --- Through fake lines ---------------------------------------------------------------------

constexpr double kTimeTolerance = 1e-9;
constexpr double kTickS = 1.0 / 30.0;
// The fake kernel clock reads the caller's clock plus this.
constexpr double kMonotonicOffsetS = 1000.0;

// A pretend chip, shared by the test and every FakeLines handed out for it (one per opening).
struct FakeGpio {
  bool present = true;
  int opens = 0;  // Calls of the opener, successful or not.
  std::string open_error = "GPIO chip 'fake': cannot open: No such file or directory";
  std::string read_error;  // When not empty, every read fails with it.
  double monotonic_now_s = kMonotonicOffsetS;
  std::array<std::vector<GpioEdge>, 2> queued;
  std::array<bool, 2> level = {false, false};

  static size_t Index(Button button) { return button == Button::kStart ? 0 : 1; }
  // An edge at `time_s` on the caller's clock, queued and applied to the level.
  void Edge(Button button, double time_s, bool active) {
    queued[Index(button)].push_back({time_s + kMonotonicOffsetS, active});
    level[Index(button)] = active;
  }
  // Alternating edges, down first, at `times` on the caller's clock.
  void Edges(Button button, const std::vector<double>& times) {
    bool active = true;
    for (double t : times) {
      Edge(button, t, active);
      active = !active;
    }
  }
};

class FakeLines : public GpioButtonLines {
 public:
  explicit FakeLines(FakeGpio* gpio) : gpio_(gpio) {}
  std::string ReadEdges(Button button, std::vector<GpioEdge>* edges) override {
    if (!gpio_->read_error.empty()) return gpio_->read_error;
    auto& queued = gpio_->queued[FakeGpio::Index(button)];
    edges->insert(edges->end(), queued.begin(), queued.end());
    queued.clear();
    return {};
  }
  std::string ReadLevel(Button button, bool* active) override {
    if (!gpio_->read_error.empty()) return gpio_->read_error;
    *active = gpio_->level[FakeGpio::Index(button)];
    return {};
  }
  double MonotonicNowS() const override { return gpio_->monotonic_now_s; }

 private:
  FakeGpio* gpio_;
};

GpioLinesOpener FakeOpener(FakeGpio* gpio) {
  return [gpio](const GpiodButtonsOptions&) -> Result<std::unique_ptr<GpioButtonLines>> {
    ++gpio->opens;
    if (!gpio->present) return Error{"", 0, gpio->open_error};
    return std::unique_ptr<GpioButtonLines>(std::make_unique<FakeLines>(gpio));
  };
}

std::unique_ptr<GpiodButtons> OpenFake(FakeGpio* gpio, bool retry_when_missing = false) {
  auto opened = GpiodButtons::OpenWith(ValidOptions(), FakeOpener(gpio), retry_when_missing);
  EXPECT_TRUE(opened.ok()) << opened.error().Message();
  return opened.ok() ? std::move(opened).value() : nullptr;
}

// Polls at `now_s` on the caller's clock, the fake kernel clock moving along.
ButtonsStatus PollAt(GpiodButtons& buttons, FakeGpio& gpio, double now_s,
                     std::vector<ButtonEvent>* events) {
  gpio.monotonic_now_s = now_s + kMonotonicOffsetS;
  return buttons.Poll(now_s, events);
}

// Polls at the loop rate over [from_s, to_s], expecting `status` every time.
std::vector<ButtonEvent> PollTicks(GpiodButtons& buttons, FakeGpio& gpio, double from_s,
                                   double to_s, ButtonsStatus status = ButtonsStatus::kOk) {
  std::vector<ButtonEvent> events;
  for (int tick = 0; from_s + tick * kTickS <= to_s; ++tick) {
    EXPECT_EQ(PollAt(buttons, gpio, from_s + tick * kTickS, &events), status);
  }
  EXPECT_EQ(PollAt(buttons, gpio, to_s, &events), status);
  return events;
}

::testing::AssertionResult IsEvent(const ButtonEvent& event, Button button, PressKind kind,
                                   double time_s) {
  if (event.button == button && event.kind == kind &&
      std::abs(event.time_s - time_s) <= kTimeTolerance) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << ButtonName(event.button) << " " << PressKindName(event.kind) << " at " << event.time_s
         << ", expected " << ButtonName(button) << " " << PressKindName(kind) << " at " << time_s;
}

TEST(EdgeTimeOnCallerClock, SubtractsTheEdgesAgeFromNow) {
  EXPECT_NEAR(EdgeTimeOnCallerClock(1000.25, 1000.0, 1000.5, 7.5), 7.25, kTimeTolerance);
  EXPECT_NEAR(EdgeTimeOnCallerClock(1000.5, 1000.0, 1000.5, 7.5), 7.5, kTimeTolerance);
}

TEST(EdgeTimeOnCallerClock, KeepsAStampFromAnotherClockWithinThePollInterval) {
  // A real-time stamp (an old kernel) is decades off the monotonic clock.
  EXPECT_NEAR(EdgeTimeOnCallerClock(1.7e9, 1000.0, 1000.5, 7.5), 7.5, kTimeTolerance);
  EXPECT_NEAR(EdgeTimeOnCallerClock(3.0, 1000.0, 1000.5, 7.5), 7.0, kTimeTolerance);
  // A previous Poll stamped after this one (clocks read out of order) pins it to now.
  EXPECT_NEAR(EdgeTimeOnCallerClock(999.0, 1001.0, 1000.5, 7.5), 7.5, kTimeTolerance);
}

TEST(GpiodButtons, DebouncesEdgesFromTheLinesIntoOnePressDatedOnTheCallersClock) {
  FakeGpio gpio;
  auto buttons = OpenFake(&gpio);
  ASSERT_NE(buttons, nullptr);
  EXPECT_TRUE(buttons->connected());
  EXPECT_EQ(buttons->LastError(), "");
  EXPECT_TRUE(PollTicks(*buttons, gpio, 0.0, 1.0).empty());
  // Six bouncing edges down, a hold, four coming up: all queued before the next Poll.
  gpio.Edges(Button::kStart, {1.001, 1.003, 1.004, 1.006, 1.008, 1.010, 1.015});
  gpio.Edges(Button::kStart, {1.300, 1.302, 1.303, 1.305});
  std::vector<ButtonEvent> events;
  EXPECT_EQ(PollAt(*buttons, gpio, 1.31, &events), ButtonsStatus::kOk);
  EXPECT_TRUE(events.empty());  // The release has not settled yet.
  events = PollTicks(*buttons, gpio, 1.32, 2.0);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_TRUE(IsEvent(events[0], Button::kStart, PressKind::kShort, 1.305));
}

TEST(GpiodButtons, ReportsALongPressOnceAndOrdersBothButtonsByTime) {
  FakeGpio gpio;
  auto buttons = OpenFake(&gpio);
  ASSERT_NE(buttons, nullptr);
  EXPECT_TRUE(PollTicks(*buttons, gpio, 0.0, 0.5).empty());
  gpio.Edges(Button::kStart, {0.6});      // Held from here...
  gpio.Edges(Button::kStop, {0.7, 0.8});  // ...while STOP is tapped.
  auto events = PollTicks(*buttons, gpio, 0.9, 3.0);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_TRUE(IsEvent(events[0], Button::kStop, PressKind::kShort, 0.8));
  EXPECT_TRUE(IsEvent(events[1], Button::kStart, PressKind::kLong, 2.1));
  gpio.Edge(Button::kStart, 3.1, false);
  EXPECT_TRUE(PollTicks(*buttons, gpio, 3.1, 4.0).empty());

  // Two presses on different lines read in one late Poll still come out in time order.
  gpio.Edges(Button::kStart, {4.4, 4.5});
  gpio.Edges(Button::kStop, {4.1, 4.2});
  events.clear();
  EXPECT_EQ(PollAt(*buttons, gpio, 5.0, &events), ButtonsStatus::kOk);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_TRUE(IsEvent(events[0], Button::kStop, PressKind::kShort, 4.2));
  EXPECT_TRUE(IsEvent(events[1], Button::kStart, PressKind::kShort, 4.5));
}

TEST(GpiodButtons, AButtonHeldWhenTheLinesOpenIsNoPress) {
  FakeGpio gpio;
  gpio.level[0] = true;                     // START held (or stuck) at boot...
  gpio.Edges(Button::kStop, {-0.5, -0.4});  // ...and a STOP press queued before the first Poll.
  auto buttons = OpenFake(&gpio);
  ASSERT_NE(buttons, nullptr);
  EXPECT_TRUE(PollTicks(*buttons, gpio, 0.0, 3.0).empty());
  gpio.Edge(Button::kStart, 3.0, false);
  EXPECT_TRUE(PollTicks(*buttons, gpio, 3.0, 4.0).empty());
  gpio.Edges(Button::kStart, {4.0, 4.1});
  const auto events = PollTicks(*buttons, gpio, 4.2, 5.0);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_TRUE(IsEvent(events[0], Button::kStart, PressKind::kShort, 4.1));
}

TEST(GpiodButtons, ALevelChangeTheKernelQueueLostStillCounts) {
  FakeGpio gpio;
  auto buttons = OpenFake(&gpio);
  ASSERT_NE(buttons, nullptr);
  EXPECT_TRUE(PollTicks(*buttons, gpio, 0.0, 1.0).empty());
  gpio.level[1] = true;  // STOP went down, but its edge was dropped.
  EXPECT_TRUE(PollTicks(*buttons, gpio, 1.1, 1.5).empty());
  gpio.level[1] = false;  // And up again, likewise.
  const auto events = PollTicks(*buttons, gpio, 1.6, 2.0);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_TRUE(IsEvent(events[0], Button::kStop, PressKind::kShort, 1.6));
}

TEST(GpiodButtons, AVanishedDeviceIsReportedNamingItAndReopenedAboutEverySecond) {
  FakeGpio gpio;
  auto buttons = OpenFake(&gpio);
  ASSERT_NE(buttons, nullptr);
  EXPECT_EQ(gpio.opens, 1);
  EXPECT_TRUE(PollTicks(*buttons, gpio, 0.0, 1.0).empty());
  gpio.Edges(Button::kStart, {1.5});  // A press in progress when the device goes.

  gpio.read_error = "cannot read events: No such device";
  std::vector<ButtonEvent> events;
  EXPECT_EQ(PollAt(*buttons, gpio, 2.0, &events), ButtonsStatus::kDisconnected);
  const std::string why = "GPIO chip '" + std::string(kMissingChip) +
                          "' line 17 (start button): cannot read events: No such device";
  EXPECT_EQ(buttons->LastError(), why);
  EXPECT_FALSE(buttons->connected());
  // Until the retry interval has passed, Poll does not even try.
  gpio.present = false;
  gpio.read_error.clear();
  EXPECT_TRUE(PollTicks(*buttons, gpio, 2.0, 2.99, ButtonsStatus::kDisconnected).empty());
  EXPECT_EQ(gpio.opens, 1);
  EXPECT_EQ(buttons->LastError(), why);
  // Then about once a second, each failure saying why.
  EXPECT_TRUE(PollTicks(*buttons, gpio, 3.0, 5.5, ButtonsStatus::kDisconnected).empty());
  EXPECT_EQ(gpio.opens, 4);  // At 3, 4 and 5 s.
  EXPECT_EQ(buttons->LastError(), gpio.open_error);

  // Plugged back in, with START released meanwhile: it works again, the lost press gives nothing.
  gpio.present = true;
  gpio.level = {false, false};
  gpio.queued = {};
  EXPECT_EQ(PollAt(*buttons, gpio, 5.9, &events), ButtonsStatus::kDisconnected);
  EXPECT_EQ(PollAt(*buttons, gpio, 6.0, &events), ButtonsStatus::kOk);
  EXPECT_EQ(gpio.opens, 5);
  EXPECT_TRUE(buttons->connected());
  EXPECT_EQ(buttons->LastError(), "");
  EXPECT_TRUE(events.empty());
  gpio.Edges(Button::kStop, {6.5, 6.7});
  events = PollTicks(*buttons, gpio, 6.8, 7.5);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_TRUE(IsEvent(events[0], Button::kStop, PressKind::kShort, 6.7));
}

TEST(GpiodButtons, OpenWithReturnsTheOpenersErrorUnlessToldToRetry) {
  FakeGpio gpio;
  gpio.present = false;
  const auto failed = GpiodButtons::OpenWith(ValidOptions(), FakeOpener(&gpio), false);
  ASSERT_FALSE(failed.ok());
  EXPECT_EQ(failed.error().Message(), gpio.open_error);

  auto buttons = OpenFake(&gpio, /*retry_when_missing=*/true);
  ASSERT_NE(buttons, nullptr);
  EXPECT_EQ(buttons->LastError(), gpio.open_error);
  gpio.present = true;
  std::vector<ButtonEvent> events;
  EXPECT_EQ(PollAt(*buttons, gpio, 0.0, &events), ButtonsStatus::kOk);  // The first Poll retries.
  EXPECT_EQ(gpio.opens, 3);
}

TEST(GpiodButtons, IgnoresABackwardsClockAndStillDrainsWithNoVector) {
  FakeGpio gpio;
  auto buttons = OpenFake(&gpio);
  ASSERT_NE(buttons, nullptr);
  EXPECT_TRUE(PollTicks(*buttons, gpio, 0.0, 1.0).empty());
  gpio.Edges(Button::kStart, {1.1, 1.2});
  EXPECT_EQ(PollAt(*buttons, gpio, 2.0, nullptr), ButtonsStatus::kOk);  // Discarded.
  std::vector<ButtonEvent> events;
  EXPECT_EQ(PollAt(*buttons, gpio, 1.5, &events), ButtonsStatus::kOk);  // Backwards.
  EXPECT_EQ(buttons->Poll(std::numeric_limits<double>::quiet_NaN(), &events), ButtonsStatus::kOk);
  EXPECT_TRUE(PollTicks(*buttons, gpio, 2.0, 3.0).empty());
  EXPECT_EQ(gpio.queued[0].size(), 0u);
}

}  // namespace
}  // namespace vt::hal
