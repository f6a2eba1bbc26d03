#include "motion/forward_kinematics.h"

namespace vt::motion {

void LocalToModel(const Skeleton& skeleton, const LocalPose& local, ModelPose* model) {
  const int n = skeleton.joint_count();
  model->Resize(n);
  for (int j = 0; j < n; ++j) {
    const int p = skeleton.parent(j);
    if (p == Skeleton::kNoParent) {
      model->positions[j] = local.translations[j];
      model->orientations[j] = local.rotations[j];
    } else {
      model->positions[j] = model->positions[p] + model->orientations[p] * local.translations[j];
      model->orientations[j] = model->orientations[p] * local.rotations[j];
    }
  }
}

std::vector<Eigen::Vector3d> ClipModelPositions(const Skeleton& skeleton, const Clip& clip) {
  const int n = skeleton.joint_count();
  std::vector<Eigen::Vector3d> out(static_cast<size_t>(clip.frame_count()) * n);
  LocalPose local;
  ModelPose model;
  for (int f = 0; f < clip.frame_count(); ++f) {
    clip.FramePose(f, &local);
    LocalToModel(skeleton, local, &model);
    std::copy(model.positions.begin(), model.positions.end(), out.begin() + f * n);
  }
  return out;
}

}  // namespace vt::motion
