#include "vision/body_variation.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <map>

#include "motion/kinect_joints.h"
#include "vision/seeded_draw.h"
#include "vision/triangle_mesh.h"

namespace vt::vision {
namespace {

double Clamp01(double x) { return std::clamp(x, 0.0, 1.0); }

// 0 at x <= 0, 1 at x >= 1, smooth (C1) between: transitions of an offset without a crease.
double Smoothstep(double x) {
  const double t = Clamp01(x);
  return t * t * (3 - 2 * t);
}

std::string FormatWeight(double w) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof(text), w);
  return std::string(text, result.ptr);
}

}  // namespace

// ---- Blending ----

Result<HumanBody> BlendBodies(const HumanBody& a, const HumanBody& b, double weight_b) {
  const auto fail = [&](const std::string& why) {
    return Error{"", 0, "cannot blend bodies " + a.name + " and " + b.name + ": " + why};
  };
  if (!(weight_b >= 0 && weight_b <= 1))
    return fail("the weight " + FormatWeight(weight_b) + " is outside [0, 1]");
  const size_t n = a.positions.size();
  if (b.positions.size() != n)
    return fail("vertex counts differ (" + std::to_string(n) + " and " +
                std::to_string(b.positions.size()) + "): not one topology");
  for (const HumanBody* body : {&a, &b}) {
    if (body->normals.size() != n || body->influence_joints.size() != n ||
        body->influence_weights.size() != n)
      return fail(body->name + " has per-vertex arrays of different lengths");
  }
  if (a.triangles != b.triangles) return fail("the triangles differ: not one topology");
  if (a.joints.size() != b.joints.size())
    return fail("joint counts differ (" + std::to_string(a.joints.size()) + " and " +
                std::to_string(b.joints.size()) + ")");
  for (size_t j = 0; j < a.joints.size(); ++j) {
    if (a.joints[j].name != b.joints[j].name || a.joints[j].parent != b.joints[j].parent)
      return fail("joint " + std::to_string(j) + " differs (" + a.joints[j].name + " and " +
                  b.joints[j].name + ")");
  }
  for (size_t v = 0; v < n; ++v) {
    for (size_t k = 0; k < 4; ++k) {
      const bool used = a.influence_weights[v][static_cast<int>(k)] > 0 ||
                        b.influence_weights[v][static_cast<int>(k)] > 0;
      if (used && a.influence_joints[v][k] != b.influence_joints[v][k])
        return fail("vertex " + std::to_string(v) + " has different influence joints");
    }
  }
  for (const auto& [name, point] : a.kinect_bind_positions) {
    if (!b.kinect_bind_positions.contains(name)) return fail(b.name + " lacks Kinect " + name);
  }
  if (a.kinect_bind_positions.size() != b.kinect_bind_positions.size())
    return fail("the Kinect bind points differ");

  const double wa = 1 - weight_b;
  const float fa = static_cast<float>(wa), fb = static_cast<float>(weight_b);
  HumanBody out = a;
  out.name = a.name + "+" + b.name + "@" + FormatWeight(weight_b);
  for (size_t v = 0; v < n; ++v) {
    out.positions[v] = fa * a.positions[v] + fb * b.positions[v];
    const Eigen::Vector3f normal = fa * a.normals[v] + fb * b.normals[v];
    // Opposite normals (never seen in one topology) keep a's rather than divide by zero.
    if (normal.norm() > 1e-6f) out.normals[v] = normal.normalized();
    Eigen::Vector4f weights = fa * a.influence_weights[v] + fb * b.influence_weights[v];
    const float sum = weights.sum();
    if (sum > 0) weights /= sum;
    out.influence_weights[v] = weights;
  }
  for (size_t j = 0; j < a.joints.size(); ++j) {
    out.joints[j].head = wa * a.joints[j].head + weight_b * b.joints[j].head;
    out.joints[j].tail = wa * a.joints[j].tail + weight_b * b.joints[j].tail;
  }
  for (auto& [name, point] : out.kinect_bind_positions)
    point = wa * a.kinect_bind_positions.at(name) + weight_b * b.kinect_bind_positions.at(name);
  return out;
}

// ---- Lengths ----

namespace {

using Length = std::optional<double>;
using motion::KinectJointIndex;

const std::optional<Eigen::Vector3d>& Joint(const KinectFrame& joints, std::string_view name) {
  return joints[static_cast<size_t>(KinectJointIndex(name))];
}

Length Distance(const KinectFrame& joints, std::string_view from, std::string_view to) {
  const auto& a = Joint(joints, from);
  const auto& b = Joint(joints, to);
  if (!a || !b) return std::nullopt;
  return (*a - *b).norm();
}

Length Sum(Length a, Length b) {
  if (!a || !b) return std::nullopt;
  return *a + *b;
}

// The eight lengths as pointers, for the loops that treat them alike.
std::array<Length*, 8> Fields(BodyLengths* l) {
  return {&l->upper_arm_left, &l->upper_arm_right, &l->forearm_left, &l->forearm_right,
          &l->shoulder_width, &l->trunk,           &l->leg_left,     &l->leg_right};
}
std::array<const Length*, 8> Fields(const BodyLengths* l) {
  return {&l->upper_arm_left, &l->upper_arm_right, &l->forearm_left, &l->forearm_right,
          &l->shoulder_width, &l->trunk,           &l->leg_left,     &l->leg_right};
}

}  // namespace

BodyLengths MeasureKinectLengths(const KinectFrame& joints) {
  BodyLengths out;
  out.upper_arm_left = Distance(joints, "ShoulderLeft", "ElbowLeft");
  out.upper_arm_right = Distance(joints, "ShoulderRight", "ElbowRight");
  out.forearm_left = Distance(joints, "ElbowLeft", "WristLeft");
  out.forearm_right = Distance(joints, "ElbowRight", "WristRight");
  out.shoulder_width = Distance(joints, "ShoulderLeft", "ShoulderRight");
  out.trunk = Distance(joints, "SpineBase", "SpineShoulder");
  out.leg_left =
      Sum(Distance(joints, "HipLeft", "KneeLeft"), Distance(joints, "KneeLeft", "AnkleLeft"));
  out.leg_right =
      Sum(Distance(joints, "HipRight", "KneeRight"), Distance(joints, "KneeRight", "AnkleRight"));
  return out;
}

BodyLengths MedianKinectLengths(std::span<const KinectFrame> frames) {
  std::array<std::vector<double>, 8> values;
  for (const KinectFrame& frame : frames) {
    const BodyLengths lengths = MeasureKinectLengths(frame);
    const auto fields = Fields(&lengths);
    for (size_t i = 0; i < fields.size(); ++i) {
      if (*fields[i]) values[i].push_back(**fields[i]);
    }
  }
  BodyLengths out;
  const auto fields = Fields(&out);
  for (size_t i = 0; i < fields.size(); ++i) {
    std::vector<double>& v = values[i];
    if (v.empty()) continue;
    std::sort(v.begin(), v.end());
    const size_t mid = v.size() / 2;
    *fields[i] = v.size() % 2 == 1 ? v[mid] : 0.5 * (v[mid - 1] + v[mid]);
  }
  return out;
}

BodyLengths MeasureBodyLengths(const HumanBody& body) {
  KinectFrame joints;
  for (size_t i = 0; i < joints.size(); ++i) {
    const auto found = body.kinect_bind_positions.find(std::string(motion::kKinectJointNames[i]));
    if (found != body.kinect_bind_positions.end()) joints[i] = found->second;
  }
  return MeasureKinectLengths(joints);
}

BodyLengths SymmetricLengths(const BodyLengths& lengths) {
  BodyLengths out = lengths;
  const auto mean = [](Length* left, Length* right) {
    if (*left && *right) {
      *left = *right = 0.5 * (**left + **right);
    } else if (*left) {
      *right = *left;
    } else if (*right) {
      *left = *right;
    }
  };
  mean(&out.upper_arm_left, &out.upper_arm_right);
  mean(&out.forearm_left, &out.forearm_right);
  mean(&out.leg_left, &out.leg_right);
  return out;
}

LengthRatios RatiosToward(const BodyLengths& current, const BodyLengths& target,
                          const LengthLimits& limits) {
  const auto ratio = [&](const Length& now, const Length& wanted) {
    if (!now || !wanted || !(*now > 1e-6) || !(*wanted > 0)) return 1.0;
    return std::clamp(*wanted / *now, limits.min_ratio, limits.max_ratio);
  };
  LengthRatios out;
  out.upper_arm_left = ratio(current.upper_arm_left, target.upper_arm_left);
  out.upper_arm_right = ratio(current.upper_arm_right, target.upper_arm_right);
  out.forearm_left = ratio(current.forearm_left, target.forearm_left);
  out.forearm_right = ratio(current.forearm_right, target.forearm_right);
  out.shoulder_width = ratio(current.shoulder_width, target.shoulder_width);
  out.trunk = ratio(current.trunk, target.trunk);
  if (limits.scale_legs) {
    out.leg_left = ratio(current.leg_left, target.leg_left);
    out.leg_right = ratio(current.leg_right, target.leg_right);
  }
  return out;
}

// ---- Scaling the bones ----

namespace {

// A Kinect bind point as the rig defines it (PROVENANCE.md, "Kinect v2 mapping"): `along` of the
// way from `joint`'s head to its tail, or, with `mid_with`, the midpoint of the two heads.
struct KinectRigPoint {
  std::string_view kinect;
  std::string_view joint;
  double along = 0;
  std::string_view mid_with = {};
};
constexpr KinectRigPoint kKinectRigPoints[] = {
    {"SpineBase", "pelvis"},
    {"SpineMid", "spine_03", 0.8},
    {"SpineShoulder", "neck_01"},
    {"Neck", "neck_01", 0.75},
    {"Head", "head", 0.65},
    {"ShoulderLeft", "upperarm_l"},
    {"ShoulderRight", "upperarm_r"},
    {"ElbowLeft", "lowerarm_l"},
    {"ElbowRight", "lowerarm_r"},
    {"WristLeft", "hand_l"},
    {"WristRight", "hand_r"},
    {"HandLeft", "hand_l", 0, "middle_01_l"},
    {"HandRight", "hand_r", 0, "middle_01_r"},
    {"HandTipLeft", "middle_03_l", 1},
    {"HandTipRight", "middle_03_r", 1},
    {"ThumbLeft", "thumb_03_l", 1},
    {"ThumbRight", "thumb_03_r", 1},
    {"HipLeft", "thigh_l"},
    {"HipRight", "thigh_r"},
    {"KneeLeft", "calf_l"},
    {"KneeRight", "calf_r"},
    {"AnkleLeft", "foot_l"},
    {"AnkleRight", "foot_r"},
    {"FootLeft", "ball_l"},
    {"FootRight", "ball_r"},
};

std::optional<Eigen::Vector3d> RigPoint(const HumanBody& body, const KinectRigPoint& point) {
  const int j = body.JointIndex(std::string(point.joint));
  if (j < 0) return std::nullopt;
  const BodyJoint& joint = body.joints[static_cast<size_t>(j)];
  const Eigen::Vector3d p = joint.head + point.along * (joint.tail - joint.head);
  if (point.mid_with.empty()) return p;
  const int m = body.JointIndex(std::string(point.mid_with));
  if (m < 0) return std::nullopt;
  return 0.5 * (p + body.joints[static_cast<size_t>(m)].head);
}

}  // namespace

HumanBody ScaledByRatios(const HumanBody& body, const LengthRatios& ratios) {
  const size_t n = body.joints.size();
  // scale[j]: factor on joint j's offset from its parent's head; bone[j]: factor on bone j's own
  // head->tail (for a tail that is no child's head); shift[j]: added to joint j's offset.
  std::vector<double> scale(n, 1.0), bone(n, 1.0);
  std::vector<Eigen::Vector3d> shift(n, Eigen::Vector3d::Zero());
  const auto set = [&](std::string_view name, double offset_factor, double bone_factor) {
    const int j = body.JointIndex(std::string(name));
    if (j < 0) return;
    scale[static_cast<size_t>(j)] = std::clamp(offset_factor, 1e-3, 10.0);
    bone[static_cast<size_t>(j)] = std::clamp(bone_factor, 1e-3, 10.0);
  };
  const auto set_bone = [&](std::string_view name, double factor) {
    const int j = body.JointIndex(std::string(name));
    if (j >= 0) bone[static_cast<size_t>(j)] = std::clamp(factor, 1e-3, 10.0);
  };
  // The trunk runs pelvis -> spine_01..03 -> neck_01: scaling every offset on it scales
  // SpineBase -> SpineShoulder exactly. The clavicles rise with the neck's base (so the shoulders
  // stay level with it and the neck keeps its length), both by the same amount, so the trunk
  // does not change the shoulder width.
  set_bone("pelvis", ratios.trunk);
  for (std::string_view name : {"spine_01", "spine_02", "spine_03", "neck_01"})
    set(name, ratios.trunk, name == "neck_01" ? 1.0 : ratios.trunk);
  const int chest = body.JointIndex("spine_03"), neck = body.JointIndex("neck_01");
  Eigen::Vector3d neck_rise = Eigen::Vector3d::Zero();  // neck_01 relative to spine_03
  if (chest >= 0 && neck >= 0) {
    neck_rise =
        (std::clamp(ratios.trunk, 1e-3, 10.0) - 1) * (body.joints[static_cast<size_t>(neck)].head -
                                                      body.joints[static_cast<size_t>(chest)].head);
    for (std::string_view name : {"clavicle_l", "clavicle_r"}) {
      const int j = body.JointIndex(std::string(name));
      if (j >= 0 && body.joints[static_cast<size_t>(j)].parent == chest)
        shift[static_cast<size_t>(j)] += neck_rise;
    }
  }
  set_bone("upperarm_l", ratios.upper_arm_left);
  set_bone("upperarm_r", ratios.upper_arm_right);
  set("lowerarm_l", ratios.upper_arm_left, ratios.forearm_left);
  set("lowerarm_r", ratios.upper_arm_right, ratios.forearm_right);
  set("hand_l", ratios.forearm_left, 1.0);
  set("hand_r", ratios.forearm_right, 1.0);
  set_bone("thigh_l", ratios.leg_left);
  set_bone("thigh_r", ratios.leg_right);
  set("calf_l", ratios.leg_left, ratios.leg_left);
  set("calf_r", ratios.leg_right, ratios.leg_right);
  set("foot_l", ratios.leg_left, 1.0);
  set("foot_r", ratios.leg_right, 1.0);
  // Shoulder width: each arm moves half the change, along the line between the shoulders.
  const int arm_l = body.JointIndex("upperarm_l"), arm_r = body.JointIndex("upperarm_r");
  if (arm_l >= 0 && arm_r >= 0) {
    const Eigen::Vector3d across =
        body.joints[static_cast<size_t>(arm_l)].head - body.joints[static_cast<size_t>(arm_r)].head;
    const Eigen::Vector3d half = 0.5 * (std::clamp(ratios.shoulder_width, 1e-3, 10.0) - 1) * across;
    shift[static_cast<size_t>(arm_l)] = half;
    shift[static_cast<size_t>(arm_r)] = -half;
  }

  HumanBody out = body;
  for (size_t j = 0; j < n; ++j) {
    const BodyJoint& joint = body.joints[j];
    if (joint.parent < 0) continue;  // The root stays on the ground.
    const size_t p = static_cast<size_t>(joint.parent);
    out.joints[j].head =
        out.joints[p].head + scale[j] * (joint.head - body.joints[p].head) + shift[j];
  }
  // Longer legs lift the body so its feet stay on the floor.
  const int foot_l = body.JointIndex("foot_l"), foot_r = body.JointIndex("foot_r");
  if (foot_l >= 0 && foot_r >= 0) {
    const double drop = 0.5 * (out.joints[static_cast<size_t>(foot_l)].head.y() -
                               body.joints[static_cast<size_t>(foot_l)].head.y() +
                               out.joints[static_cast<size_t>(foot_r)].head.y() -
                               body.joints[static_cast<size_t>(foot_r)].head.y());
    for (size_t j = 0; j < n; ++j) {
      if (body.joints[j].parent >= 0) out.joints[j].head.y() -= drop;
    }
  }
  // A tail that is a child's head follows that child; any other scales with its own bone.
  for (size_t j = 0; j < n; ++j) {
    const BodyJoint& joint = body.joints[j];
    out.joints[j].tail = out.joints[j].head + bone[j] * (joint.tail - joint.head);
    for (size_t c = j + 1; c < n; ++c) {
      if (body.joints[c].parent == static_cast<int>(j) &&
          (body.joints[c].head - joint.tail).norm() < 1e-4) {
        out.joints[j].tail = out.joints[c].head + (joint.tail - body.joints[c].head);
        break;
      }
    }
  }
  // The upper chest (spine_03 beyond its tail) moves with the clavicles and the neck's base.
  if (chest >= 0 && neck >= 0) {
    const size_t c = static_cast<size_t>(chest);
    out.joints[c].tail =
        body.joints[c].tail + (out.joints[c].head - body.joints[c].head) + neck_rise;
  }

  // Each vertex: the weighted displacement of its bones at its place along each.
  std::vector<Eigen::Vector3d> head_shift(n), tail_shift(n);
  for (size_t j = 0; j < n; ++j) {
    head_shift[j] = out.joints[j].head - body.joints[j].head;
    tail_shift[j] = out.joints[j].tail - body.joints[j].tail;
  }
  for (size_t v = 0; v < body.positions.size(); ++v) {
    const Eigen::Vector3d p = body.positions[v].cast<double>();
    Eigen::Vector3d move = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) {
      const double w = body.influence_weights[v][k];
      const size_t j = body.influence_joints[v][static_cast<size_t>(k)];
      if (w == 0 || j >= n) continue;
      const double u = AlongBone(body.joints[j], p);
      move += w * (head_shift[j] + u * (tail_shift[j] - head_shift[j]));
    }
    out.positions[v] = (p + move).cast<float>();
  }
  for (const KinectRigPoint& point : kKinectRigPoints) {
    auto found = out.kinect_bind_positions.find(std::string(point.kinect));
    const auto before = RigPoint(body, point), after = RigPoint(out, point);
    if (found != out.kinect_bind_positions.end() && before && after)
      found->second += *after - *before;
  }
  return out;
}

HumanBody ScaledToLengths(const HumanBody& body, const BodyLengths& target,
                          const LengthLimits& limits) {
  return ScaledByRatios(body, RatiosToward(MeasureBodyLengths(body), target, limits));
}

// ---- Clothes and hair ----

namespace {

// What covers the body at one place: an offset outward from the skin and an albedo.
struct Cover {
  double offset = 0;
  double albedo = 0;
};

// How the covering of a joint's skin is found.
enum class Region : uint8_t { kSkin, kTrunkAndLegs, kUpperArm, kForearm, kHead };

Region RegionOf(std::string_view name) {
  if (name.starts_with("upperarm_")) return Region::kUpperArm;
  if (name.starts_with("lowerarm_")) return Region::kForearm;
  if (name == "head") return Region::kHead;
  for (std::string_view prefix :
       {"pelvis", "spine_", "clavicle_", "thigh_", "calf_", "foot_", "ball_"}) {
    if (name.starts_with(prefix)) return Region::kTrunkAndLegs;
  }
  return Region::kSkin;  // Root, neck, hands and fingers.
}

// The body's landmarks the coverings are placed by, bind pose, metres.
struct Landmarks {
  double waist_y = 1.0;  // spine_01's head: the trousers' waistband, where the shirt flares from
  double hem_y = 0.9;    // the shirt's hem, a little below the hip joints
  double ankle_y = 0.1;  // where the trousers end, a little above the ankle joints
  double head_low_y = 1.55, head_high_y = 1.75;  // the head bone's head and tail
  // Per joint: where along the arm its bone starts (metres from the shoulder), and the arm's
  // cuff (where the sleeve meets the skin), for the upper arms and forearms.
  std::vector<double> arm_start, cuff;
};

constexpr double kHemBelowHip = 0.03;  // a shirt ends just below the hip joints
constexpr double kHemBand = 0.04;      // the hem closes from the flare onto the trousers
constexpr double kTrousersAboveAnkle = 0.02;
constexpr double kTrousersBand = 0.03;        // the trousers close onto the skin above the ankle
constexpr double kShortSleeveFraction = 0.5;  // of the upper arm, from the shoulder
constexpr double kHairlineBand = 0.25;        // of the head's height, where hair thins to nothing

double JointY(const HumanBody& body, std::string_view name, double fallback) {
  const int j = body.JointIndex(std::string(name));
  return j < 0 ? fallback : body.joints[static_cast<size_t>(j)].head.y();
}

Landmarks FindLandmarks(const HumanBody& body, const Clothing& clothing) {
  Landmarks out;
  out.waist_y = JointY(body, "spine_01", out.waist_y);
  const double hip_y = 0.5 * (JointY(body, "thigh_l", 0.9) + JointY(body, "thigh_r", 0.9));
  out.hem_y = std::min(hip_y - kHemBelowHip, out.waist_y - 0.01);
  out.ankle_y =
      0.5 * (JointY(body, "foot_l", 0.08) + JointY(body, "foot_r", 0.08)) + kTrousersAboveAnkle;
  const int head = body.JointIndex("head");
  if (head >= 0) {
    out.head_low_y = body.joints[static_cast<size_t>(head)].head.y();
    out.head_high_y =
        std::max(body.joints[static_cast<size_t>(head)].tail.y(), out.head_low_y + 0.05);
  }
  const size_t n = body.joints.size();
  out.arm_start.assign(n, 0.0);
  out.cuff.assign(n, 0.0);
  for (const char* side : {"_l", "_r"}) {
    const int upper = body.JointIndex(std::string("upperarm") + side);
    const int lower = body.JointIndex(std::string("lowerarm") + side);
    if (upper < 0 || lower < 0) continue;
    const BodyJoint& u = body.joints[static_cast<size_t>(upper)];
    const BodyJoint& l = body.joints[static_cast<size_t>(lower)];
    const double upper_length = (u.tail - u.head).norm();
    const double arm_length = upper_length + (l.tail - l.head).norm();
    double cuff = 0;
    if (clothing.sleeve == Sleeve::kShort) cuff = kShortSleeveFraction * upper_length;
    if (clothing.sleeve == Sleeve::kLong) cuff = arm_length;
    out.arm_start[static_cast<size_t>(lower)] = upper_length;
    out.cuff[static_cast<size_t>(upper)] = out.cuff[static_cast<size_t>(lower)] = cuff;
  }
  return out;
}

// Shirt above the hem (its ease, flaring from the waist), trousers below, skin below the
// trousers' end; each change smooth over a band, so the offset is continuous in height.
Cover TrunkAndLegsCover(double y, const Landmarks& at, const Clothing& c) {
  const double ease = c.shirt_ease_m, flare = c.hem_flare_m, trousers = c.trousers_m;
  if (y >= at.waist_y) return {ease, c.shirt_albedo};
  if (y >= at.hem_y)
    return {ease + (flare - ease) * (at.waist_y - y) / (at.waist_y - at.hem_y), c.shirt_albedo};
  if (y >= at.hem_y - kHemBand) {
    const double f = Smoothstep((at.hem_y - y) / kHemBand);
    return {flare + (trousers - flare) * f, f < 0.5 ? c.shirt_albedo : c.trousers_albedo};
  }
  if (y >= at.ankle_y + kTrousersBand) return {trousers, c.trousers_albedo};
  const double f = Smoothstep((y - at.ankle_y) / kTrousersBand);
  return {trousers * f, f > 0 ? c.trousers_albedo : c.skin_albedo};
}

// A sleeve at `s` metres along the arm from the shoulder: from the shirt's ease it widens to
// its looseness toward the cuff, then closes onto the skin over the last few centimetres.
Cover SleeveCover(double s, double cuff, const Clothing& c) {
  if (s >= cuff || cuff <= 0) return {0, c.skin_albedo};
  const double loose = c.sleeve_looseness_m;
  const double band = std::clamp(1.5 * loose, 0.03, 0.5 * cuff);  // slope at most ~1
  const double start = std::min(c.shirt_ease_m, loose);
  const double widest = cuff - band;
  if (s <= widest) return {start + (loose - start) * s / widest, c.shirt_albedo};
  return {loose * (1 - Smoothstep((s - widest) / band)), c.shirt_albedo};
}

// Hair: thickest on the crown, thinning to nothing at a hairline that is high on the forehead
// and low at the nape (by the normal's facing, +Z forward).
Cover HairCover(const Eigen::Vector3d& p, const Eigen::Vector3d& normal, const Landmarks& at,
                const Clothing& c) {
  const double t = (p.y() - at.head_low_y) / (at.head_high_y - at.head_low_y);
  const double hairline = 0.5 + 0.2 * std::clamp(normal.z(), -1.0, 1.0);
  const double grown = Smoothstep((t - hairline) / kHairlineBand);
  const double offset = c.hair_m * grown * (0.35 + 0.65 * Clamp01(t));
  return {offset, grown >= 0.5 ? c.hair_albedo : c.skin_albedo};
}

}  // namespace

Clothing RandomClothing(std::mt19937* rng) {
  Clothing c;
  const double sleeve = UniformDraw(rng, 0, 1);
  c.sleeve = sleeve < 0.2 ? Sleeve::kNone : sleeve < 0.6 ? Sleeve::kShort : Sleeve::kLong;
  c.sleeve_looseness_m = UniformDraw(rng, 0.01, 0.05);
  c.shirt_ease_m = UniformDraw(rng, 0.003, 0.01);
  c.hem_flare_m = UniformDraw(rng, 0.01, 0.04);
  c.trousers_m = UniformDraw(rng, 0.005, 0.02);
  c.hair_m = UniformDraw(rng, 0, 0.04);
  c.skin_albedo = static_cast<float>(UniformDraw(rng, 0.5, 0.7));
  c.shirt_albedo = static_cast<float>(UniformDraw(rng, 0.15, 0.8));
  c.trousers_albedo = static_cast<float>(UniformDraw(rng, 0.15, 0.8));
  const bool dark_hair = UniformDraw(rng, 0, 1) < 2.0 / 3.0;
  c.hair_albedo =
      static_cast<float>(dark_hair ? UniformDraw(rng, 0.1, 0.3) : UniformDraw(rng, 0.3, 0.6));
  return c;
}

std::vector<uint8_t> DominantJoints(const HumanBody& body) {
  std::vector<uint8_t> out(body.positions.size(), kNoBodyPart);
  for (size_t v = 0; v < body.positions.size() && v < body.influence_weights.size(); ++v) {
    float best = 0;
    for (int k = 0; k < 4; ++k) {
      const float w = body.influence_weights[v][k];
      const uint8_t j = body.influence_joints[v][static_cast<size_t>(k)];
      if (w > best && j < kNoBodyPart) {
        best = w;
        out[v] = j;
      }
    }
  }
  return out;
}

DressedBody Dress(const HumanBody& body, const Clothing& clothing) {
  const Landmarks at = FindLandmarks(body, clothing);
  const size_t n = body.joints.size();
  std::vector<Region> regions(n);
  for (size_t j = 0; j < n; ++j) regions[j] = RegionOf(body.joints[j].name);

  DressedBody out;
  out.body = body;
  out.vertex_parts = DominantJoints(body);
  out.vertex_albedo.assign(body.positions.size(), clothing.skin_albedo);
  for (size_t v = 0; v < body.positions.size(); ++v) {
    const Eigen::Vector3d p = body.positions[v].cast<double>();
    Eigen::Vector3d normal = body.normals[v].cast<double>();
    if (normal.norm() > 1e-9) normal.normalize();
    // The skin-weighted mean of each influence's covering: weights change smoothly over the
    // skin, so the offset does too.
    double offset = 0, albedo = 0, weight_sum = 0;
    for (int k = 0; k < 4; ++k) {
      const double w = body.influence_weights[v][k];
      const size_t j = body.influence_joints[v][static_cast<size_t>(k)];
      if (w <= 0 || j >= n) continue;
      Cover cover{0, clothing.skin_albedo};
      switch (regions[j]) {
        case Region::kTrunkAndLegs:
          cover = TrunkAndLegsCover(p.y(), at, clothing);
          break;
        case Region::kUpperArm:
        case Region::kForearm: {
          const BodyJoint& bone = body.joints[j];
          const double s = at.arm_start[j] + AlongBone(bone, p) * (bone.tail - bone.head).norm();
          cover = SleeveCover(s, at.cuff[j], clothing);
          break;
        }
        case Region::kHead:
          cover = HairCover(p, normal, at, clothing);
          break;
        case Region::kSkin:
          break;
      }
      offset += w * std::max(cover.offset, 0.0);
      albedo += w * cover.albedo;
      weight_sum += w;
    }
    if (weight_sum <= 0) continue;
    out.body.positions[v] = (p + (offset / weight_sum) * normal).cast<float>();
    out.vertex_albedo[v] = static_cast<float>(Clamp01(albedo / weight_sum));
  }
  return out;
}

}  // namespace vt::vision
