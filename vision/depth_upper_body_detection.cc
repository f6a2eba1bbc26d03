#include "vision/depth_upper_body_detection.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <queue>
#include <unordered_map>

namespace vt::vision {
namespace {

// Voxel edge of the arm region's graph, metres: a few cloud points per voxel at 2 m, and still
// finer than an arm's width.
constexpr double kVoxelM = 0.03;
// Region points this close to the shoulder (metres) seed the geodesic search.
constexpr double kSeedRadiusM = 0.14;
// An arm region reaching less far than this (metres) is an arm hanging against the body: no
// extremity is reported and the rest hypothesis stands.
constexpr double kMinReachM = 0.25;

double Median(std::vector<float>* v) {
  const auto mid = v->begin() + static_cast<ptrdiff_t>(v->size() / 2);
  std::nth_element(v->begin(), mid, v->end());
  return static_cast<double>(*mid);
}

int64_t VoxelKey(const Eigen::Vector3d& p) {
  const auto q = [](double x) { return static_cast<int64_t>(std::floor(x / kVoxelM)) + (1 << 20); };
  return (q(p.x()) << 42) | (q(p.y()) << 21) | q(p.z());
}

}  // namespace

bool DetectTrunk(const std::vector<Eigen::Vector3f>& cloud, UpperBodyPose* pose) {
  if (cloud.size() < 50) return false;
  std::vector<float> xs, zs;
  xs.reserve(cloud.size());
  zs.reserve(cloud.size());
  for (const auto& p : cloud) {
    xs.push_back(p.x());
    zs.push_back(p.z());
  }
  const double mx = Median(&xs);
  const double front_z = Median(&zs);
  // Hands reaching toward the sensor (forward flexion, hands joined in front) are well in front
  // of the body's median depth: they are left out of the head's column and shoulders' bands.
  const auto on_body = [front_z](const Eigen::Vector3f& p) { return p.z() > front_z - 0.15; };
  // The head: the top of the central column (raised arms are outside it, beside the head).
  std::vector<float> column_y;
  for (const auto& p : cloud) {
    if (std::abs(p.x() - mx) < 0.09 && on_body(p)) column_y.push_back(p.y());
  }
  if (column_y.size() < 20) return false;
  std::sort(column_y.begin(), column_y.end());
  const double head_top = column_y[column_y.size() - 1 - column_y.size() / 200];
  std::vector<float> head_z;
  for (const auto& p : cloud) {
    if (std::abs(p.x() - mx) < 0.09 && p.y() > head_top - 0.15 && on_body(p)) {
      head_z.push_back(p.z());
    }
  }
  const double head_surface_z = head_z.empty() ? front_z : Median(&head_z);
  auto& j = pose->joints;
  UpperBodyLengths& len = pose->lengths;
  j[kUpperHead] = {mx, head_top - kHeadRadiusM, head_surface_z + 0.8 * kHeadRadiusM};
  // The shoulder line: scanning down from the head, the first height where both bands over the
  // shoulders (13-20 cm either side of the centre) hold points is the top of the girdle. A raised
  // arm fills only its own side's band.
  std::vector<int> left_rows(64, 0), right_rows(64, 0);
  std::vector<float> band_z;
  for (const auto& p : cloud) {
    const double dx = p.x() - mx;
    if (std::abs(dx) < 0.13 || std::abs(dx) > 0.20 || !on_body(p)) continue;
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
  const double band_surface_z = band_z.empty() ? front_z : Median(&band_z);
  const Eigen::Vector3d centre(mx, girdle_top - kGirdleRadiusM - 0.01,
                               band_surface_z + kUpperArmRadiusM);
  // Person's right is the sensor's left (+x), DESIGN.md.
  j[kUpperShoulderR] = centre + Eigen::Vector3d(len.shoulder_m, 0.0, 0.0);
  j[kUpperShoulderL] = centre - Eigen::Vector3d(len.shoulder_m, 0.0, 0.0);
  j[kUpperTop] = centre + Eigen::Vector3d(0.0, len.top_offset_m, 0.0);
  j[kUpperTop].z() = front_z + kTorsoRadiusM;
  j[kUpperBase] = j[kUpperTop] - Eigen::Vector3d(0.0, len.spine_m, 0.0);
  len.head_m = std::clamp((j[kUpperHead] - j[kUpperTop]).norm(), 0.04, 0.35);
  for (const int shoulder : {kUpperShoulderL, kUpperShoulderR}) {
    const ArmHypothesis rest = ArmHypothesesFromHand(*pose, shoulder, std::nullopt).front();
    j[static_cast<size_t>(ElbowOf(shoulder))] = rest.elbow;
    j[static_cast<size_t>(WristOf(shoulder))] = rest.wrist;
  }
  EnforceUpperBodyConstraints(pose);
  return true;
}

std::vector<Eigen::Vector3d> FindHandCandidates(const std::vector<Eigen::Vector3f>& cloud,
                                                const UpperBodyPose& pose, int shoulder) {
  const auto& j = pose.joints;
  const UpperBodyLengths& len = pose.lengths;
  const Eigen::Vector3d s = j[static_cast<size_t>(shoulder)];
  const Eigen::Vector3d up = TrunkUp(pose);
  const Eigen::Vector3d across =
      Normalised(j[kUpperShoulderR] - j[kUpperShoulderL], Eigen::Vector3d::UnitX());
  const double side = shoulder == kUpperShoulderR ? 1.0 : -1.0;
  const Eigen::Vector3d centre = 0.5 * (j[kUpperShoulderR] + j[kUpperShoulderL]);
  const Eigen::Vector3d back = Normalised(across.cross(up), Eigen::Vector3d::UnitZ());
  const auto caps = UpperBodyCapsules(pose);
  const double reach = len.upper_arm_m + len.forearm_m + kHandOffsetM + kHandRadiusM + 0.08;
  // The arm's region: this side's points off the torso, girdle, neck and head, and not legs
  // (below the trunk's bottom, between the hips), within an arm's reach.
  struct Voxel {
    Eigen::Vector3d tip;  // The voxel's point farthest from the shoulder.
    double tip_distance = -1.0;
    double geodesic = -1.0;
  };
  std::unordered_map<int64_t, Voxel> voxels;
  for (const auto& pf : cloud) {
    const Eigen::Vector3d p = pf.cast<double>();
    const double distance = (p - s).norm();
    if (distance > reach) continue;
    // This side of the body; hands joined in front of it may cross the middle.
    const bool in_front = (p - centre).dot(back) < -0.10;
    if (side * (p - centre).dot(across) < (in_front ? -0.10 : 0.02)) continue;
    const Eigen::Vector3d from_base = p - j[kUpperBase];
    if (from_base.dot(up) < -0.05 && std::abs(from_base.dot(across)) < 0.16) continue;
    bool trunk = false;
    for (int c = 0; c < kFirstArmSegment && !trunk; ++c) {
      trunk = CapsuleSignedDistance(caps[static_cast<size_t>(c)], p) < 0.03;
    }
    if (trunk) continue;
    Voxel& voxel = voxels[VoxelKey(p)];
    if (distance > voxel.tip_distance) {
      voxel.tip = p;
      voxel.tip_distance = distance;
    }
  }
  std::vector<Eigen::Vector3d> out;
  if (voxels.empty()) return out;
  // Dijkstra over the 26-connected voxels from those next to the shoulder.
  using Entry = std::pair<double, int64_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  for (auto& [key, voxel] : voxels) {
    if (voxel.tip_distance < kSeedRadiusM) {
      voxel.geodesic = voxel.tip_distance;
      queue.push({voxel.geodesic, key});
    }
  }
  const Voxel* farthest = nullptr;
  while (!queue.empty()) {
    const auto [g, key] = queue.top();
    queue.pop();
    const Voxel& here = voxels[key];
    if (g > here.geodesic) continue;
    if (farthest == nullptr || g > farthest->geodesic) farthest = &here;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const int64_t next_key =
              key + (static_cast<int64_t>(dx) << 42) + (static_cast<int64_t>(dy) << 21) + dz;
          auto it = voxels.find(next_key);
          if (it == voxels.end()) continue;
          const double step = (it->second.tip - here.tip).norm();
          if (it->second.geodesic < 0.0 || g + step < it->second.geodesic) {
            it->second.geodesic = g + step;
            queue.push({it->second.geodesic, next_key});
          }
        }
      }
    }
  }
  if (farthest != nullptr && farthest->tip_distance >= kMinReachM) out.push_back(farthest->tip);
  const Voxel* euclidean = nullptr;
  const Voxel* nearest = nullptr;
  for (const auto& [key, voxel] : voxels) {
    if (euclidean == nullptr || voxel.tip_distance > euclidean->tip_distance) euclidean = &voxel;
    if (nearest == nullptr || voxel.tip.z() < nearest->tip.z()) nearest = &voxel;
  }
  // The nearest point counts only for a hand reaching forward, well in front of its shoulder.
  if (nearest->tip.z() > s.z() - kMinReachM) nearest = euclidean;
  for (const Voxel* voxel : {euclidean, nearest}) {
    if (voxel->tip_distance < kMinReachM) continue;
    // One candidate per place: a second within a hand's size of the first adds nothing.
    const bool known = std::any_of(out.begin(), out.end(), [voxel](const Eigen::Vector3d& p) {
      return (p - voxel->tip).norm() < 2.0 * kHandRadiusM;
    });
    if (!known) out.push_back(voxel->tip);
  }
  return out;
}

std::vector<ArmHypothesis> ArmHypothesesFromHand(const UpperBodyPose& pose, int shoulder,
                                                 const std::optional<Eigen::Vector3d>& hand) {
  const auto& j = pose.joints;
  const UpperBodyLengths& len = pose.lengths;
  const Eigen::Vector3d s = j[static_cast<size_t>(shoulder)];
  const Eigen::Vector3d up = TrunkUp(pose);
  const double side = shoulder == kUpperShoulderR ? 1.0 : -1.0;
  const Eigen::Vector3d out =
      side * Normalised(j[kUpperShoulderR] - j[kUpperShoulderL], Eigen::Vector3d::UnitX());
  std::vector<ArmHypothesis> hypotheses;
  // At rest: hanging, a little away from the body (the hand beside the hip, not in it).
  const Eigen::Vector3d hang = Normalised(-up + 0.15 * out, -up);
  hypotheses.push_back({s + hang * len.upper_arm_m, s + hang * (len.upper_arm_m + len.forearm_m)});
  if (!hand) return hypotheses;
  // The wrist behind the hand's surface point: the hand's centre is kHandOffsetM beyond the
  // wrist and its surface kHandRadiusM in front of its centre (toward the sensor).
  const Eigen::Vector3d toward_hand = Normalised(*hand - s, -up);
  const Eigen::Vector3d hand_centre =
      *hand + Normalised(*hand, Eigen::Vector3d::UnitZ()) * kHandRadiusM;
  const Eigen::Vector3d w = hand_centre - toward_hand * kHandOffsetM;
  const Eigen::Vector3d sw = w - s;
  const double d = std::clamp(sw.norm(), 0.05, len.upper_arm_m + len.forearm_m);
  const Eigen::Vector3d axis = Normalised(sw, toward_hand);
  // Straight arm toward the hand.
  hypotheses.push_back({s + axis * len.upper_arm_m, s + axis * (len.upper_arm_m + len.forearm_m)});
  // Bent: the elbow on the circle of points at upper_arm_m from the shoulder and forearm_m from
  // the wrist (law of cosines), sampled in four directions about the shoulder-wrist axis.
  const double a = len.upper_arm_m, b = len.forearm_m;
  const double along = (a * a - b * b + d * d) / (2.0 * d);
  const double radius = std::sqrt(std::max(a * a - along * along, 0.0));
  if (radius < 0.03) return hypotheses;
  const Eigen::Vector3d wrist = s + axis * d;
  for (const Eigen::Vector3d& dir :
       {Eigen::Vector3d(-up), out, Eigen::Vector3d(0.0, 0.0, -1.0), up}) {
    const Eigen::Vector3d perpendicular = dir - dir.dot(axis) * axis;
    if (perpendicular.norm() < 0.3) continue;
    hypotheses.push_back({s + axis * along + perpendicular.normalized() * radius, wrist});
  }
  return hypotheses;
}

}  // namespace vt::vision
