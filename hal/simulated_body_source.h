// The simulated patient (motion/simulated_patient.h) as a body source: the development backend
// that lets the daemon run a whole session, adaptation included, with nobody in front of it.
// The patient watches the screen: the loop's write stage tells it when the therapist starts a
// repetition, of which exercise and with which parameters (Observe), as a real patient sees it.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "base/result.h"
#include "hal/body_source.h"
#include "motion/exercise.h"
#include "motion/parameterized_player.h"
#include "motion/patient_profile.h"
#include "motion/prepared_exercise.h"
#include "motion/simulated_patient.h"

namespace vt::hal {

class SimulatedBodySource : public BodySource {
 public:
  // Frames at this rate, like a Kinect.
  static constexpr double kFrameRateHz = 30.0;

  // A patient with `profile` copying `exercise` (kept, shared). Errors as
  // motion::SimulatedPatient::Create.
  static Result<std::unique_ptr<SimulatedBodySource>> Create(
      std::shared_ptr<const motion::PreparedExercise> exercise,
      const motion::PatientProfile& profile);

  const std::vector<std::string>& joint_names() const override { return patient_->joint_names(); }

  // A new frame once per 1 / kFrameRateHz of `now_s` (the newest due; frames skipped by a jump
  // of the clock are not made up), else kNoNewFrame. Never kNoPerson or kDisconnected.
  SourceStatus Poll(double now_s, BodyFrame* frame) override;

  // "simulated patient 'NAME'".
  std::string Describe() const override;

  // The therapist starts repetition `cue.index` at `cue.start_s` (the Poll clock) with
  // `cue.parameters`. When the cue shows another exercise (another demonstration or correction),
  // the patient copies that one from now on, with the same profile. An error (an unplayable
  // prescription or exercise) leaves the patient at rest on what it copied.
  Status Observe(const RepetitionCue& cue) override;

  motion::SimulatedPatient& patient() { return *patient_; }

 private:
  SimulatedBodySource(std::shared_ptr<const motion::PreparedExercise> exercise,
                      std::unique_ptr<motion::SimulatedPatient> patient)
      : exercise_(std::move(exercise)), patient_(std::move(patient)) {}

  // The patient refers into the exercise, which it keeps alive.
  std::shared_ptr<const motion::PreparedExercise> exercise_;
  std::unique_ptr<motion::SimulatedPatient> patient_;
  bool started_ = false;
  long last_frame_ = -1;
  double start_now_s_ = 0;
};

}  // namespace vt::hal
