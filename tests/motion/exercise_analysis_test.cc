#include "motion/exercise_analysis.h"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "motion/apex_detection.h"
#include "motion/motion_file.h"
#include "motion/smoothing.h"
#include "synthetic_exercise.h"
#include "test_support.h"

namespace vt::motion {
namespace {

TEST(ApexDetector, RefusesTooShortAndStillMotions) {
  std::vector<Eigen::Vector3d> two(2, Eigen::Vector3d::Zero());
  EXPECT_FALSE(DetectApices(two, 30).found);
  std::vector<Eigen::Vector3d> still(60, Eigen::Vector3d(0, 1, 2));
  const ApexDetection result = DetectApices(still, 30);
  EXPECT_FALSE(result.found);
  EXPECT_NE(result.reason.find("never moves"), std::string::npos);
}

TEST(ApexDetector, MotionThatNeverReturnsHasNoApex) {
  std::vector<Eigen::Vector3d> rising;
  for (int f = 0; f < 60; ++f) rising.emplace_back(0, 0.02 * f, 0);
  EXPECT_FALSE(DetectApices(rising, 30).found);
}

TEST(ApexDetector, FindsHoldPhaseInSyntheticAbduction) {
  const auto ex = test::MakeAbduction();
  auto analysis = AnalyzeExercise(ex.skeleton, ex.clip);
  ASSERT_TRUE(analysis.ok()) << analysis.error().Message();
  ASSERT_TRUE(analysis->parameterizable) << analysis->reason;
  EXPECT_NEAR(analysis->apex.apex1, ex.apex1, 1);
  EXPECT_NEAR(analysis->apex.apex2, ex.apex2, 1);
  EXPECT_TRUE(analysis->apex.has_hold());
  EXPECT_EQ(analysis->arm.arm, MovingArm::kRight);
  EXPECT_EQ(ex.skeleton.name(analysis->effector), "WristRight");
  // Wrist 0.53 m from the shoulder, raised 90 degrees: chord 0.53 * sqrt(2).
  EXPECT_NEAR(analysis->amplitude_m, 0.53 * std::sqrt(2.0), 1e-3);
  EXPECT_NEAR(analysis->init_path_m, 0.53 * std::numbers::pi / 2, 0.01);
}

TEST(ApexDetector, FindsSingleApexWithoutHold) {
  const auto ex = test::MakeAbduction(30, 0.5, 1.0, 0.0, 1.0);
  auto analysis = AnalyzeExercise(ex.skeleton, ex.clip);
  ASSERT_TRUE(analysis.ok());
  ASSERT_TRUE(analysis->parameterizable) << analysis->reason;
  EXPECT_NEAR(analysis->apex.apex1, ex.apex1, 1);
  EXPECT_NEAR(analysis->apex.apex2, ex.apex1, 1);
}

TEST(ApexDetector, WorksAt120Hz) {
  const auto ex = test::MakeAbduction(120);
  auto analysis = AnalyzeExercise(ex.skeleton, ex.clip);
  ASSERT_TRUE(analysis.ok());
  ASSERT_TRUE(analysis->parameterizable) << analysis->reason;
  EXPECT_NEAR(analysis->apex.apex1, ex.apex1, 1);
  EXPECT_NEAR(analysis->apex.apex2, ex.apex2, 1);
}

const PhaseConstraint* Find(const ExerciseAnalysis& a, const Skeleton& s, const char* joint,
                            ExercisePhase phase) {
  for (const auto& pc : a.constraints) {
    if (pc.phase == phase && s.name(pc.constraint.joint) == joint) return &pc;
  }
  return nullptr;
}

TEST(ConstraintDetector, FindsStraightElbowPointAndAbductionPlane) {
  const auto ex = test::MakeAbduction();
  auto analysis = AnalyzeExercise(ex.skeleton, ex.clip);
  ASSERT_TRUE(analysis.ok());
  const PhaseConstraint* elbow = Find(*analysis, ex.skeleton, "ElbowRight", ExercisePhase::kWhole);
  ASSERT_NE(elbow, nullptr);
  EXPECT_EQ(elbow->constraint.type, ConstraintType::kPoint);
  EXPECT_EQ(ex.skeleton.name(elbow->constraint.reference), "ShoulderRight");
  EXPECT_NEAR(elbow->constraint.deviation_m, 0.0, 1e-9);
  const PhaseConstraint* shoulder =
      Find(*analysis, ex.skeleton, "ShoulderRight", ExercisePhase::kWhole);
  ASSERT_NE(shoulder, nullptr);
  EXPECT_EQ(shoulder->constraint.type, ConstraintType::kPlane);
  EXPECT_EQ(ex.skeleton.name(shoulder->constraint.reference), "ClavicleRight");
  // Abduction happens in the frontal plane: its normal is the forward axis (z).
  EXPECT_NEAR(std::abs(shoulder->constraint.normal.z()), 1.0, 1e-6);
  EXPECT_LT(shoulder->constraint.deviation_m, 1e-9);
  // The still left arm is not analysed.
  EXPECT_EQ(Find(*analysis, ex.skeleton, "ElbowLeft", ExercisePhase::kWhole), nullptr);
  // Per phase: the hold is a point for the shoulder too.
  const PhaseConstraint* hold = Find(*analysis, ex.skeleton, "ShoulderRight", ExercisePhase::kHold);
  ASSERT_NE(hold, nullptr);
  EXPECT_EQ(hold->constraint.type, ConstraintType::kPoint);
}

TEST(ConstraintDetector, BentElbowBreaksThePointConstraint) {
  const auto ex = test::MakeAbduction(30, 0.5, 1.0, 1.0, 1.0, 0.6);
  auto analysis = AnalyzeExercise(ex.skeleton, ex.clip);
  ASSERT_TRUE(analysis.ok());
  const PhaseConstraint* elbow = Find(*analysis, ex.skeleton, "ElbowRight", ExercisePhase::kWhole);
  // The wobble is about the elbow's y axis: the wrist moves in a plane of the upper arm's frame.
  ASSERT_NE(elbow, nullptr);
  EXPECT_EQ(elbow->constraint.type, ConstraintType::kPlane);
}

TEST(ExerciseAnalysis, NeedsShouldersAndWrists) {
  RawSkeleton raw;
  raw.roots.push_back(test::Joint("Hips", {0, 1, 0}));
  const Skeleton s = BuildSkeleton(raw).value();
  auto analysis = AnalyzeExercise(s, Clip(s, 30, 10));
  ASSERT_FALSE(analysis.ok());
  EXPECT_NE(analysis.error().reason.find("ShoulderLeft"), std::string::npos);
}

// labels.csv of ../shared/data: file -> (moving_side, peak_frame or -1).
std::map<std::string, std::pair<std::string, int>> Labels() {
  std::map<std::string, std::pair<std::string, int>> out;
  std::ifstream in(test::SharedData("labels.csv"));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    std::string cell;
    while (std::getline(row, cell, ',')) cells.push_back(cell);
    out[cells[0]] = {cells[6], cells.size() > 7 && !cells[7].empty() ? std::stoi(cells[7]) : -1};
  }
  return out;
}

// Issue "analysis": the moving arm is right on every real recording; on single-repetition
// files the apex interval contains the frame of the wrist's largest displacement (+-3 frames),
// except the two IRDS files whose recording stops before the arm returns, which are reported as
// not parameterizable.
TEST(ExerciseAnalysis, MatchesTheRealRecordings) {
  const auto labels = Labels();
  ASSERT_EQ(labels.size(), 77u);
  std::map<std::string, std::pair<int, int>> per_dataset;  // dataset -> (hits, files)
  for (const auto& [name, label] : labels) {
    auto file = ReadMotionFile(test::SharedData(name));
    ASSERT_TRUE(file.ok()) << file.error().Message();
    auto analysis = AnalyzeExercise(file->document.skeleton, file->document.clip);
    ASSERT_TRUE(analysis.ok()) << name << ": " << analysis.error().Message();
    EXPECT_EQ(MovingArmName(analysis->arm.arm), label.first) << name;
    if (label.second < 0) continue;  // continuous recordings: no single apex
    const std::string dataset = name.substr(0, name.find('_'));
    auto& [hits, files] = per_dataset[dataset];
    ++files;
    if (name == "irds_215_shoulder-flexion-right_06_incorrect.csv" ||
        name == "irds_215_shoulder-flexion-right_07_incorrect.csv") {
      EXPECT_FALSE(analysis->parameterizable) << name;
      continue;
    }
    ASSERT_TRUE(analysis->parameterizable) << name << ": " << analysis->reason;
    // The peak of the analysis's own effector, as labels.csv defines it (5-frame moving mean,
    // first frame of largest distance from frame 0).
    const auto& stream = *file->stream;
    const int column = stream.JointIndex(file->document.skeleton.name(analysis->effector));
    std::vector<Eigen::Vector3d> wrist;
    for (int f = 0; f < stream.frame_count(); ++f) wrist.push_back(stream.position(f, column));
    const auto smooth = MovingMean(wrist, 5);
    int peak = 0;
    for (int f = 0; f < stream.frame_count(); ++f) {
      if ((smooth[f] - smooth[0]).norm() > (smooth[peak] - smooth[0]).norm()) peak = f;
    }
    if (label.first != "both") {
      EXPECT_EQ(peak, label.second) << name;
    }
    const bool hit = peak >= analysis->apex.apex1 - 3 && peak <= analysis->apex.apex2 + 3;
    EXPECT_TRUE(hit) << name << ": peak " << peak << ", apex [" << analysis->apex.apex1 << ", "
                     << analysis->apex.apex2 << "]";
    hits += hit;
  }
  for (const auto& [dataset, counts] : per_dataset) {
    RecordProperty(dataset + "_apex_hits",
                   std::to_string(counts.first) + "/" + std::to_string(counts.second));
    std::cout << dataset << ": apex interval contains the peak in " << counts.first << " of "
              << counts.second << " single-repetition files\n";
  }
}

}  // namespace
}  // namespace vt::motion
