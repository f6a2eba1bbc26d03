#include "motion/trajectory.h"

#include "motion/forward_kinematics.h"

namespace vt::motion {

Result<std::vector<Eigen::Vector3d>> JointTrajectory(const Skeleton& skeleton, const Clip& clip,
                                                     int joint, int reference_joint) {
  const int n = skeleton.joint_count();
  if (joint < 0 || joint >= n) return Error{"", 0, "joint index out of range"};
  if (reference_joint != kModelSpace && (reference_joint < 0 || reference_joint >= n ||
                                         !skeleton.IsAncestor(reference_joint, joint))) {
    return Error{"", 0, "reference joint is not an ancestor of '" + skeleton.name(joint) + "'"};
  }
  std::vector<Eigen::Vector3d> out(clip.frame_count());
  LocalPose local;
  ModelPose model;
  for (int f = 0; f < clip.frame_count(); ++f) {
    clip.FramePose(f, &local);
    LocalToModel(skeleton, local, &model);
    if (reference_joint == kModelSpace) {
      out[f] = model.positions[joint];
    } else {
      out[f] = model.orientations[reference_joint].conjugate() *
               (model.positions[joint] - model.positions[reference_joint]);
    }
  }
  return out;
}

}  // namespace vt::motion
