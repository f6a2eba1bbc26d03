// The on-screen avatars without GL: every shipped body loads and covers itself with the regions
// an outfit colours where a person would expect them; a posed avatar stands on the tracked joints
// (its pinned Kinect points are the frame's) and follows them; body files that are missing, not
// glTF or truncated fail naming the file; body names are checked.
#include "render/avatar.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "motion/kinect_joints.h"
#include "render_fixtures.h"
#include "test_paths.h"
#include "test_support.h"
#include "vision/body_pose.h"

namespace vt::render {
namespace {

namespace kinect = motion::kinect;

std::string BodiesDir() { return test::ConfigDir() + "/bodies"; }

constexpr const char* kShippedBodies[] = {
    "female_average", "female_elderly_short", "female_heavy",       "female_tall", "female_thin",
    "male_average",   "male_elderly_short",   "male_tall_muscular", "male_heavy",  "male_thin"};

Avatar LoadOrDie(std::string_view name, const AvatarLook& look) {
  auto avatar = Avatar::LoadNamed(BodiesDir(), name, look);
  if (!avatar) {
    ADD_FAILURE() << avatar.error().Message();
    std::abort();
  }
  return std::move(*avatar);
}

// The share of a body's vertices in each region, and where the extreme vertices fall.
TEST(Avatar, EveryShippedBodyIsCoveredWhereAPersonWouldBe) {
  for (const char* name : kShippedBodies) {
    SCOPED_TRACE(name);
    Avatar avatar = LoadOrDie(name, TherapistLook(SkinTone::kMedium));
    const vision::HumanBody& body = avatar.body();
    const std::vector<AvatarRegion> regions = AvatarRegions(body);
    ASSERT_EQ(regions.size(), body.positions.size());
    std::array<int, kAvatarRegionCount> counts{};
    size_t top = 0, bottom = 0, widest = 0;
    for (size_t v = 0; v < regions.size(); ++v) {
      ++counts[static_cast<size_t>(regions[v])];
      if (body.positions[v].y() > body.positions[top].y()) top = v;
      if (body.positions[v].y() < body.positions[bottom].y()) bottom = v;
      if (std::abs(body.positions[v].x()) > std::abs(body.positions[widest].x())) widest = v;
    }
    for (int r = 0; r < kAvatarRegionCount; ++r) {
      EXPECT_GT(counts[static_cast<size_t>(r)], 40) << "region " << r;
    }
    EXPECT_EQ(regions[top], AvatarRegion::kHair) << "the crown";
    EXPECT_EQ(regions[bottom], AvatarRegion::kShoes) << "the soles";
    EXPECT_EQ(regions[widest], AvatarRegion::kSkin) << "the fingertips";
    // The chest in front at the height of the SpineShoulder's middle is the top; the knees are
    // in trousers.
    const Eigen::Vector3d chest = vision::KinectBindPoint(body, kinect::kSpineMid);
    const Eigen::Vector3d knee = vision::KinectBindPoint(body, kinect::kKneeLeft);
    size_t nearest_chest = 0, nearest_knee = 0;
    for (size_t v = 0; v < regions.size(); ++v) {
      const Eigen::Vector3d p = body.positions[v].cast<double>();
      const Eigen::Vector3d front_chest(chest.x(), chest.y(), chest.z() + 0.12);
      if ((p - front_chest).norm() <
          (body.positions[nearest_chest].cast<double>() - front_chest).norm()) {
        nearest_chest = v;
      }
      if ((p - knee).norm() < (body.positions[nearest_knee].cast<double>() - knee).norm()) {
        nearest_knee = v;
      }
    }
    EXPECT_EQ(regions[nearest_chest], AvatarRegion::kTop);
    EXPECT_EQ(regions[nearest_knee], AvatarRegion::kTrousers);
  }
}

// Recorded joints of a person (UI-PRMD) pose the avatar, pinned: its posed Kinect points are the
// recording's elbows and wrists, frame after frame, and its palette is the look's.
TEST(Avatar, APosedAvatarStandsOnTheTrackedJoints) {
  const auto& recording = test_fixtures::AbductionRecording();
  const motion::SkeletonStream& stream = recording.stream();
  Avatar avatar = LoadOrDie("male_elderly_short", PatientLook(SkinTone::kDark));
  double worst = 0.0;
  for (int f = 0; f < stream.frame_count(); f += 3) {
    const vision::KinectFrame frame = vision::KinectFrameOf(stream, f);
    const BodyDrawable drawable = avatar.Pose(frame);
    ASSERT_EQ(drawable.bones.size(), avatar.body().joints.size());
    const vision::KinectFrame posed = avatar.KinectJointsOf(drawable);
    for (int k :
         {kinect::kElbowLeft, kinect::kWristLeft, kinect::kElbowRight, kinect::kWristRight}) {
      if (!frame[static_cast<size_t>(k)]) continue;
      worst =
          std::max(worst, (*posed[static_cast<size_t>(k)] - *frame[static_cast<size_t>(k)]).norm());
    }
  }
  EXPECT_LT(worst, 0.003);
  const BodyDrawable drawable = avatar.Pose(vision::KinectFrameOf(stream, 0));
  EXPECT_FLOAT_EQ(drawable.palette[static_cast<size_t>(AvatarRegion::kSkin)].r,
                  SkinToneColour(SkinTone::kDark).r);
  EXPECT_FLOAT_EQ(drawable.palette[static_cast<size_t>(AvatarRegion::kTop)].g,
                  PatientLook(SkinTone::kDark).top.g);
}

// The therapist's BVH-fitted skeleton poses the avatar through its joint roles: the avatar's
// wrists are the skeleton's.
TEST(Avatar, TheTherapistsSkeletonPosesItsAvatar) {
  const test_fixtures::ExerciseTick tick =
      test_fixtures::MakeTick(test_fixtures::kApexFrame, 0, false);
  const motion::Skeleton& skeleton = test_fixtures::AbductionRecording().skeleton();
  Avatar avatar = LoadOrDie("female_average", TherapistLook(SkinTone::kLight));
  const BodyDrawable drawable = avatar.Pose(skeleton, tick.pose);
  const vision::KinectFrame posed = avatar.KinectJointsOf(drawable);
  for (const char* name : {"WristLeft", "WristRight"}) {
    const int joint = skeleton.Find(name);
    ASSERT_GE(joint, 0) << name;
    const auto& got = posed[static_cast<size_t>(motion::KinectJointIndex(name))];
    ASSERT_TRUE(got.has_value());
    EXPECT_TRUE(test::Near(*got, tick.pose.positions[static_cast<size_t>(joint)], 0.003)) << name;
  }
}

TEST(Avatar, BadBodyFilesFailNamingTheFile) {
  const auto dir = test::TempDir("avatar_bad_bodies");
  const AvatarLook look = PatientLook(SkinTone::kMedium);
  auto missing = Avatar::LoadNamed(dir.string(), "female_average", look);
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().Message().find("female_average_lowpoly.glb"), std::string::npos)
      << missing.error().Message();

  std::ofstream(dir / "text_lowpoly.glb") << "this is not glTF\n";
  auto text = Avatar::LoadNamed(dir.string(), "text", look);
  ASSERT_FALSE(text);
  EXPECT_NE(text.error().Message().find("text_lowpoly.glb"), std::string::npos);

  // The first 60 kB of a real body: the binary chunk ends early.
  std::ifstream real(BodiesDir() + "/male_average_lowpoly.glb", std::ios::binary);
  std::vector<char> bytes(60000);
  real.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  std::ofstream(dir / "cut_lowpoly.glb", std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  auto cut = Avatar::LoadNamed(dir.string(), "cut", look);
  ASSERT_FALSE(cut);
  EXPECT_NE(cut.error().Message().find("cut_lowpoly.glb"), std::string::npos);

  // Names cannot reach outside the folder, and an avatar is one body, not a blend.
  EXPECT_FALSE(Avatar::LoadNamed(BodiesDir(), "../bodies/male_average", look));
  EXPECT_FALSE(Avatar::LoadNamed(BodiesDir(), "male_average+male_heavy@0.5", look));
}

}  // namespace
}  // namespace vt::render
