// The ground-truth body part of every pixel of a depth-world frame (issue #19): what the part
// classifier (vision/part_forest.h) is trained on. The rig joint each body pixel hangs on says
// which limb it is (head, neck, trunk, an arm's upper arm, forearm or hand, a leg), and the
// frame's true Kinect joints cut the joint parts out of it: the pixels within a few centimetres
// of a shoulder, elbow or wrist are that joint's part, as Shotton et al. (CVPR 2011, section 2.1)
// place parts around the joints whose positions they are to give.
#pragma once

#include <cstdint>
#include <vector>

#include "vision/body_parts.h"
#include "vision/human_body.h"
#include "vision/ideal_depth.h"
#include "vision/kinect_frame.h"

namespace vt::vision {

// Which limb each joint of `body`'s rig belongs to, as the part its pixels take before the joint
// parts are cut out (upper arm, forearm, hand; torso; head; neck; legs). Index = rig joint.
std::vector<uint8_t> RigLimbParts(const HumanBody& body);

// The radius of each joint part, metres: a pixel of the limb (or trunk, for the shoulder) whose
// point lies within it of the true joint takes the joint's part.
inline constexpr double kShoulderPartRadiusM = 0.08;
inline constexpr double kElbowPartRadiusM = 0.07;
inline constexpr double kWristPartRadiusM = 0.05;

// The part of every pixel of `ideal` (its layout): person pixels by `rig_limbs` (RigLimbParts
// of the body that was drawn, indexed by ideal.part) and `truth` (the frame's Kinect joints in
// the sensor frame); another person's pixels kPartOtherPerson, furniture kPartFurniture,
// everything else, holes included, kPartBackground.
std::vector<uint8_t> BodyPartLabels(const IdealDepth& ideal, const std::vector<uint8_t>& rig_limbs,
                                    const KinectFrame& truth);

}  // namespace vt::vision
