// Upper-body tracking from depth alone: depth frame in, Kinect v2-named joints out. Pure code
// (Eigen), no vendor library; the appliance cannot ship NiTE.
//
// Method (why this one): of what is published on depth-only body tracking,
// - per-pixel random forests (Shotton et al., CVPR 2011, the Kinect SDK) detect the parts in
//   every frame with no previous pose, but Shotton's needed hundreds of thousands of labelled
//   images; ours (vision/part_forest.h, DepthTrackerOptions::parts) is trained on the depth
//   world's few thousand, so it starts, pulls and re-places the fit below rather than replacing it;
// - geodesic extrema (Plagemann et al., ICRA 2010; Baak et al., ICCV 2011) find head and hands
//   cheaply but do not by themselves give elbows and shoulders;
// - articulated ICP / model fitting (Ganapathi et al., ECCV 2012; Grest et al. 2005) fits a
//   kinematic body to the point cloud from the previous pose: accurate, cheap per frame, and it
//   needs only a body model, but it must be (re)initialised and it follows slowly.
// So, per frame: segmentation (vision/depth_segmentation.h); when lost, the trunk detected afresh
// (vision/depth_upper_body_detection.h); a point-to-capsule ICP of the whole body from the
// previous pose (vision/depth_upper_body_fit.h); then each arm refitted from several hypotheses
// (where ICP left it, where its motion carries it, at rest, and toward each candidate for its
// hand: the geodesic and straight-line extrema of its region and its point nearest the sensor,
// with the elbow straight or bent) and the best kept by the points it explains and the free
// space it respects; a One Euro filter on the output (vision/depth_joint_filter.h) and a
// confidence per joint from the points that support its segments.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "motion/skeleton_stream.h"
#include "vision/depth_image.h"
#include "vision/depth_joint_filter.h"
#include "vision/depth_segmentation.h"
#include "vision/depth_upper_body.h"
#include "vision/depth_upper_body_fit.h"
#include "vision/part_forest.h"
#include "vision/part_proposals.h"

namespace vt::vision {

// The joints the tracker outputs, in this order (Kinect v2 names).
inline constexpr std::array<const char*, 11> kDepthTrackerJoints = {
    "SpineBase", "SpineMid",  "SpineShoulder", "Neck",       "Head",      "ShoulderLeft",
    "ElbowLeft", "WristLeft", "ShoulderRight", "ElbowRight", "WristRight"};

struct DepthTrackerOptions {
  SegmentationOptions segmentation;
  // ICP iterations per frame for the whole body (>= 1).
  int iterations = 6;
  // Points farther than this from every body segment (metres) are ignored as not modelled
  // (legs, a chair, noise).
  double outlier_distance_m = 0.10;
  // The fit is lost, and the next frame re-initialised, when fewer than this fraction of the
  // person's points lie within 3 cm of the body model.
  double min_inlier_fraction = 0.45;
  // The output filter (One Euro); filter.min_cutoff_hz <= 0 disables filtering.
  OneEuroOptions filter;
  // The body-part classifier (vision/part_forest.h, classes of vision/body_parts.h), or null for
  // the model fit alone. With it, every frame's person pixels are classified: the fit sees only
  // those on the upper body (not legs, chair or another person), and each arm is also started
  // from the joints the parts propose (vision/part_proposals.h), which need no previous pose.
  std::shared_ptr<const PartForest> parts;
  // With `parts`: how far, in [0, 1] times a proposal's confidence, each reported shoulder, elbow
  // and wrist moves from the fitted model toward its proposal within kProposalDisputeM; one
  // farther than that is reported where its proposal is (vision/reported_joints.h; 0: the fit as
  // it is).
  double proposal_pull = 0.5;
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

  // Fits the body to an already segmented cloud (metres, sensor frame) taken at `timestamp_us`
  // (microseconds; 0 for frames 1/30 s apart); Track's second half, without the free-space check
  // that needs the image.
  DepthTrackedBody TrackCloud(const std::vector<Eigen::Vector3f>& cloud, uint64_t timestamp_us = 0);

  // Forgets the previous pose: the next frame is detected afresh.
  void Reset();

  // The joint names as strings, in output order.
  static std::vector<std::string> JointNames();

 private:
  // `proposals` null when there is no part classifier.
  DepthTrackedBody TrackEvidence(const DepthEvidence& evidence, const JointProposals* proposals,
                                 uint64_t timestamp_us);

  DepthTrackerOptions options_;
  bool locked_ = false;
  int frames_locked_ = 0;
  UpperBodyPose pose_;
  // The fitted pose of the frame before, for the constant-velocity arm hypothesis.
  UpperBodyPose previous_pose_;
  OneEuroPointFilter filter_;
  uint64_t last_timestamp_us_ = 0;
};

// A joint less confident than this is reported untracked (an empty CSV field, an untracked flag
// from the body source), so the compliance metrics do not judge it.
inline constexpr double kMinReportedConfidence = 0.2;

// Whether joint `j` (kDepthTrackerJoints order) of `body` is reported: the body tracked and the
// joint at least kMinReportedConfidence.
inline bool JointReported(const DepthTrackedBody& body, size_t j) {
  return body.tracked && body.confidence[j] >= kMinReportedConfidence;
}

// Appends `body` to `stream` (whose joint_names are DepthTracker::JointNames()) as its frame at
// `time_s`: the one place a tracked body becomes a skeleton-stream frame (`track`,
// `eval-tracker`). A joint is marked tracked when JointReported.
void AppendTrackedFrame(const DepthTrackedBody& body, double time_s,
                        motion::SkeletonStream* stream);

}  // namespace vt::vision
