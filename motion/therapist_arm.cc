#include "motion/therapist_arm.h"

#include <algorithm>

#include "motion/forward_kinematics.h"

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

}  // namespace vt::motion
