// Button fault injection against the real service (issue #9): storms of raw contact edges
// (thousands a second) through the scripted backend's debouncer, and buttons held for minutes.
// Each real press must give one action, noise none, and the loop must keep its rate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "daemon/core/service.h"
#include "daemon/store/session_store.h"
#include "hal/scripted_buttons.h"
#include "service_fixture.h"
#include "test_support.h"

namespace vt::daemon {
namespace {

// Builds a button script of raw edges (hal/scripted_buttons.h), in time order.
class EdgeScript {
 public:
  // The contact of `button` closes at `t` bouncing `bounces` times `interval_s` apart, stays
  // closed `hold_s` (opening for 1 ms every `glitch_every_s` when > 0), then opens bouncing
  // the same way.
  void Press(double t, const char* button, double hold_s, int bounces = 20,
             double interval_s = 0.0002, double glitch_every_s = 0) {
    double x = t;
    for (int i = 0; i < bounces; ++i, x += 2 * interval_s) {
      Edge(x, button, true);
      Edge(x + interval_s, button, false);
    }
    Edge(x, button, true);
    const double release = x + hold_s;
    if (glitch_every_s > 0) {
      for (double g = x + glitch_every_s; g + 0.002 < release; g += glitch_every_s) {
        Edge(g, button, false);
        Edge(g + 0.001, button, true);
      }
    }
    x = release;
    for (int i = 0; i < bounces; ++i, x += 2 * interval_s) {
      Edge(x, button, false);
      Edge(x + interval_s, button, true);
    }
    Edge(x, button, false);
  }
  // Noise on `button`'s line: an edge every `interval_s` (well under the 30 ms debounce time)
  // for `seconds`, starting and ending released.
  void Storm(double t, const char* button, double seconds, double interval_s = 0.0002) {
    const int pairs = static_cast<int>(seconds / interval_s / 2);
    for (int i = 0; i < pairs; ++i) {
      Edge(t + 2 * i * interval_s, button, true);
      Edge(t + (2 * i + 1) * interval_s, button, false);
    }
  }
  void Tap(double t, const char* button) { lines_.push_back({t, Line(t, button, "tap")}); }

  int edges() const { return edges_; }
  std::string Text() {
    std::stable_sort(lines_.begin(), lines_.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::string text;
    for (const auto& line : lines_) text += line.second;
    return text;
  }

 private:
  void Edge(double t, const char* button, bool down) {
    lines_.push_back({t, Line(t, button, down ? "down" : "up")});
    ++edges_;
  }
  static std::string Line(double t, const char* button, const char* action) {
    char line[64];
    std::snprintf(line, sizeof line, "%.6f %s %s\n", t, button, action);
    return line;
  }
  std::vector<std::pair<double, std::string>> lines_;
  int edges_ = 0;
};

struct ButtonRun {
  std::vector<std::string> buttons;  // "stop short", ... as the store logged them
  std::vector<std::string> states;
  SessionStatus status = SessionStatus::kInterrupted;
};

// Options for a session of the shipped exercise (long enough to outlast the script) driven by
// `script` on `clock`.
ServiceOptions ButtonService(const std::string& name, const std::string& script,
                             int64_t max_ticks, ClockKind clock = ClockKind::kVirtual) {
  const auto dir = test::TempDir("button_fault_" + name);
  test::WriteText(dir / "buttons.txt", script);
  ServiceOptions options = test_fixture::VirtualService(
      dir,
      "[session]\ncountdown_s = 1\nauto_start = true\n"
      "[buttons]\nkind = \"scripted\"\nscript = \"" + (dir / "buttons.txt").string() + "\"\n" +
          test_fixture::ShippedProgram("hold_s = 1\nwait_s = 1\nrepetitions = 100\n"),
      max_ticks);
  options.clock = clock;
  return options;
}

ButtonRun Stored(const ServiceOptions& options) {
  ButtonRun run;
  auto store = SessionStore::Open(options.db_path);
  EXPECT_TRUE(store.ok());
  if (!store.ok()) return run;
  auto sessions = store->Sessions();
  EXPECT_TRUE(sessions.ok() && sessions->size() == 1u);
  if (!sessions.ok() || sessions->size() != 1u) return run;
  if (sessions->front().end) run.status = sessions->front().end->status;
  if (auto events = store->Events(sessions->front().id); events.ok()) {
    for (const auto& e : *events) {
      if (e.record.kind == "button") run.buttons.push_back(e.record.detail);
      if (e.record.kind == "state") run.states.push_back(e.record.detail);
    }
  }
  return run;
}

int Count(const std::vector<std::string>& lines, const std::string& text) {
  return static_cast<int>(std::count_if(lines.begin(), lines.end(), [&](const std::string& s) {
    return s.find(text) != std::string::npos;
  }));
}

TEST(ButtonFaults, AStormOfEdgesGivesNoPressAndEachBouncingPressOneAction) {
  EdgeScript script;
  // Noise while exercising: a STOP from it would pause the session.
  script.Storm(2.0, "stop", 1.0);
  script.Storm(3.5, "start", 1.0);
  // Three pauses and resumes, each press bouncing 20 times at 5 kHz, the STOPs glitching
  // (1 ms open) every 50 ms of their hold; between them, noise on both lines while paused.
  for (double t : {10.0, 20.0, 30.0}) {
    script.Press(t, "stop", 0.2, 20, 0.0002, 0.05);
    script.Storm(t + 1, "stop", 1.0);
    script.Storm(t + 2, "start", 1.0);
    script.Press(t + 4, "start", 0.2);
  }
  const std::string text = script.Text();
  ASSERT_GT(script.edges(), 30000);  // 5,000 edges a second in each storm
  const ServiceOptions options = ButtonService("storm", text, 30 * 45);
  Service service(options, nullptr);
  ASSERT_EQ(service.Run(), 0);
  // The loop kept its rate: every tick run, no period skipped, the clock where 45 s puts it.
  EXPECT_EQ(service.ticks(), options.max_ticks);
  EXPECT_EQ(service.schedule().skipped_periods, 0);
  EXPECT_EQ(service.schedule().overruns, 0);
  EXPECT_NEAR(service.schedule().next_deadline_s, static_cast<double>(options.max_ticks) / 30.0, 1e-6);

  const ButtonRun run = Stored(options);
  EXPECT_EQ(run.buttons, (std::vector<std::string>{"stop short", "start short", "stop short",
                                                   "start short", "stop short", "start short"}));
  EXPECT_EQ(Count(run.states, "-> paused: stop pressed"), 3);
  EXPECT_EQ(Count(run.states, "paused -> countdown: resume"), 3);
}

TEST(ButtonFaults, AStartHeldForMinutesGivesOneLongPressOnly) {
  EdgeScript script;
  script.Tap(5.0, "stop");
  // START held three minutes, glitching open for 1 ms every 10 s.
  script.Press(8.0, "start", 180.0, 10, 0.0002, 10.0);
  // STOP held a minute: one long press, which ends the session.
  script.Press(195.0, "stop", 60.0, 10);
  const ServiceOptions options = ButtonService("held", script.Text(), 30 * 260);
  Service service(options, nullptr);
  ASSERT_EQ(service.Run(), 0);
  EXPECT_EQ(service.ticks(), options.max_ticks);
  EXPECT_EQ(service.schedule().skipped_periods, 0);

  const ButtonRun run = Stored(options);
  EXPECT_EQ(run.buttons, (std::vector<std::string>{"stop short", "start long", "stop long"}));
  EXPECT_EQ(Count(run.states, "paused -> countdown: resume"), 1);
  EXPECT_EQ(run.status, SessionStatus::kStopped);
  EXPECT_EQ(service.session().sessions_ended(), 1);
}

TEST(ButtonFaults, AStopDuringTheRestBetweenExercisesDoesNotSkipTheNextExercise) {
  // Found by the soak: resumed from a pause in the rest, the session went on with the finished
  // exercise, counted it done again and ended "completed" without the next one.
  const auto dir = test::TempDir("button_fault_rest");
  test::WriteText(dir / "buttons.txt", "20.0 stop tap\n22.0 start tap\n");
  const std::string library = vt::test::ConfigDir() + "/exercises";
  const ServiceOptions options = test_fixture::VirtualService(
      dir,
      "[session]\ncountdown_s = 1\nrest_s = 40\nauto_start = true\n"
      "[buttons]\nkind = \"scripted\"\nscript = \"" + (dir / "buttons.txt").string() + "\"\n"
      "[program]\nname = \"two\"\nlibrary = \"" + library + "\"\n"
      "[[program.exercise]]\nexercise = \"shoulder-abduction-right\"\nhold_s = 1\nrepetitions = 1\n"
      "[[program.exercise]]\nexercise = \"shoulder-scaption-right\"\nhold_s = 1\nrepetitions = 1\n",
      30 * 60);
  Service service(options, nullptr);
  ASSERT_EQ(service.Run(), 0);
  const ButtonRun run = Stored(options);
  EXPECT_EQ(Count(run.states, "rest -> paused: stop pressed"), 1);  // the STOP fell in the rest
  EXPECT_EQ(run.status, SessionStatus::kCompleted);
  auto store = SessionStore::Open(options.db_path);
  ASSERT_TRUE(store.ok());
  auto sessions = store->Sessions();
  ASSERT_TRUE(sessions.ok() && sessions->size() == 1u);
  auto exercises = store->Exercises(sessions->front().id);
  ASSERT_TRUE(exercises.ok());
  ASSERT_EQ(exercises->size(), 2u);
  for (const auto& e : *exercises) {
    auto reps = store->Repetitions(e.id);
    ASSERT_TRUE(reps.ok());
    EXPECT_EQ(reps->size(), 1u) << e.record.name;
  }
}

TEST(ButtonFaults, TheScriptedBackendGivesOneEventForMinutesOfHoldAndNoneForNoise) {
  EdgeScript script;
  script.Storm(1.0, "stop", 20.0);  // 100,000 edges
  script.Press(2.0, "start", 240.0, 10, 0.0002, 0.5);
  auto parsed = hal::ParseButtonScript(script.Text(), "storm");
  ASSERT_TRUE(parsed.ok()) << parsed.error().Message();
  hal::ScriptedButtons buttons(std::move(parsed).value());
  std::vector<hal::ButtonEvent> events;
  for (int tick = 0; tick <= 30 * 250; ++tick) buttons.Poll(tick / 30.0, &events);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].button, hal::Button::kStart);
  EXPECT_EQ(events[0].kind, hal::PressKind::kLong);
  // Settled at its last bounce (10 bounces of 0.4 ms), long 1.5 s later.
  EXPECT_NEAR(events[0].time_s, 2.0 + 10 * 0.0004 + 1.5, 1e-6);
  EXPECT_TRUE(buttons.finished());
}

TEST(ButtonFaults, OnTheRealClockAStormCostsNoActionAndTheSkippedPeriodsAreCounted) {
  EdgeScript script;
  script.Storm(0.2, "stop", 1.0);
  script.Storm(0.2, "start", 1.0);
  script.Press(1.4, "stop", 0.1);
  const ServiceOptions options =
      ButtonService("real_clock", script.Text(), 30 * 2, ClockKind::kMonotonic);
  Service service(options, nullptr);
  ASSERT_EQ(service.Run(), 0);
  EXPECT_EQ(service.ticks(), options.max_ticks);
  const ButtonRun run = Stored(options);
  EXPECT_EQ(run.buttons, (std::vector<std::string>{"stop short"}));
  // Measured, not judged: this machine's figures go to RELIABILITY.md.
  const TimingSummary tick = service.timings().Summary(Stage::kTick);
  RecordProperty("skipped_periods", std::to_string(service.schedule().skipped_periods));
  RecordProperty("tick_p99_us", std::to_string(tick.p99_s * 1e6));
  std::printf("real clock, 2 s, 10,000 edges a second: %lld ticks, %lld period(s) skipped, "
              "tick p50 %.0f us p99 %.0f us max %.0f us\n",
              static_cast<long long>(service.ticks()),
              static_cast<long long>(service.schedule().skipped_periods), tick.p50_s * 1e6,
              tick.p99_s * 1e6, tick.max_s * 1e6);
}

}  // namespace
}  // namespace vt::daemon
