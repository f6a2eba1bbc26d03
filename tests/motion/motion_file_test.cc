#include "motion/motion_file.h"

#include <gtest/gtest.h>

#include "motion/forward_kinematics.h"
#include "motion/joint_roles.h"
#include "motion/skeleton_stream_csv.h"
#include "motion/stream_export.h"
#include "test_support.h"

namespace vt::motion {
namespace {

TEST(MotionFile, ChoosesTheFormatByExtension) {
  EXPECT_EQ(*MotionFormatOf("a/b.BVH"), MotionFormat::kBvh);
  EXPECT_EQ(*MotionFormatOf("x.csv"), MotionFormat::kSkeletonStreamCsv);
  auto bad = MotionFormatOf("dir.bvh/file");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().Message(),
            "dir.bvh/file: unknown motion format (expected a .bvh or .csv file)");
}

TEST(MotionFile, ReadErrorsNameTheFile) {
  auto missing = ReadMotionFile("/nonexistent/exercise.bvh");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().file, "/nonexistent/exercise.bvh");
}

// CSV -> BVH -> CSV: the fitted skeleton written as BVH and exported again by forward
// kinematics reproduces the fitted joint positions (the BVH keeps the sensor frame).
TEST(MotionFile, CsvToBvhToCsvKeepsTheFittedPositions) {
  const std::string csv = test::SharedData("uiprmd_m07_s01_e01_correct.csv");
  auto in = ReadMotionFile(csv);
  ASSERT_TRUE(in.ok()) << in.error().Message();
  ASSERT_EQ(in->format, MotionFormat::kSkeletonStreamCsv);
  const auto dir = test::TempDir("motion_file");
  const std::string bvh = (dir / "fit.bvh").string();
  ASSERT_TRUE(WriteMotionFile(bvh, in->document).ok());
  auto back = ReadMotionFile(bvh);
  ASSERT_TRUE(back.ok()) << back.error().Message();
  EXPECT_DOUBLE_EQ(back->document.metres_per_unit, 0.01);
  const std::string csv_out = (dir / "fit.csv").string();
  ASSERT_TRUE(WriteMotionFile(csv_out, back->document, "test").ok());
  auto stream = ReadSkeletonStreamCsvFile(csv_out);
  ASSERT_TRUE(stream.ok()) << stream.error().Message();
  EXPECT_EQ(stream->Metadata("source"), "test");
  ASSERT_EQ(stream->frame_count(), in->stream->frame_count());

  const auto fitted = ClipModelPositions(in->document.skeleton, in->document.clip);
  const int n = in->document.skeleton.joint_count();
  for (const char* name : {"SpineBase", "ShoulderRight", "ElbowRight", "WristRight", "Head"}) {
    const int joint = in->document.skeleton.Find(name);
    const int column = stream->JointIndex(name);
    ASSERT_GE(joint, 0);
    ASSERT_GE(column, 0) << name;
    for (int f = 0; f < stream->frame_count(); ++f) {
      EXPECT_TRUE(test::Near(stream->position(f, column), fitted[f * n + joint], 1e-4))
          << name << " frame " << f;
    }
  }
}

// A BVH character that does not face the sensor is turned to face it from 2.5 m.
TEST(StreamExport, PutsACharacterInFrontOfTheSensor) {
  auto doc = ReadBvhFile(test::SharedData("cmu_13_29.bvh"));
  ASSERT_TRUE(doc.ok()) << doc.error().Message();
  auto roles = ResolveJointRoles(doc->skeleton);
  ASSERT_TRUE(roles.ok());
  const SkeletonStream stream = ExportSkeletonStream(doc->skeleton, doc->clip.Slice(0, 9), *roles);
  ASSERT_EQ(stream.frame_count(), 10);
  const int pelvis = stream.JointIndex("SpineBase");
  const int left = stream.JointIndex("ShoulderLeft"), right = stream.JointIndex("ShoulderRight");
  ASSERT_GE(pelvis, 0);
  ASSERT_GE(left, 0);
  EXPECT_TRUE(test::Near(stream.position(0, pelvis), {0, 0, 2.5}, 1e-9));
  // Facing the sensor: the person's right shoulder is on the sensor's left (+x).
  EXPECT_GT(stream.position(0, right).x(), stream.position(0, left).x());
  EXPECT_EQ(stream.joint_names.front(), "SpineBase");
  EXPECT_EQ(stream.Metadata("fps"), "120");
}

}  // namespace
}  // namespace vt::motion
