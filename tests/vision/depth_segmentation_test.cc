// Person segmentation: a forearm held in front of the body, cut off from it by its depth edges,
// is still the person's; a separate object beside the person is not.
#include "vision/depth_segmentation.h"

#include <gtest/gtest.h>

#include "vision/depth_synthesis.h"

namespace vt::vision {
namespace {

TEST(DepthSegmentation, KeepsALimbInFrontOfTheBodyAndDropsASeparateObject) {
  DepthIntrinsics k;
  DepthScene scene;
  scene.floor = false;
  // A torso, a forearm 30 cm in front of it (pointing at the sensor), and a box far to the side.
  const std::vector<Capsule> capsules = {
      {{0.0, -0.3, 2.3}, {0.0, 0.3, 2.3}, 0.17},
      {{0.05, 0.0, 1.95}, {0.05, 0.0, 2.05}, 0.04},
      {{0.75, 0.0, 2.3}, {0.75, 0.2, 2.3}, 0.08},
  };
  const DepthImage image = RenderDepth(capsules, scene, k, 0);
  const PersonSegment person = SegmentPerson(image);
  ASSERT_TRUE(person.found);
  int forearm = 0, box = 0;
  for (const auto& p : person.cloud) {
    if (p.z() < 2.0f) ++forearm;
    if (p.x() > 0.5f) ++box;
  }
  EXPECT_GT(forearm, 5);
  EXPECT_EQ(box, 0);
  SegmentationOptions no_limbs;
  no_limbs.limb_gap_pixels = 0;
  no_limbs.min_limb_pixels = 1 << 20;
  int forearm_without = 0;
  for (const auto& p : SegmentPerson(image, no_limbs).cloud) forearm_without += p.z() < 2.0f;
  EXPECT_EQ(forearm_without, 0) << "the forearm is its own region by depth alone";
}

}  // namespace
}  // namespace vt::vision
