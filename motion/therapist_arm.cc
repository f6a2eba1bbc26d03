#include "motion/therapist_arm.h"

#include <algorithm>

#include "motion/forward_kinematics.h"
#include "motion/range_of_motion.h"

namespace vt::motion {

TherapistArmSampler::TherapistArmSampler(const Skeleton& skeleton, const ExerciseTarget& target)
    : skeleton_(&skeleton), target_(&target) {
  local_.Resize(skeleton.joint_count());
  model_.Resize(skeleton.joint_count());
}

std::optional<ArmPose> TherapistArmSampler::Sample(const ParameterizedPlayer& player,
                                                   double time_s) {
  player.Sample(std::clamp(time_s, 0.0, player.duration()), &local_);
  LocalToModel(*skeleton_, local_, &model_);
  return target_->ArmInPose(model_);
}

std::optional<double> PeakElevationDeg(TherapistArmSampler& sampler,
                                       const ParameterizedPlayer& player, double rate_hz) {
  if (!(rate_hz > 0)) return std::nullopt;
  RangeOfMotionTracker peak;
  const double step_s = 1.0 / rate_hz;
  for (double t = 0; t <= player.duration() + step_s / 2; t += step_s) {
    if (auto arm = sampler.Sample(player, t)) peak.Add(*arm);
  }
  if (peak.empty()) return std::nullopt;
  return peak.peak().elevation_deg;
}

}  // namespace vt::motion
