#include "hal/button_debouncer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "test_support.h"

namespace vt::hal {
namespace {

constexpr double kTimeTolerance = 1e-9;
constexpr double kTickS = 1.0 / 30.0;  // The daemon's loop rate.

std::vector<ButtonEvent> PollEvents(ButtonDebouncer& debouncer, double now_s) {
  std::vector<ButtonEvent> events;
  debouncer.Poll(now_s, &events);
  return events;
}

// Polls at the loop rate from `from_s` up to and including `to_s`, gathering every event.
std::vector<ButtonEvent> PollTicks(ButtonDebouncer& debouncer, double from_s, double to_s) {
  std::vector<ButtonEvent> events;
  for (int tick = 0; from_s + tick * kTickS <= to_s; ++tick) {
    debouncer.Poll(from_s + tick * kTickS, &events);
  }
  debouncer.Poll(to_s, &events);
  return events;
}

// Feeds alternating edges (down first) at `times`.
void FeedEdges(ButtonDebouncer& debouncer, const std::vector<double>& times, bool first_down) {
  bool pressed = first_down;
  for (double t : times) {
    debouncer.Edge(t, pressed);
    pressed = !pressed;
  }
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

TEST(DebounceOptions, DefaultsAreThirtyMillisecondsAndOneAndAHalfSeconds) {
  const DebounceOptions options;
  EXPECT_EQ(options.debounce_s, 0.030);
  EXPECT_EQ(options.long_press_s, 1.5);
  EXPECT_TRUE(options.Validate(nullptr));
}

TEST(DebounceOptions, RejectsOutOfRangeTimesAndSaysWhy) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<DebounceOptions> invalid = {
      {.debounce_s = -0.001}, {.debounce_s = 1.5, .long_press_s = 2.0},
      {.debounce_s = nan},    {.long_press_s = 0.030},
      {.long_press_s = 0.01}, {.long_press_s = 61.0},
      {.long_press_s = nan},  {.long_press_s = std::numeric_limits<double>::infinity()}};
  for (const DebounceOptions& options : invalid) {
    std::string reason;
    EXPECT_FALSE(options.Validate(&reason)) << options.debounce_s << " / " << options.long_press_s;
    EXPECT_FALSE(reason.empty());
    EXPECT_FALSE(options.Validate(nullptr));
    EXPECT_THROW(ButtonDebouncer(Button::kStart, options), std::invalid_argument);
  }
  EXPECT_TRUE((DebounceOptions{.debounce_s = 0.0, .long_press_s = 0.001}).Validate(nullptr));
}

TEST(ButtonDebouncer, ReportsACleanShortPressOnceItsReleaseHasSettled) {
  ButtonDebouncer debouncer(Button::kStart);
  debouncer.Edge(1.0, true);
  EXPECT_TRUE(PollEvents(debouncer, 1.029).empty());
  EXPECT_FALSE(debouncer.pressed());
  EXPECT_TRUE(PollEvents(debouncer, 1.030).empty());
  EXPECT_TRUE(debouncer.pressed());
  debouncer.Edge(1.2, false);
  EXPECT_TRUE(PollEvents(debouncer, 1.229).empty());
  const auto events = PollEvents(debouncer, 1.230);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_TRUE(IsEvent(events[0], Button::kStart, PressKind::kShort, 1.2));
  EXPECT_FALSE(debouncer.pressed());
  EXPECT_TRUE(debouncer.idle());
  EXPECT_TRUE(PollEvents(debouncer, 5.0).empty());
}

TEST(ButtonDebouncer, BouncingEdgesGiveExactlyOnePress) {
  ButtonDebouncer debouncer(Button::kStop);
  // Six transitions within 10 ms going down, a 200 ms hold, six more coming up.
  FeedEdges(debouncer, {2.000, 2.002, 2.004, 2.006, 2.008, 2.010}, true);
  debouncer.Edge(2.010, true);  // A repeat of the level it has: ignored.
  debouncer.Edge(2.012, true);  // Settles pressed.
  std::vector<ButtonEvent> events = PollTicks(debouncer, 2.0, 2.2);
  FeedEdges(debouncer, {2.200, 2.201, 2.203, 2.204, 2.207, 2.209}, false);
  debouncer.Edge(2.211, false);  // Settles released.
  const auto later = PollTicks(debouncer, 2.2, 3.0);
  events.insert(events.end(), later.begin(), later.end());
  ASSERT_EQ(events.size(), 1u);
  EXPECT_TRUE(IsEvent(events[0], Button::kStop, PressKind::kShort, 2.211));
}

TEST(ButtonDebouncer, AnyBurstOfBouncesAroundAPressGivesOnePress) {
  std::mt19937 random(20240611);
  std::uniform_real_distribution<double> gap_s(0.0002, 0.0045);
  std::uniform_int_distribution<int> transitions(0, 4);  // Extra pairs of bounces.
  std::uniform_real_distribution<double> hold_s(0.06, 1.3);
  for (int trial = 0; trial < 200; ++trial) {
    ButtonDebouncer debouncer(Button::kStart);
    std::vector<ButtonEvent> events;
    double t = 10.0;
    // Down with bounces: down, (up, down) * n; release likewise: up, (down, up) * n.
    for (bool down : {true, false}) {
      debouncer.Edge(t, down);
      for (int i = transitions(random); i > 0; --i) {
        t += gap_s(random);
        debouncer.Edge(t, !down);
        t += gap_s(random);
        debouncer.Edge(t, down);
      }
      const double settled_s = t;
      // The daemon polls at its own rate, out of step with the edges.
      for (double now = std::floor(settled_s / kTickS) * kTickS; now < settled_s + 0.1;
           now += kTickS) {
        debouncer.Poll(now, &events);
      }
      t = settled_s + (down ? hold_s(random) : 0.0);
    }
    ASSERT_EQ(events.size(), 1u) << "trial " << trial;
    EXPECT_EQ(events[0].kind, PressKind::kShort) << "trial " << trial;
  }
}

TEST(ButtonDebouncer, AGlitchShorterThanTheDebounceTimeIsNoPress) {
  ButtonDebouncer debouncer(Button::kStart);
  debouncer.Edge(1.0, true);
  debouncer.Edge(1.029, false);
  EXPECT_TRUE(PollTicks(debouncer, 1.0, 3.0).empty());
  EXPECT_FALSE(debouncer.pressed());
  EXPECT_TRUE(debouncer.idle());
}

TEST(ButtonDebouncer, ReportsALongPressOnceWhenTheHoldReachesTheThreshold) {
  ButtonDebouncer debouncer(Button::kStart);
  debouncer.Edge(0.0, true);
  EXPECT_TRUE(PollTicks(debouncer, 0.0, 1.49).empty());
  auto events = PollEvents(debouncer, 1.5);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_TRUE(IsEvent(events[0], Button::kStart, PressKind::kLong, 1.5));
  EXPECT_TRUE(PollTicks(debouncer, 1.5, 4.0).empty());  // Still held: nothing more.
  debouncer.Edge(4.0, false);
  EXPECT_TRUE(PollTicks(debouncer, 4.0, 5.0).empty());  // Nor on release.
  EXPECT_TRUE(debouncer.idle());
}

TEST(ButtonDebouncer, ReportsALongPressEvenWhenPolledOnlyLongAfter) {
  ButtonDebouncer debouncer(Button::kStop);
  debouncer.Edge(0.0, true);
  debouncer.Edge(3.0, false);
  const auto events = PollEvents(debouncer, 10.0);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_TRUE(IsEvent(events[0], Button::kStop, PressKind::kLong, 1.5));
}

TEST(ButtonDebouncer, TellsAShortFromALongPressAtTheThreshold) {
  ButtonDebouncer debouncer(Button::kStart, {.debounce_s = 0.03, .long_press_s = 1.0});
  debouncer.Edge(0.0, true);
  debouncer.Edge(0.999, false);  // Just short of the threshold.
  debouncer.Edge(2.0, true);
  debouncer.Edge(3.0, false);  // Exactly at it.
  const auto events = PollTicks(debouncer, 0.0, 4.0);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_TRUE(IsEvent(events[0], Button::kStart, PressKind::kShort, 0.999));
  EXPECT_TRUE(IsEvent(events[1], Button::kStart, PressKind::kLong, 3.0));
}

TEST(ButtonDebouncer, AGlitchDuringAHoldDoesNotSplitIt) {
  ButtonDebouncer debouncer(Button::kStart);
  debouncer.Edge(0.0, true);
  debouncer.Edge(0.5, false);
  debouncer.Edge(0.505, true);  // A 5 ms dropout of a dirty contact.
  debouncer.Edge(1.0, false);
  debouncer.Edge(3.0, true);
  debouncer.Edge(4.0, false);
  debouncer.Edge(4.02, true);  // Another during a long hold.
  const auto events = PollTicks(debouncer, 0.0, 6.0);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_TRUE(IsEvent(events[0], Button::kStart, PressKind::kShort, 1.0));
  EXPECT_TRUE(IsEvent(events[1], Button::kStart, PressKind::kLong, 4.5));
}

TEST(ButtonDebouncer, WaitsOutABounceAtTheLongPressThresholdBeforeDeciding) {
  // The contact opens just before the threshold; whether the hold was long depends on whether
  // it stays open, which is known debounce_s later.
  ButtonDebouncer bounced(Button::kStart);
  bounced.Edge(0.0, true);
  bounced.Edge(1.49, false);
  EXPECT_TRUE(PollEvents(bounced, 1.5).empty());
  bounced.Edge(1.51, true);  // It was a bounce.
  auto events = PollEvents(bounced, 1.51);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_TRUE(IsEvent(events[0], Button::kStart, PressKind::kLong, 1.5));

  ButtonDebouncer released(Button::kStart);
  released.Edge(0.0, true);
  released.Edge(1.49, false);
  EXPECT_TRUE(PollEvents(released, 1.5).empty());
  events = PollEvents(released, 1.52);  // It was a release.
  ASSERT_EQ(events.size(), 1u);
  EXPECT_TRUE(IsEvent(events[0], Button::kStart, PressKind::kShort, 1.49));
}

TEST(ButtonDebouncer, SortsOutABatchOfEdgesFedBeforeOnePoll) {
  ButtonDebouncer debouncer(Button::kStop);
  FeedEdges(debouncer, {0.0, 0.1, 0.2, 0.201, 0.203, 0.4, 1.0, 3.0}, true);
  const auto events = PollEvents(debouncer, 5.0);
  ASSERT_EQ(events.size(), 3u);
  EXPECT_TRUE(IsEvent(events[0], Button::kStop, PressKind::kShort, 0.1));
  EXPECT_TRUE(IsEvent(events[1], Button::kStop, PressKind::kShort, 0.4));
  EXPECT_TRUE(IsEvent(events[2], Button::kStop, PressKind::kLong, 2.5));
}

TEST(ButtonDebouncer, AHoldInProgressAtResetIsNoPress) {
  ButtonDebouncer debouncer(Button::kStart);
  debouncer.Edge(0.0, true);
  debouncer.Edge(0.1, false);   // A press waiting for its event...
  debouncer.Reset(0.12, true);  // ...is dropped, and so is the hold the reset starts with.
  EXPECT_TRUE(debouncer.pressed());
  EXPECT_TRUE(PollTicks(debouncer, 0.12, 5.0).empty());
  debouncer.Edge(5.0, false);
  debouncer.Edge(6.0, true);
  debouncer.Edge(6.2, false);
  const auto events = PollTicks(debouncer, 5.0, 7.0);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_TRUE(IsEvent(events[0], Button::kStart, PressKind::kShort, 6.2));
}

TEST(ButtonDebouncer, TreatsTimeGoingBackwardsAsNowAndIgnoresNonFiniteTimes) {
  ButtonDebouncer debouncer(Button::kStart);
  debouncer.Edge(std::numeric_limits<double>::quiet_NaN(), true);
  debouncer.Edge(std::numeric_limits<double>::infinity(), true);
  EXPECT_TRUE(PollEvents(debouncer, std::numeric_limits<double>::quiet_NaN()).empty());
  EXPECT_TRUE(PollEvents(debouncer, 10.0).empty());
  EXPECT_FALSE(debouncer.pressed());
  debouncer.Edge(9.0, true);  // Before the clock: counts as 10.0.
  EXPECT_TRUE(PollEvents(debouncer, 10.02).empty());
  EXPECT_FALSE(debouncer.pressed());
  EXPECT_TRUE(PollEvents(debouncer, 10.03).empty());
  EXPECT_TRUE(debouncer.pressed());
  debouncer.Edge(10.5, false);
  EXPECT_TRUE(PollEvents(debouncer, 1.0).empty());  // Backwards: still 10.5.
  const auto events = PollEvents(debouncer, 10.53);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_TRUE(IsEvent(events[0], Button::kStart, PressKind::kShort, 10.5));
}

TEST(ButtonDebouncer, WithNoDebounceTimeEveryEdgeCounts) {
  ButtonDebouncer debouncer(Button::kStart, {.debounce_s = 0.0, .long_press_s = 1.0});
  FeedEdges(debouncer, {0.0, 0.001, 0.002, 0.003}, true);
  const auto events = PollEvents(debouncer, 0.003);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_TRUE(IsEvent(events[0], Button::kStart, PressKind::kShort, 0.001));
  EXPECT_TRUE(IsEvent(events[1], Button::kStart, PressKind::kShort, 0.003));
}

TEST(ButtonDebouncer, PollingWithNoVectorDiscardsTheEvents) {
  ButtonDebouncer debouncer(Button::kStop);
  debouncer.Edge(0.0, true);
  debouncer.Edge(0.2, false);
  debouncer.Poll(1.0, nullptr);
  EXPECT_TRUE(PollEvents(debouncer, 2.0).empty());
  EXPECT_EQ(debouncer.button(), Button::kStop);
}

}  // namespace
}  // namespace vt::hal
