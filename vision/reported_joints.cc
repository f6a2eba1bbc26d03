#include "vision/reported_joints.h"

#include <algorithm>

namespace vt::vision {
namespace {

// Whether the proposal `p` for joint `k` (1 elbow, 2 wrist) of the arm of `shoulder` lies within
// the arm's reach of `pose`'s shoulder: no farther than kReachMargin times the upper arm (elbow)
// or the whole arm (wrist). The margin covers the lengths the fit has learnt and the shoulder's
// own error; beyond it the part is on something else (a table top taken for a forearm).
bool WithinReach(const UpperBodyPose& pose, int shoulder, int k, const JointProposal& p) {
  constexpr double kReachMargin = 1.2;
  const UpperBodyLengths& len = pose.lengths;
  const double reach = k == 1 ? len.upper_arm_m : len.upper_arm_m + len.forearm_m;
  return (p.position - pose.joints[static_cast<size_t>(shoulder)]).norm() <= kReachMargin * reach;
}

}  // namespace

bool ProposalDisputes(const JointProposal& proposal, const Eigen::Vector3d& joint) {
  return ProposalConfident(proposal) && (proposal.position - joint).norm() > kProposalDisputeM;
}

void PullTowardProposals(const JointProposals& proposals, double pull, UpperBodyPose* pose) {
  for (const int shoulder : {kUpperShoulderL, kUpperShoulderR}) {
    for (int k = 0; k < 3; ++k) {
      const JointProposal& p = ArmProposal(proposals, shoulder, k);
      Eigen::Vector3d& joint = pose->joints[static_cast<size_t>(shoulder + k)];
      if (!ProposalConfident(p) || (p.position - joint).norm() > kProposalDisputeM) continue;
      joint += pull * p.confidence * (p.position - joint);
    }
  }
}

void ReplaceDisputedJoints(const JointProposals& proposals, UpperBodyPose* pose,
                           std::array<double, kUpperJointCount>* confidence) {
  for (const int shoulder : {kUpperShoulderL, kUpperShoulderR}) {
    for (int k = 0; k < 3; ++k) {
      const JointProposal& p = ArmProposal(proposals, shoulder, k);
      const auto joint = static_cast<size_t>(shoulder + k);
      if (!ProposalDisputes(p, pose->joints[joint])) continue;
      if (k > 0 && !WithinReach(*pose, shoulder, k, p)) continue;
      pose->joints[joint] = p.position;
      (*confidence)[joint] = std::min(1.0, p.confidence);
    }
  }
}

}  // namespace vt::vision
