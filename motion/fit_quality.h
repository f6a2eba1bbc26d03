// How well a fitted clip reproduces the stream it was fitted to: the accuracy figures of the
// foundation issue (bone direction angles, wrist position error) and how much of the wrist error
// comes from the fixed bone lengths alone.
#pragma once

#include <string>
#include <vector>

#include "motion/skeleton_stream.h"
#include "motion/stream_fitting.h"

namespace vt::motion {

// Angle between fitted and observed direction of one bone, over the frames where both of its
// ends were tracked.
struct BoneDirectionError {
  std::string bone;  // "ShoulderLeft-ElbowLeft"
  double mean_deg = 0;
  double max_deg = 0;
  int frames = 0;
};

struct FitQuality {
  // Upper arms and forearms of both sides, where the stream has them.
  std::vector<BoneDirectionError> bones;
  // Mean and maximum distance between fitted and observed wrist (both sides pooled), metres.
  double mean_wrist_error_m = 0;
  double max_wrist_error_m = 0;
  // The mean wrist error that the sensor's frame-to-frame arm bone length changes alone cause:
  // an arm hung from the observed shoulder along the observed directions with the fitted
  // (median) lengths. The fit spreads this over the arm's joints (stream_fitting.h).
  double mean_wrist_error_from_arm_lengths_m = 0;
  // Mean distance between fitted and observed shoulder (both sides pooled), metres.
  double mean_shoulder_error_m = 0;
  int wrist_samples = 0;
  // Mean of the bones' mean angles, degrees.
  double MeanBoneAngleDeg() const;
};

// Compares `fit` (as returned by FitSkeletonToStream(stream)) with `stream`.
FitQuality MeasureFitQuality(const SkeletonStream& stream, const FittedStream& fit);

}  // namespace vt::motion
