#include "hal/scripted_buttons.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "test_support.h"

namespace vt::hal {
namespace {

constexpr double kTimeTolerance = 1e-9;
constexpr double kTickS = 1.0 / 30.0;
using Script = std::vector<ButtonScriptEntry>;

std::string WriteTempFile(const std::string& test_name, const std::string& text) {
  const auto path = (test::TempDir(test_name) / "buttons.txt").string();
  std::ofstream(path) << text;
  return path;
}

std::vector<ButtonEvent> PollEvents(Buttons& buttons, double now_s) {
  std::vector<ButtonEvent> events;
  EXPECT_EQ(buttons.Poll(now_s, &events), ButtonsStatus::kOk);
  return events;
}

// Polls at the loop rate from `from_s` up to and including `to_s`, gathering every event.
std::vector<ButtonEvent> PollTicks(Buttons& buttons, double from_s, double to_s) {
  std::vector<ButtonEvent> events;
  for (int tick = 0; from_s + tick * kTickS <= to_s; ++tick) {
    EXPECT_EQ(buttons.Poll(from_s + tick * kTickS, &events), ButtonsStatus::kOk);
  }
  EXPECT_EQ(buttons.Poll(to_s, &events), ButtonsStatus::kOk);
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

// The error ParseButtonScript gives for `text`, as "file:line: reason".
std::string ParseError(const std::string& text) {
  const auto script = ParseButtonScript(text, "script.txt");
  if (script.ok()) return "(parsed)";
  return script.error().Message();
}

TEST(ButtonScript, ParsesEntriesSkippingCommentsAndBlankLines) {
  const auto script = ParseButtonScript(
      "# A comment line.\n"
      "\n"
      "0.5 start tap\n"
      "   \t\n"
      "1\tstop   long   # A trailing comment.\r\n"
      "2.25 start down\n"
      "2.25 start up",  // No final newline.
      "script.txt");
  ASSERT_TRUE(script.ok()) << script.error().Message();
  ASSERT_EQ(script->size(), 4u);
  const auto& entries = *script;
  EXPECT_EQ(entries[0].time_s, 0.5);
  EXPECT_EQ(entries[0].button, Button::kStart);
  EXPECT_EQ(entries[0].action, ScriptAction::kTap);
  EXPECT_EQ(entries[0].line, 3);
  EXPECT_EQ(entries[1].time_s, 1.0);
  EXPECT_EQ(entries[1].button, Button::kStop);
  EXPECT_EQ(entries[1].action, ScriptAction::kLong);
  EXPECT_EQ(entries[1].line, 5);
  EXPECT_EQ(entries[2].action, ScriptAction::kDown);
  EXPECT_EQ(entries[3].action, ScriptAction::kUp);
  EXPECT_EQ(entries[3].line, 7);
}

TEST(ButtonScript, AnEmptyOrCommentOnlyScriptHasNoEntries) {
  for (const char* text : {"", "\n\n", "# nothing\n  # at all\n"}) {
    const auto script = ParseButtonScript(text, "script.txt");
    ASSERT_TRUE(script.ok()) << script.error().Message();
    EXPECT_TRUE(script->empty());
  }
}

TEST(ButtonScript, ReportsABadTimeWithFileAndLine) {
  for (const char* time : {"abc", "-1", "1.0x", "nan", "inf", "+1", "1e400", "0x10"}) {
    EXPECT_EQ(ParseError("0 start tap\n" + std::string(time) + " stop tap\n"),
              "script.txt:2: bad time '" + std::string(time) + "' (seconds, a number >= 0)")
        << time;
  }
}

TEST(ButtonScript, ReportsAnUnknownButton) {
  EXPECT_EQ(ParseError("\n1.0 pause tap\n"),
            "script.txt:2: unknown button 'pause' (start or stop)");
  EXPECT_EQ(ParseError("1.0 START tap\n"), "script.txt:1: unknown button 'START' (start or stop)");
}

TEST(ButtonScript, ReportsAnUnknownAction) {
  EXPECT_EQ(ParseError("1.0 start press\n"),
            "script.txt:1: unknown action 'press' (tap, long, down or up)");
}

TEST(ButtonScript, ReportsMissingAndExtraFields) {
  EXPECT_EQ(ParseError("0 start tap\n1.0 start\n"),
            "script.txt:2: expected '<time_s> <start|stop> <tap|long|down|up>', got 2 field(s)");
  EXPECT_EQ(ParseError("1.0\n"),
            "script.txt:1: expected '<time_s> <start|stop> <tap|long|down|up>', got 1 field(s)");
  EXPECT_EQ(ParseError("1.0 start tap now\n"),
            "script.txt:1: unexpected field 'now' after the action");
}

TEST(ButtonScript, ReportsATimeBeforeThePreviousLines) {
  EXPECT_EQ(ParseError("1.0 start tap\n1.0 stop tap\n# fine so far\n0.5 stop tap\n"),
            "script.txt:4: time 0.5 is before the previous entry's 1 (times must not decrease)");
}

TEST(ButtonScript, ReportsDownAndUpOutOfTurn) {
  EXPECT_EQ(ParseError("1.0 start up\n"), "script.txt:1: start is not down");
  EXPECT_EQ(ParseError("1.0 stop down\n1.1 start down\n1.2 stop down\n"),
            "script.txt:3: stop is already down");
}

TEST(ButtonScript, ReadingAMissingFileNamesIt) {
  const std::string path = test::TempDir("buttons_missing").string() + "/no_such_script.txt";
  const auto script = ReadButtonScriptFile(path);
  ASSERT_FALSE(script.ok());
  EXPECT_EQ(script.error().file, path);
  EXPECT_EQ(script.error().line, 0);
  EXPECT_NE(script.error().reason.find("cannot open"), std::string::npos);
}

TEST(ScriptedButtons, OpenReturnsTheFileLineAndReasonOfABadScript) {
  const std::string path = WriteTempFile("buttons_bad", "0.5 start tap\n0.7 stop wiggle\n");
  const auto buttons = ScriptedButtons::Open(path);
  ASSERT_FALSE(buttons.ok());
  EXPECT_EQ(buttons.error().Message(),
            path + ":2: unknown action 'wiggle' (tap, long, down or up)");
}

TEST(ScriptedButtons, OpenRejectsInvalidDebounceOptionsNamingTheFile) {
  const std::string path = WriteTempFile("buttons_options", "0.5 start tap\n");
  const auto buttons = ScriptedButtons::Open(path, {.debounce_s = -1.0});
  ASSERT_FALSE(buttons.ok());
  EXPECT_EQ(buttons.error().file, path);
  EXPECT_FALSE(buttons.error().reason.empty());
}

TEST(ScriptedButtons, RejectsAScriptBuiltInCodeThatBreaksTheRules) {
  EXPECT_THROW(ScriptedButtons(Script{{.time_s = 1.0}, {.time_s = 0.5}}), std::invalid_argument);
  EXPECT_THROW(ScriptedButtons(Script{{.time_s = -1.0}}), std::invalid_argument);
  EXPECT_THROW(ScriptedButtons(Script{{.time_s = std::numeric_limits<double>::quiet_NaN()}}),
               std::invalid_argument);
  EXPECT_THROW(ScriptedButtons(Script{{.time_s = 1.0, .action = ScriptAction::kUp}}),
               std::invalid_argument);
  EXPECT_THROW(ScriptedButtons({}, {.long_press_s = 0.0}), std::invalid_argument);
}

TEST(ScriptedButtons, TheShippedStartOnceScriptTapsStartOneSecondIn) {
  const std::string path = vt::test::ConfigDir() + "/buttons/start-once.txt";
  auto opened = ScriptedButtons::Open(path);
  ASSERT_TRUE(opened.ok()) << opened.error().Message();
  ScriptedButtons& buttons = **opened;
  EXPECT_EQ(buttons.Describe(), "scripted buttons from " + path + " (1 entries)");
  EXPECT_FALSE(buttons.finished());
  // The first Poll, at 500 s on the caller's clock, is the script's time 0.
  const auto events = PollTicks(buttons, 500.0, 503.0);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_TRUE(IsEvent(events[0], Button::kStart, PressKind::kShort, 501.0));
  EXPECT_TRUE(buttons.finished());
}

TEST(ScriptedButtons, ReportsEachEntryOnceWhenItFallsDue) {
  ScriptedButtons buttons(
      {{.time_s = 1.0, .button = Button::kStart, .action = ScriptAction::kTap},
       {.time_s = 2.0, .button = Button::kStop, .action = ScriptAction::kLong}});
  EXPECT_TRUE(PollEvents(buttons, 10.0).empty());
  EXPECT_TRUE(PollEvents(buttons, 10.999).empty());
  auto events = PollEvents(buttons, 11.0);  // Exactly on time.
  ASSERT_EQ(events.size(), 1u);
  EXPECT_TRUE(IsEvent(events[0], Button::kStart, PressKind::kShort, 11.0));
  EXPECT_TRUE(PollEvents(buttons, 11.0).empty());
  EXPECT_TRUE(PollEvents(buttons, 11.5).empty());
  EXPECT_FALSE(buttons.finished());
  events = PollEvents(buttons, 12.3);  // Late: dated as scripted, not when polled.
  ASSERT_EQ(events.size(), 1u);
  EXPECT_TRUE(IsEvent(events[0], Button::kStop, PressKind::kLong, 12.0));
  EXPECT_TRUE(buttons.finished());
  EXPECT_TRUE(PollEvents(buttons, 100.0).empty());
}

TEST(ScriptedButtons, ABouncyScriptedPressGivesExactlyOnePress) {
  auto opened = ScriptedButtons::Open(test::TestData("buttons/bouncy-start.txt"));
  ASSERT_TRUE(opened.ok()) << opened.error().Message();
  const auto events = PollTicks(**opened, 0.0, 3.0);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_TRUE(IsEvent(events[0], Button::kStart, PressKind::kShort, 1.306));
  EXPECT_TRUE((*opened)->finished());
}

TEST(ScriptedButtons, AScriptedHoldBecomesALongPress) {
  auto script = ParseButtonScript("0.2 stop down\n3.0 stop up\n", "hold.txt");
  ASSERT_TRUE(script.ok()) << script.error().Message();
  ScriptedButtons buttons(std::move(script).value(), {.debounce_s = 0.03, .long_press_s = 2.0});
  auto events = PollTicks(buttons, 0.0, 2.19);
  EXPECT_TRUE(events.empty());
  events = PollTicks(buttons, 2.2, 4.0);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_TRUE(IsEvent(events[0], Button::kStop, PressKind::kLong, 2.2));
}

TEST(ScriptedButtons, StartAndStopAreDebouncedIndependently) {
  // START is held while STOP bounces and is tapped; neither disturbs the other.
  auto script = ParseButtonScript(
      "1.000 start down\n"
      "1.100 stop down\n"
      "1.105 stop up\n"
      "1.110 stop down\n"
      "1.300 stop up\n"
      "1.350 stop tap\n"
      "1.400 start up\n",
      "both.txt");
  ASSERT_TRUE(script.ok()) << script.error().Message();
  ScriptedButtons buttons(std::move(script).value());
  const auto events = PollTicks(buttons, 0.0, 2.0);
  ASSERT_EQ(events.size(), 3u);
  EXPECT_TRUE(IsEvent(events[0], Button::kStop, PressKind::kShort, 1.3));
  EXPECT_TRUE(IsEvent(events[1], Button::kStop, PressKind::kShort, 1.35));
  EXPECT_TRUE(IsEvent(events[2], Button::kStart, PressKind::kShort, 1.4));
}

TEST(ScriptedButtons, OnePollLongAfterDeliversEverythingInTimeOrder) {
  auto script = ParseButtonScript(
      "0.5 stop down\n"
      "0.6 stop up\n"
      "0.55 start tap\n",  // Out of order: a parse error, so build it in order below.
      "order.txt");
  ASSERT_FALSE(script.ok());
  ScriptedButtons buttons({{.time_s = 0.5, .button = Button::kStop, .action = ScriptAction::kDown},
                           {.time_s = 0.55, .button = Button::kStart},
                           {.time_s = 0.6, .button = Button::kStop, .action = ScriptAction::kUp},
                           {.time_s = 0.6, .button = Button::kStart, .action = ScriptAction::kLong},
                           {.time_s = 0.7, .button = Button::kStart, .action = ScriptAction::kDown},
                           {.time_s = 0.8, .button = Button::kStart, .action = ScriptAction::kUp}});
  std::vector<ButtonEvent> events;
  EXPECT_EQ(buttons.Poll(0.0, &events), ButtonsStatus::kOk);
  EXPECT_TRUE(events.empty());
  events.push_back({Button::kStop, PressKind::kLong, -5.0});  // The caller's: kept, not sorted.
  EXPECT_EQ(buttons.Poll(60.0, &events), ButtonsStatus::kOk);
  ASSERT_EQ(events.size(), 5u);
  EXPECT_TRUE(IsEvent(events[0], Button::kStop, PressKind::kLong, -5.0));
  EXPECT_TRUE(IsEvent(events[1], Button::kStart, PressKind::kShort, 0.55));
  // Equal times keep the order they were recognised in: scripted presses first.
  EXPECT_TRUE(IsEvent(events[2], Button::kStart, PressKind::kLong, 0.6));
  EXPECT_TRUE(IsEvent(events[3], Button::kStop, PressKind::kShort, 0.6));
  EXPECT_TRUE(IsEvent(events[4], Button::kStart, PressKind::kShort, 0.8));
  EXPECT_TRUE(buttons.finished());
}

TEST(ScriptedButtons, IgnoresABackwardsClockANonFiniteOneAndANullVector) {
  ScriptedButtons buttons(Script{{.time_s = 1.0, .button = Button::kStart}});
  EXPECT_TRUE(PollEvents(buttons, 10.0).empty());
  EXPECT_EQ(buttons.Poll(11.0, nullptr), ButtonsStatus::kOk);  // Plays nothing.
  EXPECT_TRUE(PollEvents(buttons, std::numeric_limits<double>::quiet_NaN()).empty());
  EXPECT_TRUE(PollEvents(buttons, std::numeric_limits<double>::infinity()).empty());
  EXPECT_TRUE(PollEvents(buttons, 5.0).empty());
  const auto events = PollEvents(buttons, 11.0);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_TRUE(IsEvent(events[0], Button::kStart, PressKind::kShort, 11.0));
}

TEST(ScriptedButtons, AScriptEndingWithAButtonHeldIsNeverFinished) {
  ScriptedButtons buttons(
      Script{{.time_s = 0.0, .button = Button::kStop, .action = ScriptAction::kDown}});
  const auto events = PollTicks(buttons, 0.0, 5.0);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_TRUE(IsEvent(events[0], Button::kStop, PressKind::kLong, 1.5));
  EXPECT_FALSE(buttons.finished());
  EXPECT_EQ(buttons.LastError(), "");
}

}  // namespace
}  // namespace vt::hal
