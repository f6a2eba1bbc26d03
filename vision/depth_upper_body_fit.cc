#include "vision/depth_upper_body_fit.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace vt::vision {
namespace {

// Points of the arm that the rest of the model explains better than this (metres) are not the
// arm's: they neither pull it nor count in its score.
constexpr double kExplainedM = 0.015;
// A point's unexplained distance is capped here (metres): one point far from everything is
// noise, not evidence of where the arm is.
constexpr double kScoreCapM = 0.05;
// Cost (metres of unexplained points) of one model sample seen in front of the background.
constexpr double kFreeSpacePenaltyM = 0.3;
// Half-width (pixels) of the window a model sample is checked against.
constexpr int kFreeSpaceWindow = 2;
// The leg region (LegRegion): from this far below SpineBase, this far either side of the spine
// (metres; the hips' width plus a thigh's radius).
constexpr double kLegTopBelowBaseM = 0.05;
constexpr double kLegHalfWidthM = 0.16;
// Arm ICP iterations per hypothesis.
constexpr int kArmIterations = 5;

// Distance of `p` to the capsule's surface (unsigned: inside counts as much as outside), with
// the closest axis point's parameter t.
double SurfaceDistance(const Capsule& c, const Eigen::Vector3d& p, double* t) {
  *t = ClosestSegmentParameter(c.a, c.b, p);
  return std::abs((p - (c.a + *t * (c.b - c.a))).norm() - c.radius);
}

// Where the axis point `axis` of a capsule of `radius` should be for `p` to lie on its surface:
// the surface normal at p turned toward the sensor, since only the front of a body is seen.
Eigen::Vector3d AxisResidual(const Eigen::Vector3d& p, const Eigen::Vector3d& axis, double radius) {
  const Eigen::Vector3d view = Normalised(p, Eigen::Vector3d::UnitZ());
  Eigen::Vector3d n = Normalised(p - axis, -view);
  if (n.dot(view) > 0.0) n -= 2.0 * n.dot(view) * view;
  return p - radius * n - axis;
}

// Pulls of one capsule's end joints a and b from point p at parameter t.
struct Pulls {
  std::array<Eigen::Vector3d, kUpperJointCount> sum;
  std::array<double, kUpperJointCount> weight;
  void Clear() {
    sum.fill(Eigen::Vector3d::Zero());
    weight.fill(0.0);
  }
  void Add(int a, int b, double t, const Eigen::Vector3d& residual) {
    sum[a] += (1.0 - t) * residual;
    weight[a] += 1.0 - t;
    sum[b] += t * residual;
    weight[b] += t;
  }
};

// The legs, which the model does not have: below the trunk's bottom and between the hips. Their
// points must not pull the trunk down nor a hand at rest beside the thigh.
struct LegRegion {
  explicit LegRegion(const UpperBodyPose& pose)
      : base(pose.joints[kUpperBase]),
        up(TrunkUp(pose)),
        across(Normalised(pose.joints[kUpperShoulderR] - pose.joints[kUpperShoulderL],
                          Eigen::Vector3d::UnitX())) {}
  bool Contains(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = p - base;
    return d.dot(up) < -kLegTopBelowBaseM && std::abs(d.dot(across)) < kLegHalfWidthM;
  }
  Eigen::Vector3d base, up, across;
};

// Free-space violation of an arm: how many of its axis samples, seen from the sensor, lie in
// front of a background pixel (or outside the image). A hole counts a little: edges of a real
// arm drop out too.
double FreeSpaceViolation(const DepthEvidence& evidence, const std::array<Capsule, 3>& arm) {
  if (evidence.image == nullptr || evidence.mask == nullptr) return 0.0;
  const DepthImage& image = *evidence.image;
  const std::vector<uint8_t>& mask = *evidence.mask;
  double violation = 0.0;
  for (int c = 0; c < 3; ++c) {
    const Capsule& capsule = arm[static_cast<size_t>(c)];
    const int samples = c == 2 ? 1 : 5;
    for (int s = 0; s < samples; ++s) {
      const double t = samples == 1 ? 0.0 : (s + 0.5) / samples;
      const Eigen::Vector3d axis = capsule.a + t * (capsule.b - capsule.a);
      const Eigen::Vector3d front =
          axis - capsule.radius * Normalised(axis, Eigen::Vector3d::UnitZ());
      if (front.z() < 0.1) {
        violation += 1.0;
        continue;
      }
      const Eigen::Vector2d px = image.intrinsics.Project(front);
      const int u0 = static_cast<int>(std::floor(px.x()));
      const int v0 = static_cast<int>(std::floor(px.y()));
      if (u0 < 0 || v0 < 0 || u0 >= image.width() || v0 >= image.height()) {
        violation += 1.0;
        continue;
      }
      // Free when any pixel of a small window sees the person at or in front of the model's
      // surface: a limb a few pixels wide, fitted a centimetre or two off, is not a violation.
      double sample = 1.0;
      for (int dv = -kFreeSpaceWindow; dv <= kFreeSpaceWindow && sample > 0.0; ++dv) {
        for (int du = -kFreeSpaceWindow; du <= kFreeSpaceWindow && sample > 0.0; ++du) {
          const int u = u0 + du, v = v0 + dv;
          if (u < 0 || v < 0 || u >= image.width() || v >= image.height()) continue;
          const size_t i = static_cast<size_t>(v) * image.width() + u;
          if (mask[i] != 0 && image.depth_mm[i] / 1000.0 < front.z() + 0.08) {
            sample = 0.0;
          } else if (image.depth_mm[i] == 0) {
            sample = std::min(sample, 0.3);  // A hole: edges of a real limb drop out too.
          }
        }
      }
      violation += sample;
    }
  }
  return violation;
}

}  // namespace

void FitUpperBody(const DepthEvidence& evidence, const UpperBodyFitOptions& options,
                  UpperBodyPose* pose, UpperBodyFitReport* report) {
  const std::vector<Eigen::Vector3f>& cloud = *evidence.cloud;
  const int iterations = std::max(1, options.iterations);
  Pulls pulls;
  int inliers = 0;
  for (int iteration = 0; iteration <= iterations; ++iteration) {
    const bool last = iteration == iterations;  // Only measures, does not move.
    const auto caps = UpperBodyCapsules(*pose);
    const LegRegion legs(*pose);
    pulls.Clear();
    report->support.fill(0);
    inliers = 0;
    for (const auto& pf : cloud) {
      const Eigen::Vector3d p = pf.cast<double>();
      if (legs.Contains(p)) continue;
      double best = options.outlier_distance_m;
      int best_s = -1;
      double best_t = 0.0;
      for (int s = 0; s < kUpperSegmentCount; ++s) {
        double t = 0.0;
        double d = SurfaceDistance(caps[static_cast<size_t>(s)], p, &t);
        // A point on the torso's surface is the torso's: arms beside or in front of the body
        // must not take its points (and be dragged into it).
        if (s < kTorsoSegmentCount && d < 0.015) d = 0.0;
        if (d < best) {
          best = d;
          best_s = s;
          best_t = t;
        }
      }
      if (best_s < 0) continue;
      if (best < kFitInlierM) ++inliers;
      ++report->support[static_cast<size_t>(best_s)];
      if (last) continue;
      // Below the torso's bottom: pelvis and legs, not modelled.
      if (best_s < kTorsoSegmentCount && best_t <= 0.0) continue;
      const Capsule& c = caps[static_cast<size_t>(best_s)];
      const Eigen::Vector3d axis = c.a + best_t * (c.b - c.a);
      const auto& joints = kUpperSegmentJoints[static_cast<size_t>(best_s)];
      pulls.Add(joints[0], joints[1], best_t, AxisResidual(p, axis, c.radius));
    }
    if (last) break;
    for (int j = 0; j < kUpperJointCount; ++j) {
      const auto jj = static_cast<size_t>(j);
      if (pulls.weight[jj] > 2.0) pose->joints[jj] += pulls.sum[jj] / pulls.weight[jj];
    }
    AdaptUpperBodyLengths(options.length_rate, pose);
    EnforceUpperBodyConstraints(pose);
  }
  report->inlier_fraction =
      cloud.empty() ? 0.0 : static_cast<double>(inliers) / static_cast<double>(cloud.size());
}

double FitArm(const DepthEvidence& evidence, int shoulder,
              const std::vector<ArmHypothesis>& hypotheses, UpperBodyPose* pose) {
  const int elbow = ElbowOf(shoulder);
  const int wrist = WristOf(shoulder);
  const int first = kFirstArmSegment + (shoulder == kUpperShoulderL ? 0 : 3);
  // The points the rest of the model (torso, head, other arm) leaves unexplained, with the
  // distance it explains them to. Legs are left out: below the trunk's bottom and between the
  // hips, they are not modelled and an arm must not be fitted into them.
  const auto caps = UpperBodyCapsules(*pose);
  const auto& j = pose->joints;
  const Eigen::Vector3d up = TrunkUp(*pose);
  const Eigen::Vector3d across =
      Normalised(j[kUpperShoulderR] - j[kUpperShoulderL], Eigen::Vector3d::UnitX());
  const double side = shoulder == kUpperShoulderR ? 1.0 : -1.0;
  const Eigen::Vector3d centre = 0.5 * (j[kUpperShoulderR] + j[kUpperShoulderL]);
  const Eigen::Vector3d back = Normalised(across.cross(up), Eigen::Vector3d::UnitZ());
  const LegRegion legs(*pose);
  std::vector<Eigen::Vector3d> points;
  std::vector<double> rest;
  points.reserve(evidence.cloud->size() / 4);
  rest.reserve(evidence.cloud->size() / 4);
  for (const auto& pf : *evidence.cloud) {
    const Eigen::Vector3d p = pf.cast<double>();
    const double lateral = (p - centre).dot(across);
    // The other side of the body; hands joined in front of it may cross the middle.
    const bool in_front = (p - centre).dot(back) < -0.10;
    if (side * lateral < (in_front ? -0.12 : -0.05)) continue;
    if (legs.Contains(p)) continue;
    double d = kScoreCapM;
    for (int s = 0; s < kUpperSegmentCount; ++s) {
      if (s >= first && s < first + 3) continue;
      double t = 0.0;
      d = std::min(d, SurfaceDistance(caps[static_cast<size_t>(s)], p, &t));
    }
    if (d < kExplainedM) continue;
    points.push_back(p);
    rest.push_back(d);
  }
  const UpperBodyPose start = *pose;
  double best_score = std::numeric_limits<double>::infinity();
  UpperBodyPose best = start;
  for (size_t h = 0; h < hypotheses.size(); ++h) {
    const ArmHypothesis& hypothesis = hypotheses[h];
    UpperBodyPose trial = start;
    trial.joints[static_cast<size_t>(elbow)] = hypothesis.elbow;
    trial.joints[static_cast<size_t>(wrist)] = hypothesis.wrist;
    EnforceUpperBodyConstraints(&trial);
    double score = 0.0;
    for (int iteration = 0; iteration <= kArmIterations; ++iteration) {
      const bool last = iteration == kArmIterations;
      const auto& tj = trial.joints;
      const auto arm = ArmCapsules(tj[static_cast<size_t>(shoulder)],
                                   tj[static_cast<size_t>(elbow)], tj[static_cast<size_t>(wrist)]);
      Eigen::Vector3d pull_elbow = Eigen::Vector3d::Zero(), pull_wrist = Eigen::Vector3d::Zero();
      double w_elbow = 0.0, w_wrist = 0.0;
      score = 0.0;
      for (size_t i = 0; i < points.size(); ++i) {
        const Eigen::Vector3d& p = points[i];
        double best_d = std::numeric_limits<double>::infinity(), best_t = 0.0;
        int best_c = 0;
        for (int c = 0; c < 3; ++c) {
          double t = 0.0;
          const double d = SurfaceDistance(arm[static_cast<size_t>(c)], p, &t);
          if (d < best_d) {
            best_d = d;
            best_t = t;
            best_c = c;
          }
        }
        score += std::min(best_d, rest[i]);
        if (last || best_d >= rest[i] || best_d > 0.10) continue;
        const Capsule& c = arm[static_cast<size_t>(best_c)];
        const Eigen::Vector3d residual = AxisResidual(p, c.a + best_t * (c.b - c.a), c.radius);
        if (best_c == 0) {  // Upper arm: the shoulder is held, the elbow takes its share.
          pull_elbow += best_t * residual;
          w_elbow += best_t;
        } else if (best_c == 1) {
          pull_elbow += (1.0 - best_t) * residual;
          w_elbow += 1.0 - best_t;
          pull_wrist += best_t * residual;
          w_wrist += best_t;
        } else {
          pull_wrist += residual;
          w_wrist += 1.0;
        }
      }
      if (last) {
        score += kFreeSpacePenaltyM * FreeSpaceViolation(evidence, arm);
        break;
      }
      if (w_elbow > 2.0) trial.joints[static_cast<size_t>(elbow)] += pull_elbow / w_elbow;
      if (w_wrist > 2.0) trial.joints[static_cast<size_t>(wrist)] += pull_wrist / w_wrist;
      EnforceUpperBodyConstraints(&trial);
    }
    // The first hypothesis (where tracking left the arm) keeps the arm unless another explains
    // it clearly better: one noisy frame must not swap the arm for a look-alike.
    if (h > 0) score += kSwitchMarginM;
    if (score < best_score) {
      best_score = score;
      best = trial;
    }
  }
  *pose = best;
  return best_score;
}

void SettleShouldersInSilhouette(const DepthEvidence& evidence, UpperBodyPose* pose) {
  if (evidence.image == nullptr || evidence.mask == nullptr) return;
  const DepthImage& image = *evidence.image;
  const Eigen::Vector3d up = TrunkUp(*pose);
  // Whether the point sees the person within two pixels (a hole-tolerant test).
  auto on_person = [&](const Eigen::Vector3d& p) {
    if (p.z() < 0.1) return false;
    const Eigen::Vector2d px = image.intrinsics.Project(p);
    const int u0 = static_cast<int>(std::floor(px.x())), v0 = static_cast<int>(std::floor(px.y()));
    for (int dv = -kFreeSpaceWindow; dv <= kFreeSpaceWindow; ++dv) {
      for (int du = -kFreeSpaceWindow; du <= kFreeSpaceWindow; ++du) {
        const int u = u0 + du, v = v0 + dv;
        if (u < 0 || v < 0 || u >= image.width() || v >= image.height()) continue;
        if ((*evidence.mask)[static_cast<size_t>(v) * image.width() + u] != 0) return true;
      }
    }
    return false;
  };
  for (const int shoulder : {kUpperShoulderL, kUpperShoulderR}) {
    const auto s = static_cast<size_t>(shoulder);
    double drop = 0.0;
    while (drop < kMaxShoulderDropM - 1e-9 &&
           !on_person(pose->joints[s] + up * (kGirdleRadiusM - drop))) {
      drop += 0.01;
    }
    if (drop <= 0.0) continue;
    // The arm comes down with its shoulder.
    for (const int joint : {shoulder, ElbowOf(shoulder), WristOf(shoulder)}) {
      pose->joints[static_cast<size_t>(joint)] -= up * drop;
    }
  }
  EnforceUpperBodyConstraints(pose);
}

}  // namespace vt::vision
