// A Session on the shipped configuration and exercise with a simulated patient, driven tick by
// tick as the service drives it (no devices, no database): the fixture of the session and
// screen tests.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "config/daemon_config.h"
#include "daemon/core/prepared_exercises.h"
#include "daemon/core/session.h"
#include "hal/simulated_body_source.h"
#include "motion/body_points.h"
#include "test_paths.h"

namespace vt::daemon {

// Keeps what the session recorded, and passes it on to `also` when set (a StoreRecorder).
struct FakeRecorder : SessionRecorder {
  int sessions = 0, exercises = 0;
  std::vector<double> exercise_target_rom_deg;
  std::vector<RepetitionOutcome> repetitions;
  std::vector<std::string> events;
  std::vector<SessionEnd> ends;
  SessionRecorder* also = nullptr;
  void SessionStarted(const SessionRecord& s) override {
    ++sessions;
    if (also != nullptr) also->SessionStarted(s);
  }
  void ExerciseStarted(int index, const config::ProgramExercise& e, double target) override {
    ++exercises;
    exercise_target_rom_deg.push_back(target);
    if (also != nullptr) also->ExerciseStarted(index, e, target);
  }
  void RepetitionDone(const RepetitionOutcome& o) override {
    repetitions.push_back(o);
    if (also != nullptr) also->RepetitionDone(o);
  }
  void Event(double time_s, std::string_view kind, std::string_view detail) override {
    events.push_back(std::string(kind) + ": " + std::string(detail));
    if (also != nullptr) also->Event(time_s, kind, detail);
  }
  void SessionEnded(const SessionEnd& end) override {
    ends.push_back(end);
    if (also != nullptr) also->SessionEnded(end);
  }
};

class SessionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto config = config::LoadDaemonConfig(vt::test::ConfigDir() + "/vtherapist.toml");
    ASSERT_TRUE(config.ok()) << config.error().Message();
    config_ = *config;
    UsePatient(config_.body_source.patient);
  }

  // The simulated patient follows `profile` from now on, in a new session.
  // The patient copies the program's first exercise as the loop prepares it.
  void UsePatient(const motion::PatientProfile& profile) {
    exercises_.Clear();
    auto exercise = exercises_.Get(config_.program.exercises[0].entry);
    ASSERT_TRUE(exercise.ok()) << exercise.error().Message();
    auto source = hal::SimulatedBodySource::Create(*exercise, profile);
    ASSERT_TRUE(source.ok());
    source_ = std::move(*source);
    points_ = std::make_unique<motion::StreamBodyPoints>(source_->joint_names());
    session_ =
        std::make_unique<Session>(config_, ClockKind::kVirtual, &recorder_, &timings_, &exercises_);
  }

  // One tick at the current time; `status` overrides what the source says (fault injection).
  void Tick(std::vector<hal::ButtonEvent> buttons = {},
            std::optional<hal::SourceStatus> status = std::nullopt) {
    SessionInputs in;
    in.now_s = now_;
    in.buttons = &buttons;
    hal::SourceStatus polled = source_->Poll(now_, &frame_);
    in.body_status = status.value_or(polled);
    motion::BodyPoints points;
    if (in.body_status == hal::SourceStatus::kNewFrame) {
      points = points_->Extract(frame_.positions, frame_.tracked);
      in.patient = &points;
    }
    // The write stage, as the service's: the patient watches the repetition start.
    const SessionOutputs out = session_->Tick(in);
    if (out.repetition_started) {
      cued_.push_back(out.repetition_started->exercise.get());
      ASSERT_TRUE(source_->Observe(*out.repetition_started).ok());
    }
    now_ += 1.0 / 30;
  }
  void Run(double seconds, std::optional<hal::SourceStatus> status = std::nullopt) {
    for (double end = now_ + seconds; now_ < end;) Tick({}, status);
  }
  void RunUntil(SessionState state, double limit_s = 200) {
    for (double end = now_ + limit_s; now_ < end && session_->state() != state;) Tick();
  }
  hal::ButtonEvent Press(hal::Button b, hal::PressKind k = hal::PressKind::kShort) {
    return {b, k, now_};
  }

  config::DaemonConfig config_;
  // Declared before the session and the source, which share its exercises.
  PreparedExercises exercises_;
  // The exercise each repetition's cue showed, in order.
  std::vector<const motion::PreparedExercise*> cued_;
  FakeRecorder recorder_;
  StageTimings timings_;
  std::unique_ptr<hal::SimulatedBodySource> source_;
  std::unique_ptr<motion::StreamBodyPoints> points_;
  std::unique_ptr<Session> session_;
  hal::BodyFrame frame_;
  double now_ = 100.0;
};

}  // namespace vt::daemon
