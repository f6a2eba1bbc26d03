#include "vision/part_proposals.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace vt::vision {
namespace {

using Eigen::Vector3d;

// Per part (ProposalJoint order): the mean shift's bandwidth, the probability below which a
// pixel does not vote, how far the joint lies behind the surface seen (metres), and the surface
// a fully seen part shows (square metres; confidence 1 from there). Bandwidths and thresholds as
// Shotton et al. (section 4.1: 0.065 m, 0.14); the depths are about half a limb's thickness.
struct PartVote {
  double bandwidth_m;
  float min_probability;
  double behind_m;
  double full_area_m2;
};
constexpr std::array<PartVote, kProposalJointCount> kVotes = {{
    {0.065, 0.14f, 0.07, 0.010},    // head
    {0.065, 0.14f, 0.05, 0.005},    // shoulder
    {0.055, 0.14f, 0.035, 0.003},   // elbow
    {0.045, 0.14f, 0.025, 0.0015},  // wrist
    {0.055, 0.14f, 0.02, 0.002},    // hand
    {0.065, 0.14f, 0.05, 0.005},
    {0.055, 0.14f, 0.035, 0.003},
    {0.045, 0.14f, 0.025, 0.0015},
    {0.055, 0.14f, 0.02, 0.002},
}};
constexpr std::array<uint8_t, kProposalJointCount> kParts = {
    kPartHead,          kPartShoulderLeft, kPartElbowLeft,  kPartWristLeft, kPartHandLeft,
    kPartShoulderRight, kPartElbowRight,   kPartWristRight, kPartHandRight};

constexpr int kMeanShiftIterations = 12;
constexpr int kSeeds = 6;
constexpr double kConvergedM = 0.001;

struct Vote {
  Vector3d point;
  double weight;  // probability times area
};

// Kernel-weighted density of `votes` at `x` (Gaussian of bandwidth b).
double Density(const std::vector<Vote>& votes, const Vector3d& x, double b) {
  const double inv = 1.0 / (b * b);
  double sum = 0.0;
  for (const Vote& vote : votes)
    sum += vote.weight * std::exp(-(vote.point - x).squaredNorm() * inv);
  return sum;
}

Vector3d ShiftToMode(const std::vector<Vote>& votes, Vector3d x, double b) {
  const double inv = 1.0 / (b * b);
  for (int it = 0; it < kMeanShiftIterations; ++it) {
    Vector3d sum = Vector3d::Zero();
    double total = 0.0;
    for (const Vote& vote : votes) {
      const double k = vote.weight * std::exp(-(vote.point - x).squaredNorm() * inv);
      sum += k * vote.point;
      total += k;
    }
    if (total <= 0.0) break;
    const Vector3d next = sum / total;
    const bool converged = (next - x).norm() < kConvergedM;
    x = next;
    if (converged) break;
  }
  return x;
}

}  // namespace

ClassifiedPixels ClassifyPersonPixels(const PartForest& forest, const DepthImage& image,
                                      const std::vector<uint8_t>& mask, int stride) {
  ClassifiedPixels out;
  stride = std::max(1, stride);
  const DepthIntrinsics& in = image.intrinsics;
  // A pixel's footprint at 1 m, times the stride's square: the surface one sample stands for.
  const double pixel_m = in.XzFactor() / in.width * stride;
  const double pixel_h_m = in.YzFactor() / in.height * stride;
  for (int v = 0; v < image.height(); v += stride) {
    for (int u = 0; u < image.width(); u += stride) {
      const int i = v * image.width() + u;
      const uint16_t mm = image.depth_mm[static_cast<size_t>(i)];
      if (mm == 0 || mask[static_cast<size_t>(i)] == 0) continue;
      const double z = mm * 0.001;
      out.pixels.push_back(i);
      out.points.push_back(in.Unproject(u, v, z).cast<float>());
      out.areas.push_back(static_cast<float>(pixel_m * pixel_h_m * z * z));
    }
  }
  forest.ClassifyPixels(image, out.pixels, &out.posteriors);
  return out;
}

uint8_t ProposalPart(int joint) { return kParts[static_cast<size_t>(joint)]; }

JointProposals ProposeJoints(const ClassifiedPixels& classified) {
  JointProposals out;
  std::vector<Vote> votes;
  for (int joint = 0; joint < kProposalJointCount; ++joint) {
    const PartVote& rule = kVotes[static_cast<size_t>(joint)];
    const int part = kParts[static_cast<size_t>(joint)];
    votes.clear();
    for (size_t i = 0; i < classified.size(); ++i) {
      const float p = classified.probability(i, part);
      if (p < rule.min_probability) continue;
      votes.push_back({classified.points[i].cast<double>(), p * double{classified.areas[i]}});
    }
    if (votes.empty()) continue;
    // Seeds: the strongest votes, spread out (none within a bandwidth of another).
    std::vector<size_t> order(votes.size());
    std::iota(order.begin(), order.end(), size_t{0});
    std::sort(order.begin(), order.end(),
              [&](size_t a, size_t b) { return votes[a].weight > votes[b].weight; });
    std::vector<Vector3d> seeds;
    for (const size_t i : order) {
      if (static_cast<int>(seeds.size()) == kSeeds) break;
      const bool apart = std::none_of(seeds.begin(), seeds.end(), [&](const Vector3d& s) {
        return (s - votes[i].point).norm() < rule.bandwidth_m;
      });
      if (apart) seeds.push_back(votes[i].point);
    }
    double best_density = -1.0;
    Vector3d best = Vector3d::Zero();
    for (const Vector3d& seed : seeds) {
      const Vector3d mode = ShiftToMode(votes, seed, rule.bandwidth_m);
      const double density = Density(votes, mode, rule.bandwidth_m);
      if (density > best_density) {
        best_density = density;
        best = mode;
      }
    }
    JointProposal& proposal = out[static_cast<size_t>(joint)];
    proposal.found = true;
    // Into the body, along the ray from the sensor through the surface seen.
    proposal.position = best + rule.behind_m * best.normalized();
    proposal.confidence = std::min(1.0, best_density / rule.full_area_m2);
  }
  return out;
}

std::vector<Eigen::Vector3f> UpperBodyPoints(const ClassifiedPixels& classified) {
  std::vector<Eigen::Vector3f> out;
  out.reserve(classified.size());
  for (size_t i = 0; i < classified.size(); ++i) {
    if (classified.upper_body_probability(i) >= 0.5f) out.push_back(classified.points[i]);
  }
  return out;
}

}  // namespace vt::vision
