#include "motion/fit_quality.h"

#include <cmath>
#include <numbers>

#include "motion/forward_kinematics.h"

namespace vt::motion {

double FitQuality::MeanBoneAngleDeg() const {
  if (bones.empty()) return 0;
  double sum = 0;
  for (const auto& b : bones) sum += b.mean_deg;
  return sum / static_cast<double>(bones.size());
}

FitQuality MeasureFitQuality(const SkeletonStream& stream, const FittedStream& fit) {
  FitQuality quality;
  const Skeleton& skeleton = fit.skeleton;
  const auto model = ClipModelPositions(skeleton, fit.clip);
  const int n = skeleton.joint_count();
  auto fitted = [&](int frame, int joint) -> const Eigen::Vector3d& {
    return model[static_cast<size_t>(frame) * n + joint];
  };
  for (const char* side : {"Left", "Right"}) {
    const std::string s = side;
    const int shoulder = skeleton.Find("Shoulder" + s), elbow = skeleton.Find("Elbow" + s),
              wrist = skeleton.Find("Wrist" + s);
    for (auto [a, b] : {std::pair{shoulder, elbow}, std::pair{elbow, wrist}}) {
      if (a < 0 || b < 0) continue;
      BoneDirectionError error{skeleton.name(a) + "-" + skeleton.name(b)};
      const int ca = fit.stream_joint[a], cb = fit.stream_joint[b];
      double sum = 0;
      for (int f = 0; f < stream.frame_count(); ++f) {
        if (!stream.is_tracked(f, ca) || !stream.is_tracked(f, cb)) continue;
        const Eigen::Vector3d observed = stream.position(f, cb) - stream.position(f, ca);
        const Eigen::Vector3d modelled = fitted(f, b) - fitted(f, a);
        const double deg = std::atan2(observed.cross(modelled).norm(), observed.dot(modelled)) *
                           180 / std::numbers::pi;
        sum += deg;
        error.max_deg = std::max(error.max_deg, deg);
        ++error.frames;
      }
      if (error.frames > 0) error.mean_deg = sum / error.frames;
      quality.bones.push_back(error);
    }
    if (wrist < 0 || shoulder < 0 || elbow < 0) continue;
    const int cs = fit.stream_joint[shoulder], ce = fit.stream_joint[elbow],
              cw = fit.stream_joint[wrist];
    const double upper_length = skeleton.rest_offset(elbow).norm();
    const double fore_length = skeleton.rest_offset(wrist).norm();
    for (int f = 0; f < stream.frame_count(); ++f) {
      if (!stream.is_tracked(f, cs) || !stream.is_tracked(f, ce) || !stream.is_tracked(f, cw)) {
        continue;
      }
      const Eigen::Vector3d upper = stream.position(f, ce) - stream.position(f, cs);
      const Eigen::Vector3d fore = stream.position(f, cw) - stream.position(f, ce);
      const double error = (fitted(f, wrist) - stream.position(f, cw)).norm();
      quality.mean_wrist_error_m += error;
      quality.max_wrist_error_m = std::max(quality.max_wrist_error_m, error);
      quality.mean_wrist_error_from_arm_lengths_m +=
          ((upper.norm() - upper_length) * upper.normalized() +
           (fore.norm() - fore_length) * fore.normalized())
              .norm();
      quality.mean_shoulder_error_m += (fitted(f, shoulder) - stream.position(f, cs)).norm();
      ++quality.wrist_samples;
    }
  }
  if (quality.wrist_samples > 0) {
    quality.mean_wrist_error_m /= quality.wrist_samples;
    quality.mean_wrist_error_from_arm_lengths_m /= quality.wrist_samples;
    quality.mean_shoulder_error_m /= quality.wrist_samples;
  }
  return quality;
}

}  // namespace vt::motion
