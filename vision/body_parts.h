// The body parts the per-pixel classifier tells apart (issue #19; Shotton et al., "Real-Time
// Human Pose Recognition in Parts from Single Depth Images", CVPR 2011, section 2): the upper
// body in parts whose centres lie at or near the joints the tracker fits, plus classes for what
// must not be fitted (legs, another person, furniture, the room), so that clutter is labelled
// rather than explained by the body model.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace vt::vision {

// The classes, sides the person's own (Left = the person's left, as in Kinect's names).
enum BodyPartClass : uint8_t {
  kPartHead,
  kPartNeck,
  kPartTorsoUpper,
  kPartTorsoLower,
  kPartShoulderLeft,
  kPartUpperArmLeft,
  kPartElbowLeft,
  kPartForearmLeft,
  kPartWristLeft,
  kPartHandLeft,
  kPartShoulderRight,
  kPartUpperArmRight,
  kPartElbowRight,
  kPartForearmRight,
  kPartWristRight,
  kPartHandRight,
  kPartLegs,
  kPartOtherPerson,
  kPartFurniture,
  kPartBackground,  // floor, walls, anything else
  kBodyPartClassCount
};

// A short name per class ("head", "elbow_left", ...), for reports and the model's metadata.
std::string_view BodyPartName(int part);

// The same part on the other side (elbow left <-> elbow right); a middle part maps to itself.
// Mirroring a depth image left to right mirrors its person, so a mirrored training image keeps
// its labels through this.
uint8_t MirroredBodyPart(uint8_t part);

// The farthest the tracker with a part classifier looks for a person, metres (the depth world
// places people up to 3.4 m away, and a seated one's back is deeper still); the classifier is
// trained on every reading out to it, so that it knows the room too.
inline constexpr double kPartSearchMaxDepthM = 4.0;

// The probability a posterior (kBodyPartClassCount values) puts on the upper body, head to
// hands: what the tracker fits, and how much of a person a region holds.
inline float UpperBodyProbability(const float* posterior) {
  float sum = 0.0f;
  for (int part = kPartHead; part <= kPartHandRight; ++part) sum += posterior[part];
  return sum;
}

// The parts the arm's joints are found from; per side, left then right.
inline constexpr uint8_t kShoulderPart[2] = {kPartShoulderLeft, kPartShoulderRight};
inline constexpr uint8_t kElbowPart[2] = {kPartElbowLeft, kPartElbowRight};
inline constexpr uint8_t kWristPart[2] = {kPartWristLeft, kPartWristRight};
inline constexpr uint8_t kHandPart[2] = {kPartHandLeft, kPartHandRight};

}  // namespace vt::vision
