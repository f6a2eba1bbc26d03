// Pins a posed body (vision/body_pose.h) onto the joints it was posed from: the poser aims each
// bone but keeps the body's own bone lengths, so a body whose arms are shorter than the tracked
// person's ends its hands short of the tracked wrists. For the on-screen avatars (issue #20) the
// body must stand where the skeleton is: the patient's avatar is the patient's tracked frame, and
// the therapist's arrows and highlights sit on the demonstration's joints.
//
// The body is scaled about its SpineBase to the frame's trunk, then each limb bone is turned and
// stretched along itself about its posed head so that the Kinect point it carries lands on the
// observed one (upper arm: elbow, forearm: wrist; thigh: knee, shin: ankle), the bones below it
// following rigidly. The shoulders stay where the poser put them (within a few centimetres). Linear blend skinning then bends the skin smoothly across
// each joint. Pure Eigen on skinning transforms; no GL.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "vision/human_body.h"
#include "vision/kinect_frame.h"

namespace vt::vision {

struct PinLimits {
  // A bone stretches by at most these factors (a tracker's swapped or lost joint must not make
  // a limb a metre long); beyond them the joint is reached as far as they allow.
  double min_stretch = 0.6;
  double max_stretch = 1.6;
  // The whole body's scale to the frame's trunk, clamped to these.
  double min_scale = 0.8;
  double max_scale = 1.25;
};

// Adjusts `skinning` (SkinningTransforms of a pose of `body`, one per joint) so that
// PosedKinectJoints(body, *skinning) meets `frame` at the elbows, wrists, knees and ankles the
// frame has (within the limits). Joints the frame lacks leave their bones as posed.
void PinToJoints(const HumanBody& body, const KinectFrame& frame,
                 std::vector<Eigen::Affine3f>* skinning, const PinLimits& limits = {});

}  // namespace vt::vision
