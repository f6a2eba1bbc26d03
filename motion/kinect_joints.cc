#include "motion/kinect_joints.h"

namespace vt::motion {
namespace {

// Parent of each joint, by JointType; -1 for the root.
constexpr std::array<int, 25> kKinectJointParentIndex = {
    -1,  // SpineBase
    0,   // SpineMid <- SpineBase
    20,  // Neck <- SpineShoulder
    2,   // Head <- Neck
    20,  // ShoulderLeft <- SpineShoulder
    4,   // ElbowLeft <- ShoulderLeft
    5,   // WristLeft <- ElbowLeft
    6,   // HandLeft <- WristLeft
    20,  // ShoulderRight <- SpineShoulder
    8,   // ElbowRight <- ShoulderRight
    9,   // WristRight <- ElbowRight
    10,  // HandRight <- WristRight
    0,   // HipLeft <- SpineBase
    12,  // KneeLeft <- HipLeft
    13,  // AnkleLeft <- KneeLeft
    14,  // FootLeft <- AnkleLeft
    0,   // HipRight <- SpineBase
    16,  // KneeRight <- HipRight
    17,  // AnkleRight <- KneeRight
    18,  // FootRight <- AnkleRight
    1,   // SpineShoulder <- SpineMid
    7,   // HandTipLeft <- HandLeft
    6,   // ThumbLeft <- WristLeft
    11,  // HandTipRight <- HandRight
    10,  // ThumbRight <- WristRight
};

}  // namespace

int KinectJointIndex(std::string_view name) {
  for (size_t i = 0; i < kKinectJointNames.size(); ++i) {
    if (kKinectJointNames[i] == name) return static_cast<int>(i);
  }
  return -1;
}

std::string_view KinectJointParent(std::string_view name) {
  const int index = KinectJointIndex(name);
  if (index < 0) return {};
  const int parent = kKinectJointParentIndex[static_cast<size_t>(index)];
  return parent < 0 ? std::string_view() : kKinectJointNames[static_cast<size_t>(parent)];
}

}  // namespace vt::motion
