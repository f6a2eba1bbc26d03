// The skinned bodies of ../shared/assets/human read with tinygltf and posed by linear blend
// skinning: the mesh, rig and Kinect v2 points are the files', the bind pose reproduces the mesh,
// and a rotated shoulder moves that arm and only that arm.
#include "vision/human_body.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "test_support.h"

namespace vt::vision {
namespace {

namespace fs = std::filesystem;

std::string BodyPath(const std::string& variant) {
  return vt::test::SharedDataDir() + "/../assets/human/" + variant + ".glb";
}

// The heights PROVENANCE.md lists, metres.
struct Variant {
  const char* name;
  double height_m;
};
constexpr Variant kVariants[] = {{"male_average", 1.730},       {"male_heavy", 1.726},
                                 {"male_thin", 1.758},          {"male_tall_muscular", 1.903},
                                 {"male_elderly_short", 1.622}, {"female_average", 1.589},
                                 {"female_heavy", 1.587},       {"female_thin", 1.618},
                                 {"female_tall", 1.766},        {"female_elderly_short", 1.513}};

TEST(HumanBody, LoadsEveryVariantWithItsRigKinectPointsAndHeight) {
  for (const Variant& variant : kVariants) {
    for (const char* detail : {"_hires", "_lowpoly"}) {
      const std::string path = BodyPath(std::string(variant.name) + detail);
      auto body = LoadHumanBody(path);
      ASSERT_TRUE(body) << body.error().Message();
      EXPECT_EQ(body->joints.size(), 53u) << path;
      EXPECT_EQ(body->joints[0].name, "Root") << path;
      EXPECT_EQ(body->joints[0].parent, -1) << path;
      for (size_t j = 1; j < body->joints.size(); ++j) {
        EXPECT_GE(body->joints[j].parent, 0) << path << " " << body->joints[j].name;
        EXPECT_LT(body->joints[j].parent, static_cast<int>(j)) << path;
      }
      EXPECT_EQ(body->kinect_bind_positions.size(), 25u) << path;
      EXPECT_EQ(body->normals.size(), body->positions.size());
      // Feet on y = 0 and the height PROVENANCE.md gives (the top of the head), within 1 cm.
      float low = 1e9f, high = -1e9f;
      for (const Eigen::Vector3f& p : body->positions) {
        low = std::min(low, p.y());
        high = std::max(high, p.y());
      }
      EXPECT_NEAR(low, 0.0, 0.01) << path;
      EXPECT_NEAR(high, variant.height_m, 0.01) << path;
      // The Kinect shoulder is the upper arm's head (PROVENANCE.md, Kinect v2 mapping).
      const int upperarm_r = body->JointIndex("upperarm_r");
      ASSERT_GE(upperarm_r, 0);
      EXPECT_LT((body->kinect_bind_positions.at("ShoulderRight") -
                 body->joints[static_cast<size_t>(upperarm_r)].head)
                    .norm(),
                1e-4)
          << path;
    }
  }
  auto hires = LoadHumanBody(BodyPath("male_average_hires"));
  auto lowpoly = LoadHumanBody(BodyPath("male_average_lowpoly"));
  ASSERT_TRUE(hires && lowpoly);
  // About 26.8k and 3.1k triangles without the eyes (assets/human/README.md).
  EXPECT_GT(hires->triangle_count(), 20000u);
  EXPECT_LT(lowpoly->triangle_count(), 4000u);
}

TEST(HumanBody, TheBindPoseReproducesTheMesh) {
  auto body = LoadHumanBody(BodyPath("female_average_lowpoly"));
  ASSERT_TRUE(body) << body.error().Message();
  const std::vector<Eigen::Quaternionf> identity(body->joints.size(),
                                                 Eigen::Quaternionf::Identity());
  const auto skinning = SkinningTransforms(*body, identity, Eigen::Vector3f::Zero());
  std::vector<Eigen::Vector3f> posed;
  SkinVertices(*body, skinning, &posed);
  ASSERT_EQ(posed.size(), body->positions.size());
  float worst = 0;
  for (size_t v = 0; v < posed.size(); ++v) {
    worst = std::max(worst, (posed[v] - body->positions[v]).norm());
  }
  EXPECT_LT(worst, 1e-5f);
  // A root translation moves every vertex by it.
  const Eigen::Vector3f shift(0.1f, 0.2f, -2.0f);
  SkinVertices(*body, SkinningTransforms(*body, identity, shift), &posed);
  for (size_t v = 0; v < posed.size(); v += 97) {
    EXPECT_LT((posed[v] - body->positions[v] - shift).norm(), 1e-5f) << v;
  }
}

TEST(HumanBody, ARotatedShoulderMovesThatArmAndOnlyThatArm) {
  auto body = LoadHumanBody(BodyPath("male_average_lowpoly"));
  ASSERT_TRUE(body) << body.error().Message();
  const int upperarm_r = body->JointIndex("upperarm_r");
  const int hand_r = body->JointIndex("hand_r");
  ASSERT_GE(upperarm_r, 0);
  ASSERT_GE(hand_r, 0);
  // The bind pose has the arms out to the sides (an A or T pose): lower the right arm by turning
  // the upper arm 60 degrees about the body's forward axis.
  std::vector<Eigen::Quaternionf> rotations(body->joints.size(), Eigen::Quaternionf::Identity());
  const float angle = static_cast<float>(std::numbers::pi / 3);
  rotations[static_cast<size_t>(upperarm_r)] =
      Eigen::Quaternionf(Eigen::AngleAxisf(angle, Eigen::Vector3f::UnitZ()));
  const auto skinning = SkinningTransforms(*body, rotations, Eigen::Vector3f::Zero());
  std::vector<Eigen::Vector3f> posed;
  SkinVertices(*body, skinning, &posed);

  // The hand's joint goes where the rotation takes it about the shoulder.
  const Eigen::Vector3f shoulder = body->joints[static_cast<size_t>(upperarm_r)].head.cast<float>();
  const Eigen::Vector3f hand = body->joints[static_cast<size_t>(hand_r)].head.cast<float>();
  const Eigen::Vector3f expected_hand =
      shoulder + Eigen::AngleAxisf(angle, Eigen::Vector3f::UnitZ()) * (hand - shoulder);
  const Eigen::Vector3f posed_hand = skinning[static_cast<size_t>(hand_r)] * hand;
  EXPECT_LT((posed_hand - expected_hand).norm(), 1e-5f);
  EXPECT_GT((posed_hand - hand).norm(), 0.3f);

  // Vertices weighted wholly to the right hand moved as much; those on the left side (x > 0.2 m,
  // the left arm) did not move at all.
  int right_hand = 0, left_arm = 0;
  for (size_t v = 0; v < posed.size(); ++v) {
    const auto& joints = body->influence_joints[v];
    const auto& weights = body->influence_weights[v];
    if (joints[0] == hand_r && weights[0] > 0.999f) {
      EXPECT_GT((posed[v] - body->positions[v]).norm(), 0.3f) << v;
      ++right_hand;
    }
    if (body->positions[v].x() > 0.2f) {
      EXPECT_LT((posed[v] - body->positions[v]).norm(), 1e-5f) << v;
      ++left_arm;
    }
  }
  EXPECT_GT(right_hand, 10);
  EXPECT_GT(left_arm, 10);
}

TEST(HumanBody, ABadFileIsAnErrorNamingIt) {
  const fs::path dir = fs::path(::testing::TempDir()) / "human_body";
  fs::create_directories(dir);
  EXPECT_FALSE(LoadHumanBody((dir / "missing.glb").string()));
  // A real body cut in half.
  std::ifstream in(BodyPath("male_average_lowpoly"), std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 1000u);
  const std::string cut = (dir / "cut.glb").string();
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  auto loaded = LoadHumanBody(cut);
  ASSERT_FALSE(loaded);
  EXPECT_NE(loaded.error().Message().find(cut), std::string::npos) << loaded.error().Message();
  // Not glTF at all.
  const std::string text = (dir / "text.glb").string();
  std::ofstream(text) << "hello";
  auto not_gltf = LoadHumanBody(text);
  ASSERT_FALSE(not_gltf);
  EXPECT_NE(not_gltf.error().Message().find("text.glb"), std::string::npos);
}

}  // namespace
}  // namespace vt::vision
