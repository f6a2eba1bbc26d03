#include "vision/depth_tracker.h"

#include <algorithm>
#include <cmath>

#include "vision/depth_upper_body_detection.h"
#include "vision/reported_joints.h"

namespace vt::vision {
namespace {

// Frames after a (re)lock during which the segment lengths adapt quickly to the person.
constexpr int kSettleFrames = 30;
// Final whole-body ICP iterations after the arms were refitted, so that trunk and arms agree.
constexpr int kPolishIterations = 2;
// Points needed on a segment for it to count as fully supported (confidence 1), per segment,
// at a 2-pixel cloud stride of a 320x240 frame.
constexpr double kFullSupportPoints = 25.0;
// Frame interval assumed when timestamps are missing or not increasing, seconds (30 fps).
constexpr double kDefaultFrameS = 1.0 / 30.0;

// The arm hypotheses the part proposals give for the arm of `shoulder`: elbow and wrist where
// both were proposed, and the arm reaching for the proposed hand, straight or bent
// (ArmHypothesesFromHand). A pair both confident goes first, so the fit keeps it unless tracking
// explains the points clearly better (FitArm's switch margin).
void AddProposedArms(const JointProposals& proposals, int shoulder, const UpperBodyPose& pose,
                     std::vector<ArmHypothesis>* hypotheses) {
  const JointProposal& elbow = ArmProposal(proposals, shoulder, 1);
  const JointProposal& wrist = ArmProposal(proposals, shoulder, 2);
  if (ProposalConfident(elbow) && ProposalConfident(wrist)) {
    hypotheses->insert(hypotheses->begin(), {elbow.position, wrist.position});
  }
  const JointProposal& hand = ArmProposal(proposals, shoulder, 3);
  if (ProposalConfident(hand)) {
    const auto reaching = ArmHypothesesFromHand(pose, shoulder, hand.position);
    hypotheses->insert(hypotheses->end(), reaching.begin() + 1, reaching.end());
  }
}

// The upper body placed from the part proposals, with no previous pose: shoulders where proposed,
// the spine up from their centre toward the proposed head, the arms through their proposed
// elbows and wrists (hanging where not proposed), then the model's lengths and limits
// (EnforceUpperBodyConstraints). False unless the head and both shoulders were proposed
// confidently; the shape-based detector (DetectTrunk) then has its turn.
bool PlaceFromProposals(const JointProposals& proposals, UpperBodyPose* pose) {
  auto confident = [&](int joint) {
    return ProposalConfident(proposals[static_cast<size_t>(joint)]);
  };
  if (!confident(kProposeHead) || !confident(kProposeShoulderLeft) ||
      !confident(kProposeShoulderRight)) {
    return false;
  }
  const Eigen::Vector3d left = proposals[kProposeShoulderLeft].position;
  const Eigen::Vector3d right = proposals[kProposeShoulderRight].position;
  const Eigen::Vector3d head = proposals[kProposeHead].position;
  const Eigen::Vector3d centre = 0.5 * (left + right);
  const Eigen::Vector3d across = Normalised(right - left, Eigen::Vector3d::UnitX());
  const Eigen::Vector3d to_head = head - centre;
  const Eigen::Vector3d up =
      Normalised(to_head - to_head.dot(across) * across, Eigen::Vector3d::UnitY());
  const UpperBodyLengths& len = pose->lengths;
  auto& j = pose->joints;
  j[kUpperShoulderL] = left;
  j[kUpperShoulderR] = right;
  j[kUpperTop] = centre + len.top_offset_m * up;
  j[kUpperBase] = j[kUpperTop] - len.spine_m * up;
  j[kUpperHead] = j[kUpperTop] + len.head_m * Normalised(head - j[kUpperTop], up);
  for (const int shoulder : {kUpperShoulderL, kUpperShoulderR}) {
    const JointProposal& proposed_elbow = ArmProposal(proposals, shoulder, 1);
    const JointProposal& proposed_wrist = ArmProposal(proposals, shoulder, 2);
    const auto s = static_cast<size_t>(shoulder);
    const auto elbow = static_cast<size_t>(ElbowOf(shoulder));
    const auto wrist = static_cast<size_t>(WristOf(shoulder));
    j[elbow] =
        ProposalConfident(proposed_elbow) ? proposed_elbow.position : j[s] - len.upper_arm_m * up;
    j[wrist] =
        ProposalConfident(proposed_wrist) ? proposed_wrist.position : j[elbow] - len.forearm_m * up;
  }
  EnforceUpperBodyConstraints(pose);
  return true;
}

// Whether the fitted trunk has lost the person the parts see: the head and both shoulders are
// proposed confidently and each lies more than kTrunkLostM from the fitted joint. ICP from such a
// pose drags back a few centimetres a frame (after an arm was hidden behind something, or the fit
// slid onto a bystander), while the proposals need no previous pose (issue #19, "Recovery").
bool TrunkFarFromProposals(const JointProposals& proposals, const UpperBodyPose& pose) {
  constexpr double kTrunkLostM = 0.15;
  const std::pair<int, int> joints[] = {{kProposeHead, kUpperHead},
                                        {kProposeShoulderLeft, kUpperShoulderL},
                                        {kProposeShoulderRight, kUpperShoulderR}};
  for (const auto& [proposed, fitted] : joints) {
    const JointProposal& p = proposals[static_cast<size_t>(proposed)];
    if (!ProposalConfident(p)) return false;
    if ((p.position - pose.joints[static_cast<size_t>(fitted)]).norm() <= kTrunkLostM) return false;
  }
  return true;
}

}  // namespace

DepthTracker::DepthTracker(DepthTrackerOptions options)
    : options_(options), filter_(static_cast<int>(kDepthTrackerJoints.size()), options.filter) {}

void DepthTracker::Reset() {
  locked_ = false;
  frames_locked_ = 0;
  // The segment lengths stay: the person who comes back is most likely the one who left.
  // fill(), not `= {}`: GCC 12 with the sanitizers warns of an uninitialised temporary there.
  pose_.joints.fill(Eigen::Vector3d::Zero());
  filter_.Reset();
}

std::vector<std::string> DepthTracker::JointNames() {
  return {kDepthTrackerJoints.begin(), kDepthTrackerJoints.end()};
}

DepthTrackedBody DepthTracker::Track(const DepthImage& image) {
  SegmentationOptions seg = options_.segmentation;
  if (options_.parts) {
    // The classifier tells a wall from a person, so the range may reach as far as a seated
    // patient sits from the sensor (the depth world places people up to 3.4 m away).
    seg.max_depth_m = std::max(seg.max_depth_m, kPartSearchMaxDepthM);
  }
  // About the same number of points at any resolution: the fit's cost follows the cloud.
  seg.cloud_stride = std::max(1, seg.cloud_stride * image.width() / 320);
  PersonRegionScore upper_body_mass;
  std::vector<float> posteriors;
  if (options_.parts) {
    upper_body_mass = [&](const std::vector<int>& sample) {
      options_.parts->ClassifyPixels(image, sample, &posteriors);
      double mass = 0.0;
      for (size_t i = 0; i < sample.size(); ++i) {
        mass += UpperBodyProbability(&posteriors[i * kBodyPartClassCount]);
      }
      return mass;
    };
  }
  const PersonSegment person = SegmentPerson(image, seg, upper_body_mass);
  if (!person.found) {
    Reset();
    return {};
  }
  if (!options_.parts) {
    return TrackEvidence({&person.cloud, &image, &person.mask}, nullptr, image.timestamp_us);
  }
  const ClassifiedPixels classified =
      ClassifyPersonPixels(*options_.parts, image, person.mask, seg.cloud_stride);
  const std::vector<Eigen::Vector3f> upper_body = UpperBodyPoints(classified);
  // As few upper-body points as a small region has: nobody the model could be fitted to.
  const size_t min_points = static_cast<size_t>(seg.min_person_pixels / 4);
  if (upper_body.size() < min_points) {
    Reset();
    return {};
  }
  const JointProposals proposals = ProposeJoints(classified);
  return TrackEvidence({&upper_body, &image, &person.mask}, &proposals, image.timestamp_us);
}

DepthTrackedBody DepthTracker::TrackCloud(const std::vector<Eigen::Vector3f>& cloud,
                                          uint64_t timestamp_us) {
  return TrackEvidence({&cloud, nullptr, nullptr}, nullptr, timestamp_us);
}

DepthTrackedBody DepthTracker::TrackEvidence(const DepthEvidence& evidence,
                                             const JointProposals* proposals,
                                             uint64_t timestamp_us) {
  DepthTrackedBody out;
  const std::vector<Eigen::Vector3f>& cloud = *evidence.cloud;
  if (!locked_) {
    const bool from_parts = proposals && PlaceFromProposals(*proposals, &pose_);
    if (!from_parts && !DetectTrunk(cloud, &pose_)) {
      Reset();
      return out;
    }
    previous_pose_ = pose_;
    out.reinitialised = true;
  } else if (proposals && TrunkFarFromProposals(*proposals, pose_) &&
             PlaceFromProposals(*proposals, &pose_)) {
    // Placed afresh where the parts see the person; the lengths learnt so far stay.
    previous_pose_ = pose_;
    out.reinitialised = true;
  }
  UpperBodyFitOptions fit;
  fit.iterations = options_.iterations;
  fit.outlier_distance_m = options_.outlier_distance_m;
  // Fast while a new lock settles, slow afterwards so that one bad frame cannot reshape the body.
  fit.length_rate = frames_locked_ < kSettleFrames ? 0.1 : 0.02;
  UpperBodyFitReport report;
  FitUpperBody(evidence, fit, &pose_, &report);
  // Each arm from several starting points: ICP alone follows an arm only a few centimetres a
  // frame, while these arms move up to 15 cm a frame (the recordings in ../shared/data).
  for (const int shoulder : {kUpperShoulderL, kUpperShoulderR}) {
    const auto elbow = static_cast<size_t>(ElbowOf(shoulder));
    const auto wrist = static_cast<size_t>(WristOf(shoulder));
    std::vector<ArmHypothesis> hypotheses = {{pose_.joints[elbow], pose_.joints[wrist]}};
    if (!out.reinitialised) {
      // Constant velocity of the elbow and wrist relative to the shoulder.
      const auto s = static_cast<size_t>(shoulder);
      const Eigen::Vector3d shift = pose_.joints[s] - previous_pose_.joints[s];
      hypotheses.push_back({2.0 * pose_.joints[elbow] - previous_pose_.joints[elbow] + shift,
                            2.0 * pose_.joints[wrist] - previous_pose_.joints[wrist] + shift});
    }
    const auto at_rest = ArmHypothesesFromHand(pose_, shoulder, std::nullopt);
    hypotheses.insert(hypotheses.end(), at_rest.begin(), at_rest.end());
    if (proposals) AddProposedArms(*proposals, shoulder, pose_, &hypotheses);
    for (const Eigen::Vector3d& hand : FindHandCandidates(cloud, pose_, shoulder)) {
      const auto from_hand = ArmHypothesesFromHand(pose_, shoulder, hand);
      hypotheses.insert(hypotheses.end(), from_hand.begin() + 1, from_hand.end());  // Not rest.
    }
    FitArm(evidence, shoulder, hypotheses, &pose_);
  }
  SettleShouldersInSilhouette(evidence, &pose_);
  fit.iterations = kPolishIterations;
  FitUpperBody(evidence, fit, &pose_, &report);
  out.inlier_fraction = report.inlier_fraction;
  if (out.inlier_fraction < options_.min_inlier_fraction) {
    // A bad fit is not reported; the detector starts over on the next frame.
    Reset();
    out.tracked = false;
    return out;
  }
  previous_pose_ = pose_;
  // Confidence per internal joint: the support of the segments it ends.
  std::array<double, kUpperJointCount> conf{};
  for (size_t s = 0; s < kUpperSegmentJoints.size(); ++s) {
    const double c = std::min(1.0, report.support[s] / kFullSupportPoints);
    for (const int joint : kUpperSegmentJoints[s]) {
      conf[static_cast<size_t>(joint)] = std::max(conf[static_cast<size_t>(joint)], c);
    }
  }
  // The output leans toward confident proposals: the capsules' fixed radii pull a fitted joint
  // toward the middle of a loose sleeve, where the classifier sees the joint itself.
  UpperBodyPose reported = pose_;
  if (proposals && options_.proposal_pull > 0.0) {
    PullTowardProposals(*proposals, options_.proposal_pull, &reported);
    ReplaceDisputedJoints(*proposals, &reported, &conf);
  }
  const auto& j = reported.joints;
  const Eigen::Vector3d neck = j[kUpperTop] + 0.3 * (j[kUpperHead] - j[kUpperTop]);
  out.positions = {j[kUpperBase],      0.5 * (j[kUpperBase] + j[kUpperTop]),
                   j[kUpperTop],       neck,
                   j[kUpperHead],      j[kUpperShoulderL],
                   j[kUpperElbowL],    j[kUpperWristL],
                   j[kUpperShoulderR], j[kUpperElbowR],
                   j[kUpperWristR]};
  out.confidence = {conf[kUpperBase],      std::min(conf[kUpperBase], conf[kUpperTop]),
                    conf[kUpperTop],       std::min(conf[kUpperTop], conf[kUpperHead]),
                    conf[kUpperHead],      conf[kUpperShoulderL],
                    conf[kUpperElbowL],    conf[kUpperWristL],
                    conf[kUpperShoulderR], conf[kUpperElbowR],
                    conf[kUpperWristR]};
  if (options_.filter.min_cutoff_hz > 0.0) {
    double dt = kDefaultFrameS;
    if (locked_ && timestamp_us > last_timestamp_us_ &&
        timestamp_us - last_timestamp_us_ < 1000000) {
      dt = static_cast<double>(timestamp_us - last_timestamp_us_) / 1e6;
    }
    filter_.Filter(dt, out.positions.data());
  }
  last_timestamp_us_ = timestamp_us;
  locked_ = true;
  ++frames_locked_;
  out.tracked = true;
  return out;
}

void AppendTrackedFrame(const DepthTrackedBody& body, double time_s,
                        motion::SkeletonStream* stream) {
  const std::vector<Eigen::Vector3d> positions(body.positions.begin(), body.positions.end());
  std::vector<uint8_t> tracked(body.positions.size());
  for (size_t j = 0; j < tracked.size(); ++j) tracked[j] = JointReported(body, j) ? 1 : 0;
  stream->AppendFrame(time_s, positions, tracked);
}

}  // namespace vt::vision
