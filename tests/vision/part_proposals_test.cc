// Joint proposals from classified pixels: the strongest mode of a part, not its mean, pushed
// into the body along the ray; confidence grows with the part's surface; no proposal without
// votes; the fitted cloud keeps only the upper body.
#include "vision/part_proposals.h"

#include <gtest/gtest.h>

namespace vt::vision {
namespace {

// A pixel at `point` of area `area` whose posterior puts `p` on `part` and the rest on the
// background.
void AddPixel(ClassifiedPixels* pixels, const Eigen::Vector3f& point, int part, float p,
              float area = 4e-5f) {
  pixels->pixels.push_back(static_cast<int>(pixels->pixels.size()));
  pixels->points.push_back(point);
  pixels->areas.push_back(area);
  for (int c = 0; c < kBodyPartClassCount; ++c) {
    float value = 0.0f;
    if (c == part) value += p;
    if (c == kPartBackground) value += 1.0f - p;
    pixels->posteriors.push_back(value);
  }
}

// A square patch of pixels 5 mm apart, centred on `centre`, facing the sensor.
void AddPatch(ClassifiedPixels* pixels, const Eigen::Vector3f& centre, float half_m, int part,
              float p) {
  for (float x = -half_m; x <= half_m + 1e-6f; x += 0.005f) {
    for (float y = -half_m; y <= half_m + 1e-6f; y += 0.005f) {
      AddPixel(pixels, centre + Eigen::Vector3f(x, y, 0.0f), part, p);
    }
  }
}

TEST(PartProposals, TheStrongestModeWinsAndLiesBehindTheSurface) {
  ClassifiedPixels pixels;
  const Eigen::Vector3f wrist(0.3f, 1.0f, 2.0f);
  AddPatch(&pixels, wrist, 0.03f, kPartWristLeft, 0.9f);
  // A weaker, smaller cluster 40 cm away (a misclassified patch on the other hand): a mean
  // would land between the two.
  AddPatch(&pixels, Eigen::Vector3f(-0.1f, 1.0f, 2.0f), 0.01f, kPartWristLeft, 0.5f);
  const JointProposals proposals = ProposeJoints(pixels);
  const JointProposal& left = proposals[kProposeWristLeft];
  ASSERT_TRUE(left.found);
  // Behind the surface along the ray, within a centimetre across it.
  const Eigen::Vector3d ray = wrist.cast<double>().normalized();
  const Eigen::Vector3d offset = left.position - wrist.cast<double>();
  EXPECT_GT(offset.dot(ray), 0.01);
  EXPECT_LT((offset - offset.dot(ray) * ray).norm(), 0.01);
  EXPECT_GT(left.confidence, 0.5);
  EXPECT_FALSE(proposals[kProposeWristRight].found);
  EXPECT_FALSE(proposals[kProposeHead].found);
  EXPECT_EQ(ProposalPart(kProposeWristLeft), kPartWristLeft);
}

TEST(PartProposals, ConfidenceFollowsTheSurfaceSeenAndWeakVotesAreIgnored) {
  ClassifiedPixels small;
  ClassifiedPixels large;
  AddPatch(&small, Eigen::Vector3f(0.0f, 1.0f, 2.0f), 0.005f, kPartElbowRight, 0.9f);
  AddPatch(&large, Eigen::Vector3f(0.0f, 1.0f, 2.0f), 0.04f, kPartElbowRight, 0.9f);
  const JointProposal a = ProposeJoints(small)[kProposeElbowRight];
  const JointProposal b = ProposeJoints(large)[kProposeElbowRight];
  ASSERT_TRUE(a.found);
  ASSERT_TRUE(b.found);
  EXPECT_LT(a.confidence, 0.3);
  EXPECT_GT(b.confidence, 0.9);
  // Below the vote threshold nothing is proposed.
  ClassifiedPixels faint;
  AddPatch(&faint, Eigen::Vector3f(0.0f, 1.0f, 2.0f), 0.04f, kPartElbowRight, 0.1f);
  EXPECT_FALSE(ProposeJoints(faint)[kProposeElbowRight].found);
}

TEST(PartProposals, TheFittedCloudIsTheUpperBody) {
  ClassifiedPixels pixels;
  AddPixel(&pixels, Eigen::Vector3f(0.0f, 1.4f, 2.0f), kPartHead, 0.9f);
  AddPixel(&pixels, Eigen::Vector3f(0.0f, 0.5f, 2.0f), kPartLegs, 0.9f);
  AddPixel(&pixels, Eigen::Vector3f(0.3f, 0.5f, 2.2f), kPartFurniture, 0.8f);
  AddPixel(&pixels, Eigen::Vector3f(0.1f, 1.1f, 2.0f), kPartForearmLeft, 0.6f);
  const std::vector<Eigen::Vector3f> cloud = UpperBodyPoints(pixels);
  ASSERT_EQ(cloud.size(), 2u);
  EXPECT_FLOAT_EQ(cloud[0].y(), 1.4f);
  EXPECT_FLOAT_EQ(cloud[1].y(), 1.1f);
}

}  // namespace
}  // namespace vt::vision
