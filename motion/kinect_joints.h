// The 25 Kinect v2 body joints (JointType), the names the skeleton-stream CSV format uses
// (DESIGN.md, "Formats"; shared/data/README.md), and their bone tree.
//
// Left/Right are the person's anatomical sides. The tree follows the Kinect v2 SDK's bone list:
// SpineBase is the root; the spine runs SpineBase -> SpineMid -> SpineShoulder -> Neck -> Head;
// each arm hangs from SpineShoulder (Shoulder -> Elbow -> Wrist -> Hand -> HandTip, and
// Wrist -> Thumb); each leg from SpineBase (Hip -> Knee -> Ankle -> Foot).
#pragma once

#include <array>
#include <string_view>

namespace vt::motion {

// Joint names in Kinect v2 JointType order: kKinectJointNames[JointType] is that joint's name.
inline constexpr std::array<std::string_view, 25> kKinectJointNames = {
    "SpineBase",     "SpineMid",    "Neck",      "Head",          "ShoulderLeft",
    "ElbowLeft",     "WristLeft",   "HandLeft",  "ShoulderRight", "ElbowRight",
    "WristRight",    "HandRight",   "HipLeft",   "KneeLeft",      "AnkleLeft",
    "FootLeft",      "HipRight",    "KneeRight", "AnkleRight",    "FootRight",
    "SpineShoulder", "HandTipLeft", "ThumbLeft", "HandTipRight",  "ThumbRight",
};

// The JointType index (0..24) of the joint named `name` (exact, case-sensitive), or -1 if it is
// not a Kinect v2 joint name.
int KinectJointIndex(std::string_view name);

// The name of the parent of joint `name` in the Kinect v2 bone tree; "" for the root (SpineBase)
// and for a name that is not a Kinect v2 joint name.
std::string_view KinectJointParent(std::string_view name);

}  // namespace vt::motion
