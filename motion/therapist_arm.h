// The virtual therapist's arm at a playback time: player pose -> model pose -> body-relative arm
// (the target side of paper §5's comparison). Allocation-free per sample.
#pragma once

#include <optional>

#include "motion/arm_pose.h"
#include "motion/exercise_target.h"
#include "motion/parameterized_player.h"
#include "motion/pose.h"
#include "motion/skeleton.h"

namespace vt::motion {

class TherapistArmSampler {
 public:
  // `skeleton` and `target` must outlive the sampler.
  TherapistArmSampler(const Skeleton& skeleton, const ExerciseTarget& target);

  // The therapist's arm at `time_s` of `player`'s playback (clamped to its duration). The poses
  // sampled stay available below until the next call.
  std::optional<ArmPose> Sample(const ParameterizedPlayer& player, double time_s);

  const LocalPose& local_pose() const { return local_; }
  const ModelPose& model_pose() const { return model_; }

 private:
  const Skeleton* skeleton_;
  const ExerciseTarget* target_;
  LocalPose local_;
  ModelPose model_;
};

// The therapist's peak shoulder elevation, degrees, over one playback of `player` sampled from
// its start every 1 / `rate_hz` seconds, as the loop's ticks see it (the peak a ComplianceTracker's
// target_rom reaches at that rate); nullopt when the arm is never tracked or rate_hz <= 0.
std::optional<double> PeakElevationDeg(TherapistArmSampler& sampler,
                                       const ParameterizedPlayer& player, double rate_hz);

}  // namespace vt::motion
