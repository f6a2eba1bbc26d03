#include "motion/depth_tracker.h"

#include <algorithm>
#include <cmath>

#include "motion/depth_body_model.h"

namespace vt::motion {
namespace {

// A model segment for the fit: joint indices of its ends (b == a for a sphere) and its radius;
// kind says how its ends are derived from the joints.
enum class SegmentKind { kPlain, kTorsoLeft, kTorsoRight, kHand };
struct Segment {
  int a;
  int b;
  double radius;
  SegmentKind kind;
};

// Points beyond the bottom of the torso belong to the pelvis and legs, which the model does not
// have: they must not drag the spine down.
constexpr int kTorsoSegments = 2;
// Frames after a (re)lock during which the segment lengths adapt quickly to the person.
constexpr int kSettleFrames = 30;
constexpr double kInlierM = 0.03;
// Points needed on a segment for it to count as fully supported (confidence 1), per segment,
// at a 2-pixel cloud stride of a 320x240 frame.
constexpr double kFullSupportPoints = 25.0;

Eigen::Vector3d Normalised(const Eigen::Vector3d& v, const Eigen::Vector3d& fallback) {
  const double n = v.norm();
  return n > 1e-9 ? Eigen::Vector3d(v / n) : fallback;
}

// `child` moved to `length` from `parent`, keeping its direction.
Eigen::Vector3d AtLength(const Eigen::Vector3d& parent, const Eigen::Vector3d& child, double length,
                         const Eigen::Vector3d& fallback_dir) {
  return parent + Normalised(child - parent, fallback_dir) * length;
}

}  // namespace

DepthTracker::DepthTracker(DepthTrackerOptions options) : options_(options) {}

void DepthTracker::Reset() {
  locked_ = false;
  frames_locked_ = 0;
  have_output_ = false;
}

std::vector<std::string> DepthTracker::JointNames() {
  return {kDepthTrackerJoints.begin(), kDepthTrackerJoints.end()};
}

DepthTrackedBody DepthTracker::Track(const DepthImage& image) {
  SegmentationOptions seg = options_.segmentation;
  // About the same number of points at any resolution: the fit's cost follows the cloud.
  seg.cloud_stride = std::max(1, seg.cloud_stride * image.width() / 320);
  const PersonSegment person = SegmentPerson(image, seg);
  if (!person.found) {
    Reset();
    return {};
  }
  return TrackCloud(person.cloud);
}

bool DepthTracker::Detect(const std::vector<Eigen::Vector3f>& cloud) {
  if (cloud.size() < 50) return false;
  std::vector<float> xs, zs;
  xs.reserve(cloud.size());
  zs.reserve(cloud.size());
  for (const auto& p : cloud) {
    xs.push_back(p.x());
    zs.push_back(p.z());
  }
  auto median = [](std::vector<float>& v) {
    std::nth_element(v.begin(), v.begin() + static_cast<ptrdiff_t>(v.size() / 2), v.end());
    return static_cast<double>(v[v.size() / 2]);
  };
  const double mx = median(xs);
  const double front_z = median(zs);
  // The head: the top of the central column (raised arms are outside it, beside the head).
  std::vector<float> column_y;
  for (const auto& p : cloud) {
    if (std::abs(p.x() - mx) < 0.09) column_y.push_back(p.y());
  }
  if (column_y.size() < 20) return false;
  std::sort(column_y.begin(), column_y.end());
  const double head_top = column_y[column_y.size() - 1 - column_y.size() / 200];
  std::vector<float> head_z;
  for (const auto& p : cloud) {
    if (std::abs(p.x() - mx) < 0.09 && p.y() > head_top - 0.15) head_z.push_back(p.z());
  }
  const double head_surface_z = head_z.empty() ? front_z : median(head_z);
  joints_[kHead] = {mx, head_top - kHeadRadiusM, head_surface_z + 0.8 * kHeadRadiusM};
  // The shoulder line: scanning down from the head, the first height where both bands over
  // the shoulders (13-20 cm either side of the centre) hold points is the top of the girdle. A
  // raised arm fills only its own side's band.
  std::vector<int> left_rows(64, 0), right_rows(64, 0);
  std::vector<float> band_z;
  for (const auto& p : cloud) {
    const double dx = p.x() - mx;
    if (std::abs(dx) < 0.13 || std::abs(dx) > 0.20) continue;
    const int row = static_cast<int>((head_top - p.y()) / 0.01);
    if (row < 0 || row >= 64) continue;
    (dx > 0 ? right_rows : left_rows)[static_cast<size_t>(row)] += 1;
    band_z.push_back(p.z());
  }
  double girdle_top = head_top - 0.27;
  for (int row = 5; row < 64; ++row) {
    if (left_rows[static_cast<size_t>(row)] > 0 && right_rows[static_cast<size_t>(row)] > 0) {
      girdle_top = head_top - 0.01 * row;
      break;
    }
  }
  const double band_surface_z = band_z.empty() ? front_z : median(band_z);
  const Eigen::Vector3d centre(mx, girdle_top - kGirdleRadiusM - 0.01,
                               band_surface_z + kUpperArmRadiusM);
  // Person's right is the sensor's left (+x), DESIGN.md.
  joints_[kShoulderR] = centre + Eigen::Vector3d(shoulder_m_, 0.0, 0.0);
  joints_[kShoulderL] = centre - Eigen::Vector3d(shoulder_m_, 0.0, 0.0);
  joints_[kTop] = centre + Eigen::Vector3d(0.0, top_offset_m_, 0.0);
  joints_[kTop].z() = front_z + kTorsoRadiusM;
  joints_[kBase] = joints_[kTop] - Eigen::Vector3d(0.0, spine_m_, 0.0);
  head_m_ = std::clamp((joints_[kHead] - joints_[kTop]).norm(), 0.04, 0.35);
  DetectArms(cloud);
  EnforceLengths();
  return true;
}

void DepthTracker::DetectArms(const std::vector<Eigen::Vector3f>& cloud) {
  const double mx = joints_[kTop].x();
  Capsule torso_l, torso_r;
  TorsoCapsules(joints_[kBase], joints_[kTop], joints_[kShoulderR] - joints_[kShoulderL], &torso_l,
                &torso_r);
  const Capsule head{joints_[kHead], joints_[kHead], kHeadRadiusM};
  for (const int side : {-1, 1}) {
    const int shoulder = side > 0 ? kShoulderR : kShoulderL;
    const int elbow = shoulder + 1;
    const int wrist = shoulder + 2;
    const Eigen::Vector3d& s = joints_[shoulder];
    // The arm's extremity: of the points off the torso and head on this side, the farthest from
    // the shoulder (the hand, a geodesic extremum of the body for an unoccluded arm).
    double best = 0.0;
    Eigen::Vector3d tip = s;
    for (const auto& pf : cloud) {
      const Eigen::Vector3d p = pf.cast<double>();
      if (side * (p.x() - mx) < 0.02) continue;
      if (CapsuleSignedDistance(torso_l, p) < 0.04 || CapsuleSignedDistance(torso_r, p) < 0.04 ||
          CapsuleSignedDistance(head, p) < 0.04) {
        continue;
      }
      const double d = (p - s).norm();
      if (d > best && d < upper_arm_m_ + forearm_m_ + kHandOffsetM + 0.15) {
        best = d;
        tip = p;
      }
    }
    if (best > 0.25) {
      const Eigen::Vector3d dir = (tip - s) / best;
      Eigen::Vector3d w = tip - dir * (kHandOffsetM + kHandRadiusM);
      w.z() += kForearmRadiusM;
      joints_[wrist] = w;
      joints_[elbow] = s + dir * std::min(upper_arm_m_, 0.5 * (w - s).norm() + 0.02);
    } else {
      joints_[elbow] = s + Eigen::Vector3d(side * 0.03, -upper_arm_m_, 0.0);
      joints_[wrist] = joints_[elbow] + Eigen::Vector3d(side * 0.02, -forearm_m_, 0.0);
    }
  }
}

void DepthTracker::EnforceLengths() {
  const Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  auto& j = joints_;
  // The spine leans little in these exercises (standing or sitting upright): the fitted lean
  // is damped, so an arm's points beside the hip cannot tilt the trunk.
  const Eigen::Vector3d axis = Normalised(0.5 * Normalised(j[kTop] - j[kBase], up) + 0.5 * up, up);
  // Shoulders: a rigid line of fixed width about their centre. They are the best-seen part of
  // the upper body (girdle and arms), so the spine top follows them, not the reverse: the
  // datasets place SpineShoulder 1-6 cm above the shoulder line, and Head anywhere 13-28 cm.
  const Eigen::Vector3d across =
      Normalised(j[kShoulderR] - j[kShoulderL], Eigen::Vector3d::UnitX());
  const Eigen::Vector3d centre = 0.5 * (j[kShoulderR] + j[kShoulderL]);
  j[kShoulderR] = centre + across * shoulder_m_;
  j[kShoulderL] = centre - across * shoulder_m_;
  j[kTop] = centre + axis * top_offset_m_;
  j[kBase] = j[kTop] - axis * spine_m_;
  j[kHead] = AtLength(j[kTop], j[kHead], head_m_, axis);
  for (const int shoulder : {kShoulderL, kShoulderR}) {
    j[shoulder + 1] = AtLength(j[shoulder], j[shoulder + 1], upper_arm_m_, -up);
    j[shoulder + 2] = AtLength(j[shoulder + 1], j[shoulder + 2], forearm_m_, -up);
  }
}

void DepthTracker::AdaptLengths() {
  // Fast while a new lock settles, slow afterwards so that one bad frame cannot reshape the body.
  const double rate = frames_locked_ < kSettleFrames ? 0.3 : 0.02;
  const auto& j = joints_;
  auto blend = [rate](double* length, double measured, double lo, double hi) {
    *length = std::clamp(*length + rate * (measured - *length), lo, hi);
  };
  // Ranges: 1st to 99th percentile adults, with room for how each dataset places its joints.
  blend(&spine_m_, (j[kTop] - j[kBase]).norm(), 0.35, 0.65);
  // The head is the best-seen sphere of the body; its distance follows the fit quickly.
  head_m_ = std::clamp(head_m_ + 0.3 * ((j[kHead] - j[kTop]).norm() - head_m_), 0.04, 0.35);
  const Eigen::Vector3d centre = 0.5 * (j[kShoulderR] + j[kShoulderL]);
  blend(&top_offset_m_,
        (j[kTop] - centre).dot(Normalised(j[kTop] - j[kBase], Eigen::Vector3d::UnitY())), -0.02,
        0.08);
  blend(&shoulder_m_, 0.5 * (j[kShoulderR] - j[kShoulderL]).norm(), 0.12, 0.24);
  // Both arms share their lengths: a foreshortened or occluded arm borrows the other's.
  blend(&upper_arm_m_,
        0.5 * ((j[kElbowL] - j[kShoulderL]).norm() + (j[kElbowR] - j[kShoulderR]).norm()), 0.18,
        0.34);
  blend(&forearm_m_, 0.5 * ((j[kWristL] - j[kElbowL]).norm() + (j[kWristR] - j[kElbowR]).norm()),
        0.16, 0.32);
}

void DepthTracker::Fit(const std::vector<Eigen::Vector3f>& cloud, DepthTrackedBody* out) {
  static constexpr std::array<Segment, 11> kSegments = {{
      {kBase, kTop, kTorsoRadiusM, SegmentKind::kTorsoLeft},
      {kBase, kTop, kTorsoRadiusM, SegmentKind::kTorsoRight},
      {kShoulderL, kShoulderR, kGirdleRadiusM, SegmentKind::kPlain},
      {kTop, kHead, kNeckRadiusM, SegmentKind::kPlain},
      {kHead, kHead, kHeadRadiusM, SegmentKind::kPlain},
      {kShoulderL, kElbowL, kUpperArmRadiusM, SegmentKind::kPlain},
      {kElbowL, kWristL, kForearmRadiusM, SegmentKind::kPlain},
      {kElbowL, kWristL, kHandRadiusM, SegmentKind::kHand},
      {kShoulderR, kElbowR, kUpperArmRadiusM, SegmentKind::kPlain},
      {kElbowR, kWristR, kForearmRadiusM, SegmentKind::kPlain},
      {kElbowR, kWristR, kHandRadiusM, SegmentKind::kHand},
  }};
  std::array<Capsule, kSegments.size()> caps;
  std::array<int, kSegments.size()> support{};
  const int iterations = std::max(1, options_.iterations);
  int inliers = 0;
  for (int iteration = 0; iteration <= iterations; ++iteration) {
    const bool last = iteration == iterations;  // Only measures, does not move.
    for (size_t s = 0; s < kSegments.size(); ++s) {
      const Segment& seg = kSegments[s];
      switch (seg.kind) {
        case SegmentKind::kPlain:
          caps[s] = {joints_[seg.a], joints_[seg.b], seg.radius};
          break;
        case SegmentKind::kTorsoLeft:
        case SegmentKind::kTorsoRight: {
          Capsule l, r;
          TorsoCapsules(joints_[kBase], joints_[kTop], joints_[kShoulderR] - joints_[kShoulderL],
                        &l, &r);
          caps[s] = seg.kind == SegmentKind::kTorsoLeft ? l : r;
          break;
        }
        case SegmentKind::kHand: {
          const Eigen::Vector3d c = HandCentre(joints_[seg.a], joints_[seg.b]);
          caps[s] = {c, c, seg.radius};
          break;
        }
      }
    }
    std::array<Eigen::Vector3d, kJointCount> pull;
    pull.fill(Eigen::Vector3d::Zero());
    std::array<double, kJointCount> weight{};
    support.fill(0);
    inliers = 0;
    for (const auto& pf : cloud) {
      const Eigen::Vector3d p = pf.cast<double>();
      double best = options_.outlier_distance_m;
      int best_s = -1;
      double best_t = 0.0;
      Eigen::Vector3d best_axis = Eigen::Vector3d::Zero();
      for (size_t s = 0; s < caps.size(); ++s) {
        const Capsule& c = caps[s];
        const Eigen::Vector3d ab = c.b - c.a;
        const double l2 = ab.squaredNorm();
        const double t = l2 > 1e-12 ? std::clamp((p - c.a).dot(ab) / l2, 0.0, 1.0) : 0.0;
        const Eigen::Vector3d axis = c.a + t * ab;
        double d = std::abs((p - axis).norm() - c.radius);
        // A point on the torso's surface is the torso's: arms beside or in front of the body
        // must not take its points (and be dragged into it).
        if (s < kTorsoSegments && d < 0.015) d = 0.0;
        if (d < best) {
          best = d;
          best_s = static_cast<int>(s);
          best_t = t;
          best_axis = axis;
        }
      }
      if (best_s < 0) continue;
      if (best < kInlierM) ++inliers;
      ++support[best_s];
      if (last) continue;
      // Below the torso's bottom: pelvis and legs, not modelled.
      if (best_s < kTorsoSegments && best_t <= 0.0) continue;
      const Capsule& c = caps[best_s];
      // The surface normal at the point, turned toward the sensor: only the front of a body is
      // seen, so a point is never on a segment's far side.
      Eigen::Vector3d n = Normalised(p - best_axis, -p.normalized());
      const Eigen::Vector3d view = p.normalized();
      if (n.dot(view) > 0.0) n -= 2.0 * n.dot(view) * view;
      // Where the axis should be for the point to lie on the surface.
      const Eigen::Vector3d residual = p - c.radius * n - best_axis;
      const Segment& seg = kSegments[best_s];
      if (seg.kind == SegmentKind::kHand) {
        pull[seg.b] += residual;
        weight[seg.b] += 1.0;
        continue;
      }
      const double t = seg.a == seg.b ? 0.0 : best_t;
      pull[seg.a] += (1.0 - t) * residual;
      weight[seg.a] += 1.0 - t;
      pull[seg.b] += t * residual;
      weight[seg.b] += t;
    }
    if (last) break;
    for (int j = 0; j < kJointCount; ++j) {
      if (weight[j] > 2.0) joints_[j] += pull[j] / weight[j];
    }
    AdaptLengths();
    EnforceLengths();
  }
  out->inlier_fraction =
      cloud.empty() ? 0.0 : static_cast<double>(inliers) / static_cast<double>(cloud.size());
  // Confidence per internal joint: the support of the segments it ends.
  std::array<double, kJointCount> conf{};
  for (size_t s = 0; s < kSegments.size(); ++s) {
    const double c = std::min(1.0, support[s] / kFullSupportPoints);
    conf[kSegments[s].a] = std::max(conf[kSegments[s].a], c);
    conf[kSegments[s].b] = std::max(conf[kSegments[s].b], c);
  }
  const auto& j = joints_;
  const Eigen::Vector3d neck = j[kTop] + 0.3 * (j[kHead] - j[kTop]);
  const std::array<Eigen::Vector3d, kDepthTrackerJoints.size()> fitted = {
      j[kBase],      0.5 * (j[kBase] + j[kTop]),
      j[kTop],       neck,
      j[kHead],      j[kShoulderL],
      j[kElbowL],    j[kWristL],
      j[kShoulderR], j[kElbowR],
      j[kWristR]};
  const std::array<double, kDepthTrackerJoints.size()> fitted_conf = {
      conf[kBase],      std::min(conf[kBase], conf[kTop]),
      conf[kTop],       std::min(conf[kTop], conf[kHead]),
      conf[kHead],      conf[kShoulderL],
      conf[kElbowL],    conf[kWristL],
      conf[kShoulderR], conf[kElbowR],
      conf[kWristR]};
  out->positions = fitted;
  out->confidence = fitted_conf;
}

DepthTrackedBody DepthTracker::TrackCloud(const std::vector<Eigen::Vector3f>& cloud) {
  DepthTrackedBody out;
  if (!locked_) {
    if (!Detect(cloud)) {
      Reset();
      return out;
    }
    have_output_ = false;
    out.reinitialised = true;
    Fit(cloud, &out);
  } else {
    // Two hypotheses each frame: the previous pose, and the previous torso with the arms
    // detected afresh (which catches an arm that moved faster than the fit follows). The one
    // that explains more of the points wins.
    const auto joints = joints_;
    const std::array<double, 5> lengths = {spine_m_, top_offset_m_, shoulder_m_, upper_arm_m_,
                                           forearm_m_};
    Fit(cloud, &out);
    const auto fitted_joints = joints_;
    const std::array<double, 6> fitted_lengths = {spine_m_,     top_offset_m_, shoulder_m_,
                                                  upper_arm_m_, forearm_m_,    head_m_};
    joints_ = joints;
    DetectArms(cloud);
    EnforceLengths();
    DepthTrackedBody detected;
    Fit(cloud, &detected);
    if (detected.inlier_fraction > out.inlier_fraction + 0.01) {
      out = detected;
    } else {
      joints_ = fitted_joints;
      spine_m_ = fitted_lengths[0];
      top_offset_m_ = fitted_lengths[1];
      shoulder_m_ = fitted_lengths[2];
      upper_arm_m_ = fitted_lengths[3];
      forearm_m_ = fitted_lengths[4];
      head_m_ = fitted_lengths[5];
    }
    (void)lengths;
  }
  if (out.inlier_fraction < options_.min_inlier_fraction) {
    // A bad fit is not reported; the detector starts over on the next frame.
    Reset();
    out.tracked = false;
    return out;
  }
  const double alpha = std::clamp(options_.filter_alpha, 0.01, 1.0);
  for (size_t i = 0; i < out.positions.size(); ++i) {
    filtered_[i] = have_output_
                       ? Eigen::Vector3d(filtered_[i] + alpha * (out.positions[i] - filtered_[i]))
                       : out.positions[i];
  }
  have_output_ = true;
  out.positions = filtered_;
  locked_ = true;
  ++frames_locked_;
  out.tracked = true;
  return out;
}

}  // namespace vt::motion
