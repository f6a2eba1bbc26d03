// Fault injection between the real service and its body source (issue #9): NaN and infinite
// positions, a joint jumping metres between frames, timestamps going backwards or stalling,
// frames in bursts, the source vanishing and returning. The service runs on the virtual clock
// with a replayed real recording behind a FaultyBodySource; what it stored, its counts and its
// STATUS lines are checked.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "daemon/core/frame_plausibility.h"
#include "daemon/core/service.h"
#include "daemon/store/session_store.h"
#include "faulty_body_source.h"
#include "service_fixture.h"
#include "test_support.h"

namespace vt::daemon {
namespace {

using test_fixture::BodyFault;
using test_fixture::FaultWindow;
using test_fixture::FaultyBodySource;

constexpr int kRepetitions = 6;

// `fault` on one frame in `every` of `joint` (or of the frame's time) from `from_s` to `to_s`.
FaultWindow Corrupt(BodyFault fault, double from_s, double to_s, int every = 1,
                    const std::string& joint = "WristRight", double magnitude = 3.0) {
  FaultWindow window;
  window.fault = fault;
  window.from_s = from_s;
  window.to_s = to_s;
  window.every = every;
  window.joint = joint;
  window.magnitude = magnitude;
  return window;
}

// Frames `burst` at once from `from_s` to `to_s`.
FaultWindow Bursts(double from_s, double to_s, int burst) {
  FaultWindow window = Corrupt(BodyFault::kBurst, from_s, to_s);
  window.burst = burst;
  return window;
}

// What one faulted run left: the stored session, the service's counts, the wrapper's.
struct FaultRun {
  bool completed = false;
  std::vector<RepetitionRecord> repetitions;
  std::vector<std::string> states;  // "exercise -> no-person: ..." in order
  std::vector<std::string> faults;
  std::vector<std::string> status_lines;  // every distinct STATUS text, in order
  std::array<int64_t, kFrameFaultCount> discarded{};
  std::array<int64_t, test_fixture::kBodyFaultCount> corrupted{};
  int64_t withheld = 0;

  bool StatusSays(const std::string& text) const {
    for (const std::string& line : status_lines) {
      if (line.find(text) != std::string::npos) return true;
    }
    return false;
  }
  bool StateSays(const std::string& text) const {
    for (const std::string& s : states) {
      if (s.find(text) != std::string::npos) return true;
    }
    return false;
  }
  int64_t discards(FrameFault fault) const { return discarded[static_cast<int>(fault)]; }
  int64_t corruptions(BodyFault fault) const { return corrupted[static_cast<int>(fault)]; }
};

// Runs six repetitions of the shipped abduction against the looping replay of its
// demonstration (a real person), with `schedule` between the two.
FaultRun RunWithFaults(const std::string& name, std::vector<FaultWindow> schedule, double seconds = 120) {
  const auto dir = test::TempDir("body_fault_" + name);
  const ServiceOptions options = test_fixture::VirtualService(
      dir,
      "[session]\ncountdown_s = 1\nauto_start = true\n"
      "[body_source]\nkind = \"replay\"\nloop = true\nfile = \"" +
          vt::test::ConfigDir() + "/exercises/shoulder-abduction-right/demonstration.csv\"\n" +
          test_fixture::ShippedProgram("hold_s = 1\nwait_s = 1\nrepetitions = " +
                                       std::to_string(kRepetitions) + "\n"),
      static_cast<int64_t>(seconds * 30));
  FaultRun run;
  Service service(options, nullptr);
  auto faulty = std::make_unique<FaultyBodySource>(service.TakeBodySource(), std::move(schedule));
  const FaultyBodySource* source = faulty.get();
  service.ReplaceBodySource(std::move(faulty));
  while (service.Step()) {
    if (!service.status_text().empty() &&
        (run.status_lines.empty() || run.status_lines.back() != service.status_text())) {
      run.status_lines.push_back(service.status_text());
    }
  }
  for (int i = 0; i < kFrameFaultCount; ++i) {
    run.discarded[i] = service.frame_checks().discarded(static_cast<FrameFault>(i));
  }
  for (int i = 0; i < test_fixture::kBodyFaultCount; ++i) {
    run.corrupted[i] = source->corrupted(static_cast<BodyFault>(i));
  }
  run.withheld = source->withheld();
  EXPECT_EQ(service.Run(), 0);  // the loop is over: the shutdown only

  auto store = SessionStore::Open(options.db_path);
  EXPECT_TRUE(store.ok());
  if (!store.ok()) return run;
  auto sessions = store->Sessions();
  EXPECT_TRUE(sessions.ok() && sessions->size() == 1u);
  if (!sessions.ok() || sessions->size() != 1u) return run;
  const StoredSession& session = sessions->front();
  run.completed = session.end && session.end->status == SessionStatus::kCompleted;
  if (auto exercises = store->Exercises(session.id); exercises.ok() && !exercises->empty()) {
    if (auto reps = store->Repetitions(exercises->front().id); reps.ok()) {
      for (const auto& r : *reps) run.repetitions.push_back(r.record);
    }
  }
  if (auto events = store->Events(session.id); events.ok()) {
    for (const auto& e : *events) {
      if (e.record.kind == "state") run.states.push_back(e.record.detail);
      if (e.record.kind == "fault") run.faults.push_back(e.record.detail);
    }
  }
  return run;
}

// The same run with nothing broken: what the faulted runs are compared with.
const FaultRun& Clean() {
  static const FaultRun clean = RunWithFaults("clean", {});
  return clean;
}

// Every stored repetition is numbered in order and has finite metrics in their ranges; with
// `tolerance_m` >= 0, its distances are within that of the clean run's. Discarding one frame in
// four or five moves them by up to 0.06 m here (the metrics see fewer samples); feeding a 3 m
// jump one frame in five to them would move the mean distance by 0.6 m and the largest by 3 m.
void ExpectSaneRepetitions(const FaultRun& run, double tolerance_m) {
  ASSERT_EQ(run.repetitions.size(), static_cast<size_t>(kRepetitions));
  const FaultRun& clean = Clean();
  ASSERT_EQ(clean.repetitions.size(), static_cast<size_t>(kRepetitions));
  for (int i = 0; i < kRepetitions; ++i) {
    const RepetitionMetrics& m = run.repetitions[i].metrics;
    SCOPED_TRACE("repetition " + std::to_string(i));
    EXPECT_EQ(run.repetitions[i].index, i);
    for (double v : {m.trajectory_m, m.apex_m, m.hold_m, m.score, m.hold_completion}) {
      EXPECT_TRUE(std::isfinite(v));
    }
    EXPECT_GE(m.score, 0.0);
    EXPECT_LE(m.score, 100.0);
    // A person's wrist is within an arm span of where the therapist's is (the replayed person
    // does not follow the therapist: in the clean run the distances reach 0.9 m).
    EXPECT_LT(m.trajectory_m, 1.5);
    EXPECT_LT(m.apex_m, 1.5);
    EXPECT_LT(m.hold_m, 1.5);
    if (tolerance_m >= 0) {
      const RepetitionMetrics& c = clean.repetitions[i].metrics;
      EXPECT_NEAR(m.trajectory_m, c.trajectory_m, tolerance_m);
      EXPECT_NEAR(m.apex_m, c.apex_m, tolerance_m);
      EXPECT_NEAR(m.hold_m, c.hold_m, tolerance_m);
    }
  }
}

TEST(BodySourceFaults, TheCleanRunCompletesWithNothingDiscarded) {
  const FaultRun& clean = Clean();
  EXPECT_TRUE(clean.completed);
  EXPECT_EQ(clean.repetitions.size(), static_cast<size_t>(kRepetitions));
  int64_t discarded = 0;
  for (int64_t n : clean.discarded) discarded += n;
  EXPECT_EQ(discarded, 0);
  EXPECT_FALSE(clean.StateSays("no-person"));
  EXPECT_FALSE(clean.StatusSays("discarded"));
}

TEST(BodySourceFaults, NonFiniteJointsAreDiscardedAndTheSessionGoesOn) {
  const FaultRun run = RunWithFaults("non_finite", {Corrupt(BodyFault::kNaN, 3, 40, 4, "WristRight"),
                                          Corrupt(BodyFault::kInfinity, 40, 90, 6, "ElbowRight")});
  EXPECT_GT(run.corruptions(BodyFault::kNaN), 200);
  EXPECT_GT(run.corruptions(BodyFault::kInfinity), 100);
  // Every corrupted frame, and no other, was discarded.
  EXPECT_EQ(run.discards(FrameFault::kNonFinite),
            run.corruptions(BodyFault::kNaN) + run.corruptions(BodyFault::kInfinity));
  EXPECT_EQ(run.discards(FrameFault::kJump), 0);
  EXPECT_TRUE(run.completed);
  EXPECT_FALSE(run.StateSays("no-person"));  // three good frames in four: nobody left
  EXPECT_TRUE(run.StatusSays("body frames discarded")) << run.status_lines.back();
  EXPECT_TRUE(run.StatusSays("non-finite"));
  ExpectSaneRepetitions(run, 0.1);
}

TEST(BodySourceFaults, AJointJumpingThreeMetresIsDiscarded) {
  // Single-frame spikes all session, and a stretch where every other frame jumps.
  const FaultRun run = RunWithFaults("jump", {Corrupt(BodyFault::kJump, 0.5, 30, 5, "WristRight", 3.0),
                                    Corrupt(BodyFault::kJump, 30, 34, 2, "ElbowRight", -3.0),
                                    Corrupt(BodyFault::kJump, 34, 120, 5, "WristRight", 3.0)});
  EXPECT_GT(run.corruptions(BodyFault::kJump), 600);
  EXPECT_EQ(run.discards(FrameFault::kJump), run.corruptions(BodyFault::kJump));
  EXPECT_TRUE(run.completed);
  EXPECT_FALSE(run.StateSays("no-person"));
  EXPECT_TRUE(run.StatusSays("jump"));
  // Fed to the metrics, a 3 m wrist one frame in five would move the mean distance by 0.6 m.
  ExpectSaneRepetitions(run, 0.1);
}

TEST(BodySourceFaults, TimestampsGoingBackwardsOrStallingBrieflyAreDiscarded) {
  const FaultRun run =
      RunWithFaults("time", {Corrupt(BodyFault::kTimeBackwards, 3, 40, 7, "", 0.5),
                   Corrupt(BodyFault::kTimeStalled, 45, 45.3),
                   Corrupt(BodyFault::kTimeStalled, 50, 50.5)});
  EXPECT_GT(run.corruptions(BodyFault::kTimeBackwards), 100);
  EXPECT_EQ(run.discards(FrameFault::kTimeBackwards), run.corruptions(BodyFault::kTimeBackwards));
  // The first frame of a stall is the last good one; the others repeat its time.
  EXPECT_EQ(run.discards(FrameFault::kTimeStalled), run.corruptions(BodyFault::kTimeStalled) - 2);
  EXPECT_GT(run.discards(FrameFault::kTimeStalled), 15);
  EXPECT_TRUE(run.completed);
  EXPECT_FALSE(run.StateSays("no-person"));  // under a second each: no pause
  EXPECT_TRUE(run.StatusSays("time-backwards"));
  EXPECT_TRUE(run.StatusSays("time-stalled"));
  ExpectSaneRepetitions(run, 0.1);
}

TEST(BodySourceFaults, SecondsOfBadFramesPauseTheSessionWhichSaysWhyAndResumes) {
  const FaultRun run = RunWithFaults("long_bad", {Corrupt(BodyFault::kNaN, 12, 16),
                                        Corrupt(BodyFault::kTimeStalled, 30, 34)});
  EXPECT_EQ(run.discards(FrameFault::kNonFinite), run.corruptions(BodyFault::kNaN));
  EXPECT_EQ(run.discards(FrameFault::kTimeStalled), run.corruptions(BodyFault::kTimeStalled) - 1);
  // Paused after a second of it, naming the cause; resumed by itself once the frames were good.
  EXPECT_TRUE(run.StateSays("-> no-person: frames discarded: non-finite"));
  EXPECT_TRUE(run.StateSays("-> no-person: frames discarded: time-stalled"));
  EXPECT_TRUE(run.StateSays("no-person -> countdown: patient in view"));
  EXPECT_TRUE(run.StatusSays("frames discarded now: non-finite"));
  EXPECT_TRUE(run.StatusSays("frames discarded now: time-stalled"));
  EXPECT_TRUE(run.StatusSays("Please step into view"));
  // The interrupted repetitions were played again: all six, numbered in order.
  EXPECT_TRUE(run.completed);
  ExpectSaneRepetitions(run, -1);
}

TEST(BodySourceFaults, BurstsOfFramesAreTakenNewestFirstAndTheSessionGoesOn) {
  // Frames five at once all session: the loop sees one in five, 6 a second.
  const FaultRun run = RunWithFaults("burst", {Bursts(0, 120, 5)});
  EXPECT_GT(run.withheld, 2000);
  int64_t discarded = 0;
  for (int64_t n : run.discarded) discarded += n;
  EXPECT_EQ(discarded, 0);  // late but real frames: none implausible
  EXPECT_TRUE(run.completed);
  EXPECT_FALSE(run.StateSays("no-person"));
  // Sampled at 6 Hz instead of 30 the metrics differ (the hold's largest distance most), but
  // stay in range.
  ExpectSaneRepetitions(run, -1);
}

TEST(BodySourceFaults, ASourceThatVanishesOrFallsSilentPausesTheSessionAndItResumes) {
  const FaultRun run = RunWithFaults("vanish", {Corrupt(BodyFault::kVanish, 12, 17),
                                      Corrupt(BodyFault::kSilent, 30, 35)});
  EXPECT_GT(run.withheld, 250);
  EXPECT_EQ(run.faults, (std::vector<std::string>{"body source lost", "body source back"}));
  EXPECT_TRUE(run.StateSays("-> sensor-lost: body source lost"));
  EXPECT_TRUE(run.StateSays("-> no-person: nobody in view"));
  EXPECT_TRUE(run.StatusSays("Sensor disconnected"));
  EXPECT_TRUE(run.StatusSays("no usable body frame for"));
  EXPECT_TRUE(run.completed);
  ExpectSaneRepetitions(run, -1);
}

TEST(BodySourceFaults, EveryFaultInTurnNeverCrashesNorReachesTheMetrics) {
  std::vector<FaultWindow> schedule;
  double t = 2;
  const BodyFault order[] = {BodyFault::kNaN,          BodyFault::kJump,
                             BodyFault::kInfinity,     BodyFault::kTimeBackwards,
                             BodyFault::kBurst,        BodyFault::kTimeStalled,
                             BodyFault::kVanish,       BodyFault::kSilent};
  for (int round = 0; round < 3; ++round) {
    for (BodyFault fault : order) {
      const double length = 0.4 + 0.7 * ((round * 3 + static_cast<int>(fault)) % 5);
      schedule.push_back(Corrupt(fault, t, t + length,
                                 1 + (round + static_cast<int>(fault)) % 3,
                                 round == 1 ? "ElbowRight" : "WristRight",
                                 fault == BodyFault::kTimeBackwards ? 0.5 : 3.0));
      t += length + 1.5;
    }
  }
  const FaultRun run = RunWithFaults("all", schedule, 200);
  EXPECT_TRUE(run.completed);
  EXPECT_GT(run.discards(FrameFault::kNonFinite), 0);
  EXPECT_GT(run.discards(FrameFault::kJump), 0);
  EXPECT_GT(run.discards(FrameFault::kTimeBackwards), 0);
  EXPECT_GT(run.discards(FrameFault::kTimeStalled), 0);
  ExpectSaneRepetitions(run, -1);
}

}  // namespace
}  // namespace vt::daemon
