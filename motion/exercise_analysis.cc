#include "motion/exercise_analysis.h"

#include "motion/forward_kinematics.h"
#include "motion/smoothing.h"

namespace vt::motion {

std::string_view ExercisePhaseName(ExercisePhase phase) {
  switch (phase) {
    case ExercisePhase::kWhole:
      return "all";
    case ExercisePhase::kInit:
      return "init";
    case ExercisePhase::kHold:
      return "hold";
    case ExercisePhase::kReturn:
      return "return";
  }
  return "all";
}

namespace {

std::vector<Eigen::Vector3d> Track(const std::vector<Eigen::Vector3d>& model, int joints,
                                   int frames, int joint) {
  std::vector<Eigen::Vector3d> out(frames);
  for (int f = 0; f < frames; ++f) out[f] = model[static_cast<size_t>(f) * joints + joint];
  return out;
}

}  // namespace

Result<ExerciseAnalysis> AnalyzeExercise(const Skeleton& skeleton, const Clip& clip,
                                         const ExerciseAnalysisOptions& options) {
  auto roles = ResolveJointRoles(skeleton, options.roles);
  if (!roles.ok()) return roles.error();
  for (JointRole role : {JointRole::kShoulderLeft, JointRole::kShoulderRight, JointRole::kWristLeft,
                         JointRole::kWristRight}) {
    if (!roles->has(role)) {
      return Error{"", 0,
                   "the skeleton has no " + std::string(JointRoleName(role)) +
                       " joint (name it, or map it with a role override)"};
    }
  }
  ExerciseAnalysis out;
  out.roles = *roles;
  out.frames = clip.frame_count();
  out.fps = clip.fps();
  out.duration_s = clip.duration();
  if (out.frames == 0) return Error{"", 0, "the motion has no frames"};

  const int n = skeleton.joint_count();
  const auto model = ClipModelPositions(skeleton, clip);
  const auto wrist_l = Track(model, n, out.frames, roles->joint(JointRole::kWristLeft));
  const auto wrist_r = Track(model, n, out.frames, roles->joint(JointRole::kWristRight));
  const auto shoulder_l = Track(model, n, out.frames, roles->joint(JointRole::kShoulderLeft));
  const auto shoulder_r = Track(model, n, out.frames, roles->joint(JointRole::kShoulderRight));
  std::vector<Eigen::Vector3d> rel_l(out.frames), rel_r(out.frames);
  for (int f = 0; f < out.frames; ++f) {
    rel_l[f] = wrist_l[f] - shoulder_l[f];
    rel_r[f] = wrist_r[f] - shoulder_r[f];
  }
  out.arm = DetectMovingArm(MovingMean(rel_l, options.smoothing_window),
                            MovingMean(rel_r, options.smoothing_window), options.arm);
  if (out.arm.arm == MovingArm::kNone) {
    out.reason = "no arm moves: both wrists stay within " +
                 std::to_string(options.arm.min_extent_m) + " m of their shoulders' frame";
    return out;
  }
  const bool left_leads =
      out.arm.arm == MovingArm::kLeft ||
      (out.arm.arm == MovingArm::kBoth && out.arm.left_extent_m > out.arm.right_extent_m);
  out.effector = roles->joint(left_leads ? JointRole::kWristLeft : JointRole::kWristRight);
  out.effector_path = left_leads ? wrist_l : wrist_r;
  for (const auto& p : out.effector_path) {
    out.amplitude_m = std::max(out.amplitude_m, (p - out.effector_path.front()).norm());
  }

  out.apex = DetectApices(out.effector_path, clip.fps(), options.apex);
  out.smoothing_window = options.apex.smoothing_window;
  out.parameterizable = out.apex.found;
  if (!out.parameterizable) out.reason = out.apex.reason;

  // Constraints of the moving arm(s): whole motion, then per phase when segmented.
  std::vector<std::pair<ExercisePhase, std::pair<int, int>>> ranges = {
      {ExercisePhase::kWhole, {0, out.frames - 1}}};
  if (out.parameterizable) {
    out.init_path_m = PathLength(out.effector_path, 0, out.apex.apex1);
    out.return_path_m = PathLength(out.effector_path, out.apex.apex2, out.frames - 1);
    ranges.push_back({ExercisePhase::kInit, {0, out.apex.apex1}});
    if (out.apex.has_hold())
      ranges.push_back({ExercisePhase::kHold, {out.apex.apex1, out.apex.apex2}});
    ranges.push_back({ExercisePhase::kReturn, {out.apex.apex2, out.frames - 1}});
  }
  std::vector<int> joints;
  for (bool left : {true, false}) {
    const bool moving = out.arm.arm == MovingArm::kBoth ||
                        (left ? out.arm.arm == MovingArm::kLeft : out.arm.arm == MovingArm::kRight);
    if (!moving) continue;
    const JointRole shoulder = left ? JointRole::kShoulderLeft : JointRole::kShoulderRight;
    const JointRole elbow = left ? JointRole::kElbowLeft : JointRole::kElbowRight;
    for (JointRole role : {shoulder, elbow}) {
      if (roles->has(role)) joints.push_back(roles->joint(role));
    }
  }
  for (const auto& [phase, range] : ranges) {
    if (range.second - range.first < 2) continue;  // too short to say anything
    for (int joint : joints) {
      if (auto c = DetectConstraint(skeleton, clip, joint, range.first, range.second,
                                    options.constraints)) {
        out.constraints.push_back({phase, *c});
      }
    }
  }
  return out;
}

std::vector<Constraint> WholeMotionConstraints(const ExerciseAnalysis& analysis) {
  std::vector<Constraint> out;
  for (const auto& pc : analysis.constraints) {
    if (pc.phase == ExercisePhase::kWhole) out.push_back(pc.constraint);
  }
  return out;
}

}  // namespace vt::motion
