// The therapist's side of the compliance comparison (paper §5), prepared once per exercise: which
// arm is the end-effector's, the demonstrator's arm length, the demonstrated arm in body-relative
// coordinates frame by frame, the init path for measuring how far a patient got, and the checks
// of the detected constraints.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "base/result.h"
#include "motion/arm_pose.h"
#include "motion/body_points.h"
#include "motion/clip.h"
#include "motion/constraint_check.h"
#include "motion/exercise_analysis.h"
#include "motion/pose.h"
#include "motion/skeleton.h"

namespace vt::motion {

class ExerciseTarget {
 public:
  // From a parameterizable analysis of `clip` (constant rate) of `skeleton`. Errors when the
  // analysis is not parameterizable or the skeleton lacks the shoulders, elbows, wrists or
  // pelvis. Nothing is kept by reference.
  static Result<ExerciseTarget> Build(const Skeleton& skeleton, const Clip& clip,
                                      const ExerciseAnalysis& analysis);

  // The arm whose wrist is the end-effector.
  Side side() const { return side_; }
  // The demonstrator's arm length (shoulder-elbow-wrist at frame 0), metres, > 0.
  double arm_length_m() const { return arm_length_m_; }
  // Which joints of the skeleton give the body points.
  const std::array<int, kBodyPointCount>& joints() const { return joints_; }

  // The demonstrated arm in a model pose of this skeleton (e.g. the player's current pose).
  std::optional<ArmPose> ArmInPose(const ModelPose& pose) const;
  // The demonstrated arm in each frame of the clip it was built from.
  const std::vector<ArmPose>& frames() const { return frames_; }
  double fps() const { return fps_; }
  const ApexDetection& apex() const { return apex_; }

  // How far along the demonstrated init path (frames [0, a1], smoothed like the analysis) the
  // body-relative wrist position `wrist` is: the path-length fraction at the path's nearest
  // point, in [0, 1]. The same measure as the prescription's amplitude (§4).
  double InitPathFraction(const Eigen::Vector3d& wrist) const;

  // Checks of the constraints detected over the whole motion on the effector's arm.
  const std::vector<ConstraintCheck>& constraints() const { return constraints_; }

 private:
  Side side_ = Side::kRight;
  double arm_length_m_ = 1.0;
  double fps_ = 30;
  ApexDetection apex_;
  std::array<int, kBodyPointCount> joints_{};
  std::vector<ArmPose> frames_;
  std::vector<Eigen::Vector3d> init_path_;
  std::vector<double> init_fraction_;
  std::vector<ConstraintCheck> constraints_;
};

}  // namespace vt::motion
