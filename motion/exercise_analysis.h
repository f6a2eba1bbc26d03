// The analysis of a demonstrated exercise (paper §3–4): which arm moves, its apices and phases,
// its amplitude, and its geometric constraints, over the whole motion and per phase.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "base/result.h"
#include "motion/apex_detection.h"
#include "motion/arm_detection.h"
#include "motion/clip.h"
#include "motion/constraints.h"
#include "motion/joint_roles.h"
#include "motion/skeleton.h"

namespace vt::motion {

struct ExerciseAnalysisOptions {
  ArmDetectionOptions arm;
  ApexDetectionOptions apex;
  ConstraintDetectionOptions constraints;
  JointRoleOverrides roles;
  // Moving-mean window for the wrist trajectories of the arm detection, frames.
  int smoothing_window = 5;
};

enum class ExercisePhase { kWhole, kInit, kHold, kReturn };
// "all", "init", "hold" or "return".
std::string_view ExercisePhaseName(ExercisePhase phase);

// A constraint and the part of the motion it was detected over.
struct PhaseConstraint {
  ExercisePhase phase = ExercisePhase::kWhole;
  Constraint constraint;
};

struct ExerciseAnalysis {
  int frames = 0;
  double fps = 0;
  double duration_s = 0;
  JointRoles roles;
  ArmDetection arm;
  // The wrist whose trajectory defines the phases and the amplitude: the moving one, or for
  // both arms the one that moves more. -1 when no arm moves.
  int effector = -1;
  bool parameterizable = false;
  // Why not, when !parameterizable.
  std::string reason;
  // Apices and phases in the clip's frames (valid when parameterizable).
  ApexDetection apex;
  // The effector's largest distance from its first-frame position, metres.
  double amplitude_m = 0;
  // The effector's path length along the init phase [0, a1] and the return phase [a2, n-1].
  double init_path_m = 0;
  double return_path_m = 0;
  // Constraints on the moving arm(s): shoulder (elbow's trajectory in the collar's frame) and
  // elbow (wrist's trajectory in the upper arm's frame), over the whole motion and each phase.
  std::vector<PhaseConstraint> constraints;
  // The effector's model-space trajectory, one point per clip frame.
  std::vector<Eigen::Vector3d> effector_path;
  // The moving-mean window the apices were found with, frames (for path lengths elsewhere).
  int smoothing_window = 1;
};

// Analyses `clip` (frames at clip.fps()) of `skeleton`. Errors when the skeleton lacks the
// shoulders and wrists (after role resolution); a motion that cannot be parameterized is not an
// error: `parameterizable` is false and `reason` says why.
Result<ExerciseAnalysis> AnalyzeExercise(const Skeleton& skeleton, const Clip& clip,
                                         const ExerciseAnalysisOptions& options = {});

// The constraints detected over the whole motion, as AlignConstraints() takes them.
std::vector<Constraint> WholeMotionConstraints(const ExerciseAnalysis& analysis);

}  // namespace vt::motion
