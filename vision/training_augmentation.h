// What the depth world adds to a recording only when it makes training images for the part
// classifier (issue #19; daemon/cli/train_parts_command.cc): poses the few training subjects
// never held, and things held in front of the body. Evaluation worlds never get them, so a
// validation row renders the same frames with or without this file.
//
// Why: Shotton et al. (CVPR 2011, section 2) learn from hundreds of thousands of poses; the
// development set trains on two subjects, so the forest learns their movements rather than
// arms. And nothing in the training worlds ever stood between the sensor and the patient, so the
// forest took a board in front of the body for a torso (BENCHMARKS.md, "Recovery,
// demonstrations, real frames").
#pragma once

#include <optional>
#include <random>
#include <vector>

#include "vision/kinect_frame.h"
#include "vision/recording_world.h"
#include "vision/triangle_mesh.h"

namespace vt::vision {

struct TrainingAugmentation {
  // Each arm is turned about its shoulder by up to this much, and the forearm about the elbow by
  // up to 0.6 of it, along slow smooth curves of the recording's time (radians; 0: off).
  double arm_jitter_rad = 0.0;
  // Boards and panels held in front of the body for 0.4-1.5 s at a time, in about a quarter of
  // the frames, labelled as furniture.
  bool occluders = false;
  // In half the worlds whose recording moves one arm, the other rests across the front of the
  // body, the hand on the belly (RestIdleArm).
  bool rest_arm = false;
};

// A seed for the augmentation's own draws, so that turning it on changes nothing else a world's
// seed draws (body, clothes, room, placement, walker, noise).
inline uint32_t AugmentationSeed(uint32_t world_seed) { return world_seed ^ 0x5bd1e995u; }

// Turns each arm of every frame of `world` (the room's frame: y up, the person facing +Z) as
// TrainingAugmentation::arm_jitter_rad says. Abduction only away from the trunk, so the arm
// does not pass into it; the elbow's bend stays between straight and 140 degrees.
void JitterArms(double max_rad, std::mt19937* rng, WorldRecording* world);

// Where a patient keeps the arm that is not exercising: often not hanging but across the front of
// the body, the hand on the belly or the other side's hip, as UI-PRMD's subject holds the left arm
// through the shoulder extension; the training subjects never do (BENCHMARKS.md, "the tracker's
// error, row by row"). When one wrist of `world` travels at least half a metre about its
// shoulder and twice as far as the other, a draw of one in two rests the other arm so for the whole
// recording: the upper arm 10-35 degrees forward and 0-15 inward of hanging, the forearm toward a
// point 15-25 cm in front of SpineMid and 0-15 cm past the midline, swaying slowly by a few
// degrees. Returns whether it did (in the room's frame, y up, the person facing +Z).
bool RestIdleArm(std::mt19937* rng, WorldRecording* world);

// One board held in front of the body for a while.
struct OccluderPass {
  double start_s = 0.0, end_s = 0.0;
  int joint = 0;  // the Kinect joint it hides
  double width_m = 0.3, height_m = 0.4;
  double gap_m = 0.3;                     // from the joint toward the sensor
  double offset_u = 0.0, offset_v = 0.0;  // its centre off the joint's ray, in board sizes
  double roll_rad = 0.0;
  float albedo = 0.5f;
  bool Contains(double t_s) const { return t_s >= start_s && t_s < end_s; }
};

// Passes for a recording lasting `duration_s`, covering about a quarter of it.
std::vector<OccluderPass> RandomOccluderPasses(double duration_s, std::mt19937* rng);

// The board of `pass` in the sensor frame, facing the sensor, for the frame whose true joints
// (sensor frame) are `truth`; nullopt when the joint is missing or the board would sit closer
// than 0.4 m to the sensor.
std::optional<TriangleMesh> OccluderMesh(const OccluderPass& pass, const KinectFrame& truth);

}  // namespace vt::vision
