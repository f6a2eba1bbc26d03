#include "motion/exercise_target.h"

#include <algorithm>
#include <limits>

#include "motion/forward_kinematics.h"
#include "motion/smoothing.h"

namespace vt::motion {

namespace {

// The nearest point of segment [a, b] to p, as the parameter u in [0, 1].
double NearestOnSegment(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                        const Eigen::Vector3d& p) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  if (!(len2 > 0)) return 0;
  return std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
}

}  // namespace

Result<ExerciseTarget> ExerciseTarget::Build(const Skeleton& skeleton, const Clip& clip,
                                             const ExerciseAnalysis& analysis) {
  if (!analysis.parameterizable) {
    return Error{"", 0, "the exercise cannot be parameterized: " + analysis.reason};
  }
  ExerciseTarget target;
  target.fps_ = clip.fps();
  target.apex_ = analysis.apex;
  target.joints_ = BodyPointJoints(analysis.roles);
  for (int p = 0; p < kBodyPointCount; ++p) {
    if (target.joints_[p] < 0) {
      return Error{"", 0, "the skeleton lacks a shoulder, elbow, wrist or pelvis"};
    }
  }
  const auto effector_role = analysis.roles.RoleOf(analysis.effector);
  target.side_ = effector_role == JointRole::kWristLeft ? Side::kLeft : Side::kRight;

  const int n = clip.frame_count();
  const int joint_count = skeleton.joint_count();
  const std::vector<Eigen::Vector3d> positions = ClipModelPositions(skeleton, clip);
  ModelPose pose;
  pose.Resize(joint_count);
  auto frame_points = [&](int f) {
    std::copy_n(positions.begin() + static_cast<std::ptrdiff_t>(f) * joint_count, joint_count,
                pose.positions.begin());
    return BodyPointsFromModel(target.joints_, pose);
  };
  const BodyPoints first = frame_points(0);
  target.arm_length_m_ = ArmLength(first.at(ShoulderOf(target.side_)),
                                   first.at(ElbowOf(target.side_)), first.at(WristOf(target.side_)));
  if (!(target.arm_length_m_ > 0)) return Error{"", 0, "the demonstrator's arm has no length"};

  target.frames_.reserve(n);
  for (int f = 0; f < n; ++f) {
    auto arm = ObserveArm(frame_points(f), target.side_, false, target.arm_length_m_);
    if (!arm) return Error{"", 0, "frame " + std::to_string(f) + " has degenerate body axes"};
    target.frames_.push_back(*arm);
  }

  std::vector<Eigen::Vector3d> wrists;
  for (int f = 0; f <= analysis.apex.apex1 && f < n; ++f) wrists.push_back(target.frames_[f].wrist);
  target.init_path_ = MovingMean(wrists, analysis.smoothing_window);
  target.init_fraction_.assign(target.init_path_.size(), 0.0);
  for (size_t i = 1; i < target.init_path_.size(); ++i) {
    target.init_fraction_[i] =
        target.init_fraction_[i - 1] + (target.init_path_[i] - target.init_path_[i - 1]).norm();
  }
  const double total = target.init_fraction_.empty() ? 0 : target.init_fraction_.back();
  for (double& d : target.init_fraction_) d = total > 0 ? d / total : 1.0;

  const JointRole elbow_role =
      target.side_ == Side::kLeft ? JointRole::kElbowLeft : JointRole::kElbowRight;
  const JointRole shoulder_role =
      target.side_ == Side::kLeft ? JointRole::kShoulderLeft : JointRole::kShoulderRight;
  for (const PhaseConstraint& pc : analysis.constraints) {
    if (pc.phase != ExercisePhase::kWhole) continue;
    const auto role = analysis.roles.RoleOf(pc.constraint.joint);
    if (role != elbow_role && role != shoulder_role) continue;
    const int lo = std::clamp(pc.constraint.first_frame, 0, n - 1);
    const int hi = std::clamp(pc.constraint.last_frame, lo, n - 1);
    auto check = MakeConstraintCheck(
        pc.constraint, role == elbow_role,
        std::span<const ArmPose>(target.frames_.data() + lo, static_cast<size_t>(hi - lo + 1)),
        target.arm_length_m_);
    if (check) target.constraints_.push_back(*check);
  }
  return target;
}

std::optional<ArmPose> ExerciseTarget::ArmInPose(const ModelPose& pose) const {
  return ObserveArm(BodyPointsFromModel(joints_, pose), side_, false, arm_length_m_);
}

double ExerciseTarget::InitPathFraction(const Eigen::Vector3d& wrist) const {
  if (init_path_.size() < 2) return 1.0;
  double best = std::numeric_limits<double>::infinity();
  double fraction = 0;
  for (size_t i = 0; i + 1 < init_path_.size(); ++i) {
    const double u = NearestOnSegment(init_path_[i], init_path_[i + 1], wrist);
    const Eigen::Vector3d q = init_path_[i] + u * (init_path_[i + 1] - init_path_[i]);
    const double d = (q - wrist).squaredNorm();
    if (d < best) {
      best = d;
      fraction = init_fraction_[i] + u * (init_fraction_[i + 1] - init_fraction_[i]);
    }
  }
  return fraction;
}

}  // namespace vt::motion
