// Training images for the part classifier (vision/part_forest.h) from the depth world (issue
// #19): every few frames of a world, the sensor's depth with the true part of each pixel
// (vision/body_part_labels.h) where the tracker would classify it, and the same frame mirrored.
#pragma once

#include <vector>

#include "vision/depth_segmentation.h"
#include "vision/depth_world.h"
#include "vision/part_forest.h"

namespace vt::vision {

struct PartTrainingOptions {
  // Every frame_step-th frame of a world becomes a training image (>= 1): neighbouring frames at
  // 30 Hz differ little, and the set's size is the training's cost.
  int frame_step = 3;
  // Also the frame mirrored left to right with its sides swapped, which doubles the poses and
  // gives each arm the other's movements (the recordings exercise mostly one arm).
  bool mirror = true;
  // At most this many of the world's frames are rendered (0: all).
  int max_frames = 0;
  // The segmentation the tracker runs (depth_tracker.h), whose mask says which pixels it would
  // classify.
  SegmentationOptions segmentation;
};

// The labelled pixels of one frame: every reading from the segmentation's nearest depth out to
// kPartSearchMaxDepthM, and whatever else the tracker's segmentation gives as the person or the
// true person covers (what the segmentation missed must be learnt as the person too); every
// other pixel is kUnlabelledPixel. The balanced sampling (vision/part_forest.h) keeps the room's
// many pixels from drowning the person's.
PartTrainingImage LabelledFrame(const DepthImage& depth, const IdealDepth& ideal,
                                const std::vector<uint8_t>& rig_limbs, const KinectFrame& truth,
                                const SegmentationOptions& segmentation);

// `image` mirrored left to right, its labels through MirroredBodyPart.
PartTrainingImage Mirrored(const PartTrainingImage& image);

// Renders `world` from its first frame and appends the training images of every frame_step-th
// frame (and their mirrors) to `out`; returns how many were appended.
int AppendPartTrainingImages(DepthWorld* world, const PartTrainingOptions& options,
                             std::vector<PartTrainingImage>* out);

}  // namespace vt::vision
