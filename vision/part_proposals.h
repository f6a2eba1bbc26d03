// From classified pixels to joint proposals (issue #19; Shotton et al., CVPR 2011, section 3.3):
// the person's pixels classified into body parts by the forest (vision/part_forest.h), then per
// joint part a mean shift over the pixels' points weighted by the part's probability times the
// pixel's area, the strongest mode pushed back into the body along the sensor's ray. Needs no
// previous pose, so a lost arm is found again on the next frame.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "vision/body_parts.h"
#include "vision/depth_image.h"
#include "vision/part_forest.h"

namespace vt::vision {

// The pixels the forest classified in one frame.
struct ClassifiedPixels {
  std::vector<int> pixels;              // v * width + u
  std::vector<Eigen::Vector3f> points;  // The pixels' points, metres, sensor frame.
  std::vector<float> areas;             // Each pixel's share of the surface, square metres.
  std::vector<float> posteriors;        // kBodyPartClassCount per pixel, summing to 1.

  size_t size() const { return pixels.size(); }
  float probability(size_t i, int part) const {
    return posteriors[i * kBodyPartClassCount + static_cast<size_t>(part)];
  }
  // The probability that pixel i lies on the tracked person's upper body.
  float upper_body_probability(size_t i) const {
    return UpperBodyProbability(&posteriors[i * kBodyPartClassCount]);
  }
};

// Classifies every stride-th pixel (each direction) of `mask` (width * height, nonzero = the
// person's region) with a reading. The forest's classes must be kBodyPartClassCount.
ClassifiedPixels ClassifyPersonPixels(const PartForest& forest, const DepthImage& image,
                                      const std::vector<uint8_t>& mask, int stride);

// The joints proposals are made for, in this order.
enum ProposalJoint {
  kProposeHead,
  kProposeShoulderLeft,
  kProposeElbowLeft,
  kProposeWristLeft,
  kProposeHandLeft,
  kProposeShoulderRight,
  kProposeElbowRight,
  kProposeWristRight,
  kProposeHandRight,
  kProposalJointCount
};

struct JointProposal {
  bool found = false;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // Metres, sensor frame.
  // In [0, 1]: the part's surface round the mode against what a fully seen part shows.
  double confidence = 0.0;
};
using JointProposals = std::array<JointProposal, kProposalJointCount>;

// The part each proposal comes from.
uint8_t ProposalPart(int joint);

// One proposal per joint (ProposalJoint order) from `classified`.
JointProposals ProposeJoints(const ClassifiedPixels& classified);

// The points of `classified` more likely on the person's upper body than anything else (legs,
// another person, furniture, the room): the cloud the body model is fitted to.
std::vector<Eigen::Vector3f> UpperBodyPoints(const ClassifiedPixels& classified);

}  // namespace vt::vision
