// Compliance metrics per tick and adaptation per repetition (paper §5), on the shipped real
// demonstration with a simulated patient: the live loop's per-tick work besides capture and
// render.
#include <benchmark/benchmark.h>

#include <memory>
#include <optional>

#include "motion/adaptation.h"
#include "motion/compliance.h"
#include "motion/exercise.h"
#include "motion/exercise_target.h"
#include "motion/simulated_patient.h"
#include "motion/therapist_arm.h"
#include "test_support.h"

namespace vt::motion {
namespace {

constexpr Prescription kPrescription{0.9, 2.0, 3.0, 1.0, 1};

struct Fixture {
  Exercise exercise;
  std::optional<ExerciseTarget> target_storage;
  std::optional<ParameterizedPlayer> player_storage;
  const ExerciseTarget& target() const { return *target_storage; }
  const ParameterizedPlayer& player() const { return *player_storage; }
};

// Null when the shipped exercise cannot be loaded (the benchmark then reports the error).
std::unique_ptr<Fixture> Load(benchmark::State& state) {
  auto exercise = LoadExercise(vt::test::ConfigDir() +
                               "/exercises/shoulder-abduction-right/demonstration.csv");
  if (!exercise) {
    state.SkipWithError(exercise.error().Message().c_str());
    return nullptr;
  }
  auto fixture = std::make_unique<Fixture>(Fixture{std::move(*exercise), {}, {}});
  const Exercise& e = fixture->exercise;
  auto target = ExerciseTarget::Build(e.skeleton(), e.clip, e.analysis);
  auto player = ParameterizedPlayer::Prepare(e.skeleton(), e.clip, e.analysis, kPrescription);
  if (!target || !player) {
    state.SkipWithError("the shipped exercise cannot be played");
    return nullptr;
  }
  fixture->target_storage = std::move(*target);
  fixture->player_storage = std::move(*player);
  return fixture;
}

// One tick of the metrics: the patient's tracked frame to body points and a body-relative arm
// (with the arm-length estimate), then the tracker's update (reaction window, apex, hold,
// constraint checks, range of motion, feedback). The therapist's arm and the patient's frames
// are made beforehand, one per tick over a whole repetition, and cycled through.
void BM_ComplianceMetricsPerTick(benchmark::State& state) {
  auto f = Load(state);
  if (!f) return;
  const Exercise& e = f->exercise;
  auto patient = SimulatedPatient::Create(e.skeleton(), e.clip, e.analysis, {});
  if (!patient || !patient->BeginRepetition(0, 0, kPrescription).ok()) {
    state.SkipWithError("no simulated patient");
    return;
  }
  TherapistArmSampler sampler(e.skeleton(), f->target());
  const StreamBodyPoints extract(patient->joint_names());
  struct Tick {
    double t;
    PlaybackPhase phase;
    ArmPose therapist;
    std::vector<Eigen::Vector3d> positions;
    std::vector<uint8_t> tracked;
  };
  std::vector<Tick> ticks;
  for (double t = 0; t < f->player().duration(); t += 1.0 / 30) {
    Tick tick{t, f->player().StateAt(t).phase, *sampler.Sample(f->player(), t), {}, {}};
    patient->FrameAt(t, &tick.positions, &tick.tracked);
    ticks.push_back(std::move(tick));
  }
  ComplianceTracker tracker(f->target(), {});
  tracker.BeginRepetition(0, *sampler.Sample(f->player(), f->player().init_duration()), 0.9, 2.0);
  size_t i = 0;
  double time_offset = 0;
  for (auto _ : state) {
    const Tick& tick = ticks[i];
    const double t = tick.t + time_offset;
    const auto arm = tracker.ObservePatient(t, extract.Extract(tick.positions, tick.tracked));
    benchmark::DoNotOptimize(tracker.Observe(t, tick.phase, tick.therapist, arm));
    if (++i == ticks.size()) {
      i = 0;
      time_offset += f->player().duration();
    }
  }
  state.counters["ticks_per_rep"] = static_cast<double>(ticks.size());
}
BENCHMARK(BM_ComplianceMetricsPerTick)->Unit(benchmark::kMicrosecond);

// The therapist's side of a tick: the player's pose, forward kinematics and the body-relative
// arm the metrics compare with.
void BM_TherapistArmPerTick(benchmark::State& state) {
  auto f = Load(state);
  if (!f) return;
  TherapistArmSampler sampler(f->exercise.skeleton(), f->target());
  double t = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sampler.Sample(f->player(), t));
    t += 1.0 / 30;
    if (t > f->player().duration()) t = 0;
  }
}
BENCHMARK(BM_TherapistArmPerTick)->Unit(benchmark::kMicrosecond);

// At a repetition's end: the metrics summarised and scored, the four policies decided and the
// next player prepared (what happens between two repetitions).
void BM_AdaptationPerRepetition(benchmark::State& state) {
  auto f = Load(state);
  if (!f) return;
  const Exercise& e = f->exercise;
  ComplianceTracker tracker(f->target(), {});
  TherapistArmSampler sampler(e.skeleton(), f->target());
  tracker.BeginRepetition(0, *sampler.Sample(f->player(), f->player().init_duration()), 0.9, 2.0);
  for (double t = 0; t < f->player().duration(); t += 1.0 / 30) {
    const auto arm = sampler.Sample(f->player(), t);
    tracker.Observe(t, f->player().StateAt(t).phase, *arm, arm);
  }
  for (auto _ : state) {
    const RepetitionMetrics metrics = tracker.FinishRepetition();
    Adapter adapter(kPrescription, {});
    const AdaptationStep step = adapter.Adapt(metrics);
    auto next = ParameterizedPlayer::Prepare(e.skeleton(), e.clip, e.analysis, step.next);
    benchmark::DoNotOptimize(next);
  }
}
BENCHMARK(BM_AdaptationPerRepetition)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace vt::motion
