// The simulated patient (motion/simulated_patient.h) as a body source: the development backend
// that lets the daemon run a whole session, adaptation included, with nobody in front of it.
// The patient watches the screen: the daemon tells it when the therapist starts a repetition
// and with which parameters (ShowRepetition), as a real patient would see it.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "base/result.h"
#include "hal/body_source.h"
#include "motion/exercise.h"
#include "motion/parameterized_player.h"
#include "motion/patient_profile.h"
#include "motion/simulated_patient.h"

namespace vt::hal {

class SimulatedBodySource : public BodySource {
 public:
  // Frames at this rate, like a Kinect.
  static constexpr double kFrameRateHz = 30.0;

  // A patient with `profile` copying `exercise` (which must outlive the source and stay where
  // it is). Errors as motion::SimulatedPatient::Create.
  static Result<std::unique_ptr<SimulatedBodySource>> Create(const motion::Exercise& exercise,
                                                             const motion::PatientProfile& profile);

  const std::vector<std::string>& joint_names() const override { return patient_.joint_names(); }

  // A new frame once per 1 / kFrameRateHz of `now_s` (the newest due; frames skipped by a jump
  // of the clock are not made up), else kNoNewFrame. Never kNoPerson or kDisconnected.
  SourceStatus Poll(double now_s, BodyFrame* frame) override;

  // "simulated patient 'NAME'".
  std::string Describe() const override;

  // The therapist starts repetition `index` (0-based) at `start_s` (the Poll clock) with
  // `prescription`. An error (an unplayable prescription) leaves the patient at rest.
  Status ShowRepetition(int index, double start_s, const motion::Prescription& prescription);

  motion::SimulatedPatient& patient() { return patient_; }

 private:
  explicit SimulatedBodySource(motion::SimulatedPatient patient) : patient_(std::move(patient)) {}

  motion::SimulatedPatient patient_;
  bool started_ = false;
  long last_frame_ = -1;
  double start_now_s_ = 0;
};

}  // namespace vt::hal
