// Posing by aiming bones (body_pose.h). Rotations are computed in the world frame, relative to
// the bind pose (whose joint orientations are all identity, human_body.h), then made local to
// each parent for SkinningTransforms.
#include "vision/body_pose.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "motion/kinect_joints.h"

namespace vt::vision {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

namespace kinect = motion::kinect;  // JointType indices.

constexpr double Degrees(double d) { return d * std::numbers::pi / 180.0; }
// A clavicle moves the shoulder at most this far from its bind direction (shrugs and
// protraction reach about 25 degrees; beyond that a Kinect shoulder is noise).
constexpr double kClavicleLimitRad = Degrees(25.0);
constexpr double kNeckLimitRad = Degrees(45.0);
// An observed segment shorter than this share of the body's own is not used to aim a bone.
constexpr double kShortestSegmentShare = 0.3;
// Below this bend an elbow or knee gives no usable hinge; above the second it is trusted fully.
constexpr double kStraightBelowRad = Degrees(10.0);
constexpr double kBentAboveRad = Degrees(25.0);

// The rotation taking the orthonormal frame built from (`a_primary`, `a_secondary`) to the one
// built from (`b_primary`, `b_secondary`): primary axes map exactly, secondaries as close as the
// primaries allow. Inputs need not be unit or orthogonal, only non-parallel.
Quaterniond FrameToFrame(const Vector3d& a_primary, const Vector3d& a_secondary,
                         const Vector3d& b_primary, const Vector3d& b_secondary) {
  auto frame = [](const Vector3d& primary, const Vector3d& secondary) {
    const Vector3d x = primary.normalized();
    const Vector3d y = (secondary - secondary.dot(x) * x).normalized();
    Eigen::Matrix3d m;
    m.col(0) = x;
    m.col(1) = y;
    m.col(2) = x.cross(y);
    return m;
  };
  return Quaterniond(frame(b_primary, b_secondary) * frame(a_primary, a_secondary).transpose())
      .normalized();
}

bool Usable(const Vector3d& v) { return v.allFinite() && v.norm() > 1e-6; }

// The shortest-arc rotation from `from` to `to`, turned at most `limit_rad`.
Quaterniond LimitedArc(const Vector3d& from, const Vector3d& to, double limit_rad) {
  const Quaterniond arc = Quaterniond::FromTwoVectors(from, to);
  const double angle = Eigen::AngleAxisd(arc).angle();
  if (angle <= limit_rad) return arc;
  return Quaterniond::Identity().slerp(limit_rad / angle, arc);
}

double Smoothstep(double edge0, double edge1, double x) {
  const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

bool HasBind(const HumanBody& body, int kinect) {
  return body.kinect_bind_positions.count(std::string(motion::kKinectJointNames[kinect])) != 0;
}

// `v` without its component along `axis` (unit), normalised; nullopt if nothing is left.
std::optional<Vector3d> Perpendicular(const Vector3d& v, const Vector3d& axis) {
  const Vector3d p = v - v.dot(axis) * axis;
  if (p.norm() < 1e-6) return std::nullopt;
  return p.normalized();
}

}  // namespace

Vector3d KinectBindPoint(const HumanBody& body, int kinect) {
  const auto it = body.kinect_bind_positions.find(std::string(motion::kKinectJointNames[kinect]));
  return it == body.kinect_bind_positions.end() ? Vector3d::Zero() : it->second;
}

BodyPoser::BodyPoser(const HumanBody& body) : body_(body) {
  pelvis_ = body.JointIndex("pelvis");
  spine_[0] = body.JointIndex("spine_01");
  spine_[1] = body.JointIndex("spine_02");
  spine_[2] = body.JointIndex("spine_03");
  neck_ = body.JointIndex("neck_01");
  head_ = body.JointIndex("head");
  const char* side[2] = {"_l", "_r"};
  for (int s = 0; s < 2; ++s) {
    clavicle_[s] = body.JointIndex(std::string("clavicle") + side[s]);
    Limb& arm = arms_[s];
    arm.upper = body.JointIndex(std::string("upperarm") + side[s]);
    arm.lower = body.JointIndex(std::string("lowerarm") + side[s]);
    arm.end = body.JointIndex(std::string("hand") + side[s]);
    arm.root_kinect = kinect::kShoulder[s];
    arm.middle_kinect = kinect::kElbow[s];
    arm.end_kinect = kinect::kWrist[s];
    Limb& leg = legs_[s];
    leg.upper = body.JointIndex(std::string("thigh") + side[s]);
    leg.lower = body.JointIndex(std::string("calf") + side[s]);
    leg.end = body.JointIndex(std::string("foot") + side[s]);
    leg.root_kinect = kinect::kHip[s];
    leg.middle_kinect = kinect::kKnee[s];
    leg.end_kinect = kinect::kAnkle[s];
  }
  // The bind bend planes. An elbow flexes the forearm forward (+Z in the bind frame), a knee the
  // shin backward; that is the hinge when the bind limb is too straight to show one.
  for (int s = 0; s < 2; ++s) {
    for (Limb* limb : {&arms_[s], &legs_[s]}) {
      const bool arm = limb == &arms_[s];
      limb->bind_upper_dir =
          KinectBindPoint(body, limb->middle_kinect) - KinectBindPoint(body, limb->root_kinect);
      limb->bind_lower_dir =
          KinectBindPoint(body, limb->end_kinect) - KinectBindPoint(body, limb->middle_kinect);
      if (!Usable(limb->bind_upper_dir)) limb->bind_upper_dir = -Vector3d::UnitY();
      if (!Usable(limb->bind_lower_dir)) limb->bind_lower_dir = limb->bind_upper_dir;
      limb->bind_upper_dir.normalize();
      limb->bind_lower_dir.normalize();
      const Vector3d bent = limb->bind_upper_dir.cross(limb->bind_lower_dir);
      const Vector3d front = arm ? Vector3d(Vector3d::UnitZ()) : Vector3d(-Vector3d::UnitZ());
      const Vector3d anatomical = limb->bind_upper_dir.cross(front);
      limb->bind_hinge =
          bent.norm() > std::sin(kStraightBelowRad) ? bent.normalized() : anatomical.normalized();
    }
  }
}

void BodyPoser::Reset() {
  for (Limb* limb : {&arms_[0], &arms_[1], &legs_[0], &legs_[1]}) {
    limb->last_hinge_in_parent.reset();
  }
}

void BodyPoser::AimLimb(const KinectFrame& frame, const Quaterniond& parent_world, Limb* limb,
                        std::vector<Quaterniond>* world) const {
  auto set = [world](int joint, const Quaterniond& q) {
    if (joint >= 0) (*world)[static_cast<size_t>(joint)] = q;
  };
  const auto& root = frame[static_cast<size_t>(limb->root_kinect)];
  const auto& middle = frame[static_cast<size_t>(limb->middle_kinect)];
  const auto& end = frame[static_cast<size_t>(limb->end_kinect)];
  set(limb->upper, parent_world);
  set(limb->lower, parent_world);
  set(limb->end, parent_world);
  if (!root || !middle || !Usable(*middle - *root)) return;
  const Vector3d upper_dir = (*middle - *root).normalized();
  std::optional<Vector3d> lower_dir;
  if (end && Usable(*end - *middle)) lower_dir = (*end - *middle).normalized();

  // The hinge this frame cannot see: last bent frame's, carried by the parent; else the bind
  // hinge carried by the shortest arc that aims the upper bone.
  const Vector3d carried_bind =
      Quaterniond::FromTwoVectors(parent_world * limb->bind_upper_dir, upper_dir) *
      (parent_world * limb->bind_hinge);
  std::optional<Vector3d> fallback;
  if (limb->last_hinge_in_parent) {
    fallback = Perpendicular(parent_world * *limb->last_hinge_in_parent, upper_dir);
  }
  if (!fallback) fallback = Perpendicular(carried_bind, upper_dir);
  if (!fallback) fallback = Perpendicular(Vector3d::UnitX(), upper_dir);
  if (!fallback) fallback = Perpendicular(Vector3d::UnitY(), upper_dir);

  Vector3d hinge = *fallback;
  if (lower_dir) {
    const Vector3d cross = upper_dir.cross(*lower_dir);
    const double bend = std::atan2(cross.norm(), upper_dir.dot(*lower_dir));
    const double trust = Smoothstep(kStraightBelowRad, kBentAboveRad, bend);
    if (trust > 0.0) {
      const Vector3d observed = cross.normalized();
      const Vector3d blended = (1.0 - trust) * hinge + trust * observed;
      hinge = blended.norm() > 1e-3 ? blended.normalized() : (trust >= 0.5 ? observed : hinge);
    }
  }
  if (auto h = Perpendicular(hinge, upper_dir)) hinge = *h;
  limb->last_hinge_in_parent = parent_world.conjugate() * hinge;

  const Quaterniond upper_world =
      FrameToFrame(limb->bind_upper_dir, limb->bind_hinge, upper_dir, hinge);
  set(limb->upper, upper_world);
  Quaterniond lower_world = upper_world;
  if (lower_dir) {
    // The elbow or knee is a hinge: the lower bone turns about the same axis as the upper.
    const auto lower_hinge = Perpendicular(hinge, *lower_dir);
    const auto bind_lower_hinge = Perpendicular(limb->bind_hinge, limb->bind_lower_dir);
    if (lower_hinge && bind_lower_hinge) {
      lower_world = FrameToFrame(limb->bind_lower_dir, *bind_lower_hinge, *lower_dir, *lower_hinge);
    } else {
      lower_world =
          Quaterniond::FromTwoVectors(upper_world * limb->bind_lower_dir, *lower_dir) * upper_world;
    }
  }
  set(limb->lower, lower_world);
  set(limb->end, lower_world);  // Hands and feet follow; Kinect's hand joints are too noisy.
}

BodyPose BodyPoser::Pose(const KinectFrame& frame) {
  const size_t n = body_.joints.size();
  std::vector<Quaterniond> world(n, Quaterniond::Identity());
  std::vector<uint8_t> posed(n, 0);
  auto at = [&frame](int kinect) -> const std::optional<Vector3d>& {
    return frame[static_cast<size_t>(kinect)];
  };
  auto set = [&](int joint, const Quaterniond& q) {
    if (joint < 0) return;
    world[static_cast<size_t>(joint)] = q;
    posed[static_cast<size_t>(joint)] = 1;
  };
  // A segment much shorter than the body's says nothing about its direction: a skeleton fitted
  // to a stream has zero-length collar joints (its Neck on its SpineShoulder), whose centimetre
  // of noise would otherwise turn the neck as far as its limit.
  auto difference = [&](int a, int b) -> std::optional<Vector3d> {
    if (!at(a) || !at(b) || !HasBind(body_, a) || !HasBind(body_, b)) return std::nullopt;
    const Vector3d d = *at(a) - *at(b);
    const double bind = (KinectBindPoint(body_, a) - KinectBindPoint(body_, b)).norm();
    if (!Usable(d) || d.norm() < kShortestSegmentShare * bind) return std::nullopt;
    return d;
  };

  // The trunk's up: the spine as far as the frame has it.
  std::optional<Vector3d> up = difference(kinect::kSpineShoulder, kinect::kSpineBase);
  int up_top = kinect::kSpineShoulder, up_bottom = kinect::kSpineBase;
  if (!up) {
    up = difference(kinect::kSpineShoulder, kinect::kSpineMid);
    up_top = kinect::kSpineShoulder;
    up_bottom = kinect::kSpineMid;
  }
  const auto hip_line = difference(kinect::kHip[0], kinect::kHip[1]);
  const auto shoulder_line = difference(kinect::kShoulder[0], kinect::kShoulder[1]);
  auto bind_line = [&](int left, int right) -> Vector3d {
    return KinectBindPoint(body_, left) - KinectBindPoint(body_, right);
  };
  const Vector3d bind_up = KinectBindPoint(body_, up_top) - KinectBindPoint(body_, up_bottom);

  Quaterniond pelvis = Quaterniond::Identity();
  Quaterniond chest = Quaterniond::Identity();
  if (up && (hip_line || shoulder_line)) {
    // The pelvis faces where the hips do (the shoulders when a stream has no legs); the chest
    // where the shoulders do; the spine bones share the twist between them.
    const Vector3d observed_up = *up;
    if (hip_line) {
      const Vector3d line = *hip_line;
      pelvis =
          FrameToFrame(bind_up, bind_line(kinect::kHip[0], kinect::kHip[1]), observed_up, line);
    } else {
      const Vector3d line = *shoulder_line;
      pelvis = FrameToFrame(bind_up, bind_line(kinect::kShoulder[0], kinect::kShoulder[1]),
                            observed_up, line);
    }
    chest = pelvis;
    if (shoulder_line) {
      std::optional<Vector3d> chest_up = difference(kinect::kSpineShoulder, kinect::kSpineMid);
      Vector3d bind_chest_up = KinectBindPoint(body_, kinect::kSpineShoulder) -
                               KinectBindPoint(body_, kinect::kSpineMid);
      if (!chest_up) {
        chest_up = up;
        bind_chest_up = bind_up;
      }
      chest = FrameToFrame(bind_chest_up, bind_line(kinect::kShoulder[0], kinect::kShoulder[1]),
                           *chest_up, *shoulder_line);
    }
  }
  set(pelvis_, pelvis);
  set(spine_[0], pelvis.slerp(1.0 / 3.0, chest));
  set(spine_[1], pelvis.slerp(2.0 / 3.0, chest));
  set(spine_[2], chest);

  // Clavicles and neck: limited turns from the chest toward the observed shoulder and head.
  auto limited_from_chest = [&](int to, double limit) {
    const auto observed = difference(to, kinect::kSpineShoulder);
    const Vector3d bind =
        KinectBindPoint(body_, to) - KinectBindPoint(body_, kinect::kSpineShoulder);
    if (!observed || !Usable(bind)) return chest;
    return chest * LimitedArc(bind, chest.conjugate() * *observed, limit);
  };
  Quaterniond clavicle[2];
  for (int s = 0; s < 2; ++s) {
    clavicle[s] = limited_from_chest(kinect::kShoulder[s], kClavicleLimitRad);
    set(clavicle_[s], clavicle[s]);
  }
  const Quaterniond neck =
      limited_from_chest(at(kinect::kNeck) ? kinect::kNeck : kinect::kHead, kNeckLimitRad);
  set(neck_, neck);
  Quaterniond head = neck;
  if (at(kinect::kNeck) && at(kinect::kHead)) {
    const auto observed = difference(kinect::kHead, kinect::kNeck);
    const Vector3d bind =
        KinectBindPoint(body_, kinect::kHead) - KinectBindPoint(body_, kinect::kNeck);
    if (observed && Usable(bind)) {
      head = LimitedArc(neck * bind, *observed, kNeckLimitRad) * neck;
    }
  }
  set(head_, head);

  for (int s = 0; s < 2; ++s) {
    AimLimb(frame, clavicle[s], &arms_[s], &world);
    AimLimb(frame, pelvis, &legs_[s], &world);
    for (const Limb* limb : {&arms_[s], &legs_[s]}) {
      for (int joint : {limb->upper, limb->lower, limb->end}) {
        if (joint >= 0) posed[static_cast<size_t>(joint)] = 1;
      }
    }
  }

  // Every other bone (fingers, toes, the root) keeps its bind orientation relative to its parent.
  BodyPose pose;
  pose.local_rotations.resize(n);
  for (size_t j = 0; j < n; ++j) {
    const int parent = body_.joints[j].parent;
    if (!posed[j])
      world[j] = parent < 0 ? Quaterniond::Identity() : world[static_cast<size_t>(parent)];
    const Quaterniond parent_world =
        parent < 0 ? Quaterniond::Identity() : world[static_cast<size_t>(parent)];
    pose.local_rotations[j] = (parent_world.conjugate() * world[j]).normalized().cast<float>();
  }

  // Place the body: its SpineBase on the frame's (the SpineShoulder or the shoulders' midpoint
  // for streams without a pelvis).
  const auto skinning = SkinningTransforms(body_, pose.local_rotations, Eigen::Vector3f::Zero());
  const KinectFrame unplaced = PosedKinectJoints(body_, skinning);
  for (int anchor :
       {kinect::kSpineBase, kinect::kSpineShoulder, kinect::kShoulder[0], kinect::kShoulder[1]}) {
    const auto& observed = at(anchor);
    const auto& posed_anchor = unplaced[static_cast<size_t>(anchor)];
    if (observed && posed_anchor) {
      pose.root_translation = (*observed - *posed_anchor).cast<float>();
      break;
    }
  }
  return pose;
}

KinectFrame PosedKinectJoints(const HumanBody& body, std::span<const Eigen::Affine3f> skinning) {
  // The bone that carries each Kinect point (PROVENANCE.md, "Kinect v2 mapping").
  static const std::array<const char*, 25> kBone = {
      "pelvis",     "",        "neck_01",    "head",        "clavicle_l", "upperarm_l",
      "lowerarm_l", "hand_l",  "clavicle_r", "upperarm_r",  "lowerarm_r", "hand_r",
      "pelvis",     "thigh_l", "calf_l",     "foot_l",      "pelvis",     "thigh_r",
      "calf_r",     "foot_r",  "spine_03",   "middle_03_l", "thumb_03_l", "middle_03_r",
      "thumb_03_r"};
  KinectFrame out;
  for (int k = 0; k < 25; ++k) {
    const auto it = body.kinect_bind_positions.find(std::string(motion::kKinectJointNames[k]));
    if (it == body.kinect_bind_positions.end()) continue;
    const Vector3d& point = it->second;
    int bone = -1;
    if (k == kinect::kSpineMid) {
      // SpineMid lies on the spine chain: the spine bone nearest to it carries it.
      double best = 1e30;
      for (const char* name : {"spine_01", "spine_02", "spine_03"}) {
        const int j = body.JointIndex(name);
        if (j < 0) continue;
        const BodyJoint& joint = body.joints[static_cast<size_t>(j)];
        const double t = AlongBone(joint, point);
        const double distance = (joint.head + t * (joint.tail - joint.head) - point).norm();
        if (distance < best) {
          best = distance;
          bone = j;
        }
      }
    } else {
      bone = body.JointIndex(kBone[static_cast<size_t>(k)]);
    }
    if (bone < 0 || static_cast<size_t>(bone) >= skinning.size()) continue;
    out[static_cast<size_t>(k)] =
        (skinning[static_cast<size_t>(bone)] * point.cast<float>()).cast<double>();
  }
  return out;
}

}  // namespace vt::vision
