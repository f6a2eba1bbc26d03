#include "vision/body_parts.h"

namespace vt::vision {
namespace {

constexpr std::array<std::string_view, kBodyPartClassCount> kNames = {
    "head",          "neck",           "torso_upper",    "torso_lower",
    "shoulder_left", "upper_arm_left", "elbow_left",     "forearm_left",
    "wrist_left",    "hand_left",      "shoulder_right", "upper_arm_right",
    "elbow_right",   "forearm_right",  "wrist_right",    "hand_right",
    "legs",          "other_person",   "furniture",      "background"};

// Left and right arm parts sit in two runs of six, in the same order.
constexpr int kArmParts = kPartHandLeft - kPartShoulderLeft + 1;
static_assert(kPartShoulderRight == kPartShoulderLeft + kArmParts);

}  // namespace

std::string_view BodyPartName(int part) {
  if (part < 0 || part >= kBodyPartClassCount) return "unknown";
  return kNames[static_cast<size_t>(part)];
}

uint8_t MirroredBodyPart(uint8_t part) {
  if (part >= kPartShoulderLeft && part <= kPartHandLeft) return part + kArmParts;
  if (part >= kPartShoulderRight && part <= kPartHandRight) return part - kArmParts;
  return part;
}

}  // namespace vt::vision
