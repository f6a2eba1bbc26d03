// How the part proposals move the joints the tracker reports (issue #19; Shotton et al., CVPR
// 2011, section 3.3, joint proposals): the body model's fit is what the tracker follows from
// frame to frame; what it reports leans toward confident proposals nearby, and takes the
// proposal where the two disagree by more than the pull reaches. The tracked pose is not moved.
#pragma once

#include <array>

#include "vision/depth_upper_body.h"
#include "vision/part_proposals.h"

namespace vt::vision {

// A proposal the tracker starts an arm from, pulls it toward, or trusts over the fit, when it is
// at least this confident.
inline constexpr double kMinProposalConfidence = 0.3;
// How far from its fitted joint a proposal pulls it (metres); a proposal farther than this
// disputes the fit.
inline constexpr double kProposalDisputeM = 0.15;

inline bool ProposalConfident(const JointProposal& p) {
  return p.found && p.confidence >= kMinProposalConfidence;
}

// The proposal of joint `k` (0 shoulder, 1 elbow, 2 wrist, 3 hand) of the arm of `shoulder`
// (kUpperShoulderL or kUpperShoulderR).
inline const JointProposal& ArmProposal(const JointProposals& proposals, int shoulder, int k) {
  const int first = shoulder == kUpperShoulderL ? kProposeShoulderLeft : kProposeShoulderRight;
  return proposals[static_cast<size_t>(first + k)];
}

// Whether `proposal` is confident and lies more than kProposalDisputeM from `joint`.
bool ProposalDisputes(const JointProposal& proposal, const Eigen::Vector3d& joint);

// Moves each shoulder, elbow and wrist of `pose` toward its proposal by `pull` times the
// proposal's confidence, where the proposal is confident and within kProposalDisputeM of the
// joint.
void PullTowardProposals(const JointProposals& proposals, double pull, UpperBodyPose* pose);

// Puts each shoulder, elbow and wrist of `pose` that its proposal disputes where the proposal
// is, and its `confidence` (kUpperJoint order) to the proposal's, unless an elbow or wrist
// proposal lies out of the arm's reach of the shoulder (1.2 times the upper arm, or the whole
// arm). Where the fit and a confident proposal are that far apart, the fit mostly explains the
// points with a misplaced arm (lost behind the trunk, in a sleeve's folds, lagging a fast
// movement) while the parts see the joint in this very frame: on the development set the arm
// error fell on both splits (BENCHMARKS.md, fifteenth session). Out of reach, the part is more
// likely on something else: a table top taken for a resting forearm.
void ReplaceDisputedJoints(const JointProposals& proposals, UpperBodyPose* pose,
                           std::array<double, kUpperJointCount>* confidence);

}  // namespace vt::vision
