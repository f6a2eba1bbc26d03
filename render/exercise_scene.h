// The scene of one exercise tick (paper Fig. 6): the blue therapist demonstrating, the patient's
// red tracked figure beside it or over it, a correction arrow, highlighted violated joints, the
// instruction, the repetition count and the score. What the daemon hands the renderer per tick.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "motion/pose.h"
#include "motion/skeleton.h"
#include "render/avatar.h"
#include "render/layout.h"
#include "render/scene.h"

namespace vt::render {

// The direction in which the patient should move one joint.
struct CorrectionArrow {
  std::string joint;  // a Kinect v2 joint name of the patient ("ElbowLeft")
  // Unit vector in the sensor frame; need not be normalised exactly (it is normalised).
  Eigen::Vector3d direction = Eigen::Vector3d::UnitY();
  // How far the joint is off, metres (>= 0); the arrow's length follows it within
  // [kMinArrowLengthM, kMaxArrowLengthM].
  double magnitude_m = 0.1;
};

// Arrow length bounds, metres: long enough to read from 2 m, short enough not to cover the body.
inline constexpr double kMinArrowLengthM = 0.15;
inline constexpr double kMaxArrowLengthM = 0.40;

// One tick's inputs. Spans and pointers are not owned and need only live during the call.
struct ExerciseFrame {
  // The therapist: skeleton and its model-space pose (metres); both required.
  const motion::Skeleton* therapist_skeleton = nullptr;
  const motion::ModelPose* therapist_pose = nullptr;
  // The patient's tracked joints, as BuildFigureFromStream takes them; all empty when no one is
  // tracked (the patient's figure is then left out).
  std::span<const std::string> patient_joint_names;
  std::span<const Eigen::Vector3d> patient_positions;
  std::span<const uint8_t> patient_tracked;
  std::optional<CorrectionArrow> arrow;
  // Joints violating a constraint (Kinect/skeleton names): highlighted on the patient where it
  // tracks them, else on the therapist.
  std::span<const std::string> violated_joints;
  std::string_view instruction;   // "Raise your left arm to the side"; empty: none
  std::string_view repetition;    // "Repetition 3 of 10"; empty: none
  std::string_view score;         // "Score 82"; empty: none
  std::string_view score_detail;  // "Elbow bent by 15 degrees"; empty: none
  FigureLayout layout = FigureLayout::kSideBySide;
  // The human bodies to draw the therapist and the patient as (issue #20); null draws that
  // figure as capsules. Posing them advances their state (render/avatar.h).
  Avatar* therapist_avatar = nullptr;
  Avatar* patient_avatar = nullptr;
};

// Screen layout of the exercise screen's text: line heights, fractions of the screen height. For
// reading from 2-3 m (issue #21) the instruction's capitals are at least 5 % of the screen's
// height and the score's at least 8 % (DejaVu's capitals are 0.63 of its line: 0.09 gives 5.6 %,
// 0.14 gives 8.8 %; checked on drawn frames in tests/daemon/text_readability_test.cc). The
// instruction and the detail (a reminder or the score's reason) may take two lines.
inline constexpr double kInstructionHeight = 0.09;
inline constexpr double kScoreHeight = 0.14;
inline constexpr double kInfoHeight = 0.065;
inline constexpr double kDetailHeight = 0.085;
// The widest a line of the instruction or the detail may be, fraction of the screen's width.
inline constexpr double kTextMaxWidth = 0.94;

// The scene for `frame`, camera framing both figures for `aspect` (width / height, > 0) with
// room for the text above and below. The therapist stays where its pose puts it; the patient
// is placed by frame.layout (superimposed, the patient's red is translucent); the floor is under
// the lower figure.
Scene BuildExerciseScene(const ExerciseFrame& frame, double aspect = 16.0 / 9.0);

}  // namespace vt::render
