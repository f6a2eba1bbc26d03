// Upper-body tracking from depth alone: depth frame in, Kinect v2-named joints out. Pure code
// (Eigen), no vendor library; the appliance cannot ship NiTE.
//
// Method (why this one): of what is published on depth-only body tracking,
// - per-pixel random forests (Shotton et al., CVPR 2011, the Kinect SDK) need hundreds of
//   thousands of labelled training images and a GPU-class budget to train: not something this
//   project can build or verify;
// - geodesic extrema (Plagemann et al., ICRA 2010; Baak et al., ICCV 2011) find head and hands
//   cheaply but do not by themselves give elbows and shoulders;
// - articulated ICP / model fitting (Ganapathi et al., ECCV 2012; Grest et al. 2005) fits a
//   kinematic body to the point cloud from the previous pose: accurate, cheap per frame, and it
//   needs only a body model, but it must be (re)initialised.
// So: segmentation (depth range, floor plane, connected region), then an articulated fit of a
// capsule body (motion/depth_body_model.h, the same shapes the synthesis renders: torso, girdle,
// neck, head, upper arms, forearms, hands) by ICP with bone-length constraints, started from the
// previous pose; when lost it is re-initialised by a detector in the geodesic-extrema spirit
// (head at the top of the body's central column, shoulders from the head, each hand at the
// point of its side farthest from the shoulder). A light exponential filter smooths the output
// and every joint gets a confidence from how many points support its segments.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "motion/depth_image.h"
#include "motion/depth_segmentation.h"

namespace vt::motion {

// The joints the tracker outputs, in this order (Kinect v2 names).
inline constexpr std::array<const char*, 11> kDepthTrackerJoints = {
    "SpineBase", "SpineMid",  "SpineShoulder", "Neck",       "Head",      "ShoulderLeft",
    "ElbowLeft", "WristLeft", "ShoulderRight", "ElbowRight", "WristRight"};

struct DepthTrackerOptions {
  SegmentationOptions segmentation;
  // ICP iterations per frame (>= 1).
  int iterations = 8;
  // Points farther than this from every body segment (metres) are ignored as not modelled
  // (legs, a chair, noise).
  double outlier_distance_m = 0.10;
  // The fit is lost, and the next frame re-initialised, when fewer than this fraction of the
  // person's points lie within 3 cm of the body model.
  double min_inlier_fraction = 0.55;
  // Weight of the new fit in the output filter, in (0, 1]; 1 disables filtering.
  double filter_alpha = 0.7;
};

// One tracked frame.
struct DepthTrackedBody {
  // Whether a person was found and the body fitted; when false the positions are meaningless.
  bool tracked = false;
  // True on the frame where the body was (re)initialised by the detector.
  bool reinitialised = false;
  // kDepthTrackerJoints order; metres, sensor frame.
  std::array<Eigen::Vector3d, kDepthTrackerJoints.size()> positions{};
  // Per joint, in [0, 1]: how well the depth supports it (0 unsupported, 1 fully).
  std::array<double, kDepthTrackerJoints.size()> confidence{};
  // Fraction of the person's points within 3 cm of the fitted model, in [0, 1].
  double inlier_fraction = 0.0;
};

// Tracks one person over a sequence of depth frames. Keeps the previous pose between calls;
// not thread-safe.
class DepthTracker {
 public:
  explicit DepthTracker(DepthTrackerOptions options = {});

  // Segments `image`, fits the body and returns it. Frames must come in time order; a frame
  // with nobody in view returns tracked = false and the next person is detected afresh.
  DepthTrackedBody Track(const DepthImage& image);

  // Fits the body to an already segmented cloud (metres, sensor frame); Track's second half.
  DepthTrackedBody TrackCloud(const std::vector<Eigen::Vector3f>& cloud);

  // Forgets the previous pose: the next frame is detected afresh.
  void Reset();

  // The joint names as strings, in output order.
  static std::vector<std::string> JointNames();

 private:
  // Internal joints: the fitted ones.
  enum Joint {
    kBase,
    kTop,
    kHead,
    kShoulderL,
    kElbowL,
    kWristL,
    kShoulderR,
    kElbowR,
    kWristR,
    kJointCount
  };
  bool Detect(const std::vector<Eigen::Vector3f>& cloud);
  // Places each arm from the current shoulders toward its extremity in `cloud`.
  void DetectArms(const std::vector<Eigen::Vector3f>& cloud);
  void Fit(const std::vector<Eigen::Vector3f>& cloud, DepthTrackedBody* out);
  void EnforceLengths();
  // Moves the segment lengths toward those of the current fit (within adult ranges).
  void AdaptLengths();

  DepthTrackerOptions options_;
  bool locked_ = false;
  int frames_locked_ = 0;
  std::array<Eigen::Vector3d, kJointCount> joints_{};
  // Segment lengths, metres: spine (base to top), shoulder centre to top, top to head, centre to
  // each shoulder,
  // upper arm,
  // forearm. Start at adult averages and adapt to the person while tracked.
  double spine_m_ = 0.50, top_offset_m_ = 0.04, head_m_ = 0.15, shoulder_m_ = 0.17,
         upper_arm_m_ = 0.26, forearm_m_ = 0.24;
  bool have_output_ = false;
  std::array<Eigen::Vector3d, kDepthTrackerJoints.size()> filtered_{};
};

}  // namespace vt::motion
