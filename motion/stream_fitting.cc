#include "motion/stream_fitting.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <numbers>
#include <optional>
#include <string_view>

namespace vt::motion {
namespace {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

// How a joint's twist about its bone is chosen.
enum class Twist {
  kShoulderLine,  // the person's left-right axis from the shoulders (else the hips)
  kHipLine,       // the same from the hips (else the shoulders)
  kParentX,       // keep the parent's x axis (no twist relative to it)
  kParentY,
  kParentZ,
  kElbowBend,  // the elbow's bend plane, carried through straight stretches
};

// One joint of the fitted skeleton's topology (Kinect v2 joints plus the two collar joints),
// listed parents first.
struct JointRule {
  std::string_view name;
  std::string_view parent;  // "" for the root
  // Direction of this joint's rest offset from its parent; zero: the mean observed direction
  // in the parent's frame (for a bone the parent's rotation does not aim).
  Vector3d rest_direction;
  // Children whose bone this joint's rotation aims, first present one wins.
  std::vector<std::string_view> aims_at;
  Twist twist;
  // The rest-frame axis that the twist hint maps to (perpendicular to the aimed bone's rest
  // direction).
  Vector3d twist_axis;
  bool collar = false;  // inserted joint at zero offset, no stream column
  // Aim from this joint's fitted position (rather than its observed one) at the observed child.
  // Used along the torso, where Kinect's spine joints slide along the spine from frame to frame:
  // aiming from the fitted position keeps those length changes from adding up into an offset of
  // the shoulders; the arms keep their observed directions exactly.
  bool aim_from_fitted = false;
};

const std::vector<JointRule>& Topology() {
  static const std::vector<JointRule> rules = [] {
    const Vector3d x = Vector3d::UnitX(), y = Vector3d::UnitY(), z = Vector3d::UnitZ();
    const Vector3d measured = Vector3d::Zero();
    std::vector<JointRule> r = {
        {"SpineBase",
         "",
         measured,
         {"SpineMid", "SpineShoulder", "Neck"},
         Twist::kHipLine,
         x,
         false,
         true},
        {"SpineMid",
         "SpineBase",
         y,
         {"SpineShoulder", "Neck", "Head"},
         Twist::kShoulderLine,
         x,
         false,
         true},
        // The neck bone keeps its observed direction: it can be as short as 7 mm (UI-PRMD),
        // too short to aim at from a corrected position.
        {"SpineShoulder", "SpineMid", y, {"Neck", "Head"}, Twist::kShoulderLine, x},
        {"Neck", "SpineShoulder", y, {"Head"}, Twist::kParentX, x},
        {"Head", "Neck", y, {}, Twist::kParentX, x},
    };
    for (const bool left : {true, false}) {
      const std::string_view s = left ? "Left" : "Right";
      const Vector3d out = left ? x : Vector3d(-x);
      // Names live for the program's lifetime; a deque never moves its elements.
      static std::deque<std::string> names;
      auto name = [&](std::string_view base) -> std::string_view {
        names.push_back(std::string(base) + std::string(s));
        return names.back();
      };
      const std::string_view clavicle = name("Clavicle"), shoulder = name("Shoulder"),
                             elbow = name("Elbow"), wrist = name("Wrist"), hand = name("Hand"),
                             tip = name("HandTip"), thumb = name("Thumb"), hip = name("Hip"),
                             knee = name("Knee"), ankle = name("Ankle"), foot = name("Foot");
      r.push_back(
          {clavicle, "SpineShoulder", measured, {shoulder}, Twist::kParentY, y, true, true});
      r.push_back({shoulder, clavicle, out, {elbow}, Twist::kElbowBend, z});
      r.push_back({elbow, shoulder, out, {wrist}, Twist::kParentY, y});
      r.push_back({wrist, elbow, out, {hand, tip}, Twist::kParentY, y});
      r.push_back({hand, wrist, out, {tip}, Twist::kParentY, y});
      r.push_back({tip, hand, out, {}, Twist::kParentY, y});
      r.push_back({thumb, wrist, measured, {}, Twist::kParentY, y});
      r.push_back({hip, "SpineBase", measured, {knee}, Twist::kParentZ, z});
      r.push_back({knee, hip, -y, {ankle}, Twist::kParentZ, z});
      r.push_back({ankle, knee, -y, {foot}, Twist::kParentX, x});
      r.push_back({foot, ankle, z, {}, Twist::kParentX, x});
    }
    return r;
  }();
  return rules;
}

// The rotation taking the rest frame (bone `rest_dir`, twist axis `rest_axis`) to the observed
// frame (bone `bone`, twist hint `hint`), or nullopt when the hint is parallel to the bone.
std::optional<Matrix3d> AimedFrame(const Vector3d& bone, const Vector3d& hint,
                                   const Vector3d& rest_dir, const Vector3d& rest_axis) {
  const Vector3d w = hint - hint.dot(bone) * bone;
  if (w.norm() < 1e-6) return std::nullopt;
  const Vector3d s = (rest_axis - rest_axis.dot(rest_dir) * rest_dir).normalized();
  Matrix3d observed, rest;
  observed << bone, w.normalized(), bone.cross(w.normalized());
  rest << rest_dir, s, rest_dir.cross(s);
  return observed * rest.transpose();
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto mid = values.begin() + values.size() / 2;
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

double SmoothStep(double edge0, double edge1, double x) {
  const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// One joint of the skeleton being fitted.
struct FitJoint {
  const JointRule* rule;
  int parent = -1;   // index among fitted joints
  int column = -1;   // stream column, -1 for a collar
  int aims_at = -1;  // fitted joint index of the aimed child, -1 for a leaf
};

class Fitter {
 public:
  Fitter(const SkeletonStream& filled, const SkeletonStream& original,
         const StreamFitOptions& options)
      : filled_(filled), original_(original), options_(options) {}

  Result<FittedStream> Run() {
    if (filled_.frame_count() == 0) return Error{"", 0, "the stream has no frames"};
    BuildTopology();
    const auto is_torso = [](std::string_view name) {
      return name == "SpineBase" || name == "SpineMid" || name == "SpineShoulder" || name == "Neck";
    };
    if (joints_.empty() || !is_torso(joints_[0].rule->name)) {
      return Error{"", 0, "no torso joint (SpineBase, SpineMid, SpineShoulder or Neck) is tracked"};
    }
    frames_ = filled_.frame_count();
    ComputeArmTwistHints();
    ComputeGlobalFrames();
    return Assemble();
  }

 private:
  int Column(std::string_view name) const {
    const int c = filled_.JointIndex(name);
    return c >= 0 && filled_.is_tracked(0, c) ? c : -1;  // filled: tracked everywhere or nowhere
  }
  int Find(std::string_view name) const {
    for (size_t i = 0; i < joints_.size(); ++i) {
      if (joints_[i].rule->name == name) return static_cast<int>(i);
    }
    return -1;
  }

  // Keeps the rules whose joint the stream has; a joint whose parent is missing hangs from its
  // nearest present ancestor. The root is the first present torso joint.
  void BuildTopology() {
    const auto& rules = Topology();
    for (const JointRule& rule : rules) {
      FitJoint joint{&rule};
      if (rule.collar) {
        // A collar exists when its shoulder does.
        const std::string_view shoulder = rule.aims_at.front();
        if (Column(shoulder) < 0) continue;
      } else {
        joint.column = Column(rule.name);
        if (joint.column < 0) continue;
      }
      for (std::string_view p = rule.parent; !p.empty();) {
        if (const int found = Find(p); found >= 0) {
          joint.parent = found;
          break;
        }
        const auto it = std::find_if(rules.begin(), rules.end(),
                                     [&](const JointRule& r) { return r.name == p; });
        p = it->parent;
      }
      if (joint.parent < 0 && !joints_.empty()) continue;  // disconnected from the root
      if (joint.parent < 0 && rule.collar) continue;
      joints_.push_back(joint);
    }
    for (FitJoint& joint : joints_) {
      for (std::string_view child : joint.rule->aims_at) {
        const int c = Find(child);
        if (c >= 0 && joints_[c].parent == static_cast<int>(&joint - joints_.data())) {
          joint.aims_at = c;
          break;
        }
      }
    }
  }

  Vector3d Position(int frame, int joint) const {
    const FitJoint& j = joints_[joint];
    if (j.column < 0) return Position(frame, j.parent);  // a collar sits on its parent
    return filled_.position(frame, j.column);
  }

  // The person's left-right axis (pointing to the person's left) from two joints, if present.
  std::optional<Vector3d> Line(int frame, std::string_view left, std::string_view right) const {
    const int l = Column(left), r = Column(right);
    if (l < 0 || r < 0) return std::nullopt;
    return filled_.position(frame, l) - filled_.position(frame, r);
  }

  // Twist hints for each upper arm, per frame: the direction the forearm bends toward,
  // perpendicular to the upper arm, carried by parallel transport where the elbow is straight.
  void ComputeArmTwistHints() {
    arm_hints_.assign(joints_.size(), {});
    for (size_t s = 0; s < joints_.size(); ++s) {
      const FitJoint& shoulder = joints_[s];
      if (shoulder.rule->twist != Twist::kElbowBend || shoulder.aims_at < 0) continue;
      const int elbow = shoulder.aims_at;
      const int wrist = joints_[elbow].aims_at;
      std::vector<Vector3d> upper(frames_), bend(frames_, Vector3d::Zero());
      std::vector<double> weight(frames_, 0.0);
      for (int f = 0; f < frames_; ++f) {
        upper[f] = (Position(f, elbow) - Position(f, static_cast<int>(s))).normalized();
        if (wrist < 0) continue;
        const Vector3d fore = (Position(f, wrist) - Position(f, elbow)).normalized();
        const Vector3d perpendicular = fore - fore.dot(upper[f]) * upper[f];
        const double bend_deg =
            std::atan2(perpendicular.norm(), fore.dot(upper[f])) * 180 / std::numbers::pi;
        weight[f] = SmoothStep(options_.straight_elbow_deg, options_.bent_elbow_deg, bend_deg);
        if (weight[f] > 0) bend[f] = perpendicular.normalized();
      }
      // Start where the bend is clearest; with no bend at all, assume the elbow would bend
      // forward (the torso's forward axis).
      const int start =
          static_cast<int>(std::max_element(weight.begin(), weight.end()) - weight.begin());
      std::vector<Vector3d>& hints = arm_hints_[s];
      hints.assign(frames_, Vector3d::Zero());
      hints[start] = weight[start] > 0 ? bend[start] : Forward(start);
      auto step = [&](int from, int to) {
        const Vector3d carried = Quaterniond::FromTwoVectors(upper[from], upper[to]) * hints[from];
        Vector3d h = weight[to] * bend[to] + (1 - weight[to]) * carried;
        h -= h.dot(upper[to]) * upper[to];
        hints[to] = h.norm() > 1e-9 ? h.normalized() : carried;
      };
      for (int f = start - 1; f >= 0; --f) step(f + 1, f);
      for (int f = start + 1; f < frames_; ++f) step(f - 1, f);
    }
  }

  // The person's forward axis (away from their back) in frame `frame`.
  Vector3d Forward(int frame) const {
    Vector3d lateral =
        Line(frame, "ShoulderLeft", "ShoulderRight")
            .value_or(Line(frame, "HipLeft", "HipRight").value_or(Vector3d::UnitX()));
    const int spine = joints_[0].aims_at;
    const Vector3d up =
        spine >= 0 ? Vector3d(Position(frame, spine) - Position(frame, 0)) : Vector3d::UnitY();
    const Vector3d forward = lateral.cross(up.norm() > 1e-9 ? up : Vector3d::UnitY());
    return forward.norm() > 1e-9 ? forward.normalized() : Vector3d::UnitZ();
  }

  Vector3d Hint(int frame, int joint, const std::vector<Matrix3d>& frame_globals) const {
    const FitJoint& j = joints_[joint];
    const Matrix3d parent = j.parent >= 0 ? frame_globals[j.parent] : Matrix3d::Identity();
    switch (j.rule->twist) {
      case Twist::kShoulderLine:
        return Line(frame, "ShoulderLeft", "ShoulderRight")
            .value_or(Line(frame, "HipLeft", "HipRight").value_or(parent.col(0)));
      case Twist::kHipLine:
        return Line(frame, "HipLeft", "HipRight")
            .value_or(Line(frame, "ShoulderLeft", "ShoulderRight").value_or(parent.col(0)));
      case Twist::kParentX:
        return parent.col(0);
      case Twist::kParentY:
        return parent.col(1);
      case Twist::kParentZ:
        return parent.col(2);
      case Twist::kElbowBend:
        return arm_hints_[joint][frame];
    }
    return parent.col(0);
  }

  // Rest direction of the bone from `joint`'s parent to `joint`.
  Vector3d RestDirection(int joint) const { return joints_[joint].rule->rest_direction; }

  // Where the bone aiming at `joint` should point in frame `frame`: the observed position, or
  // the torso target computed by ComputeTorsoTargets().
  Vector3d AimTarget(int frame, int joint) const {
    if (targets_[joint].empty()) return Position(frame, joint);
    return targets_[joint][frame];
  }

  // With its bones along their observed directions and fixed (median) lengths, an arm cannot
  // reach both the observed elbow and wrist when Kinect changes its bone lengths (the forearm
  // shortens when it points at the sensor). The arm is therefore placed by least squares over
  // its three joints, the wrist weighted double because the analysis and the compliance
  // metrics follow it (paper §3.3, §5): its shoulder target is the observed shoulder moved by
  // the weighted mean residual.
  Vector3d ShoulderTarget(int frame, int shoulder) const {
    constexpr double kShoulderWeight = 1, kElbowWeight = 1, kWristWeight = 2;
    const Vector3d observed = Position(frame, shoulder);
    const int elbow = joints_[shoulder].aims_at;
    const int wrist = elbow >= 0 ? joints_[elbow].aims_at : -1;
    if (wrist < 0) return observed;
    const Vector3d upper = (Position(frame, elbow) - observed).normalized();
    const Vector3d fore = (Position(frame, wrist) - Position(frame, elbow)).normalized();
    const Vector3d elbow_fit = observed + lengths_[elbow] * upper;
    const Vector3d wrist_fit = elbow_fit + lengths_[wrist] * fore;
    return observed + (kElbowWeight * (Position(frame, elbow) - elbow_fit) +
                       kWristWeight * (Position(frame, wrist) - wrist_fit)) /
                          (kShoulderWeight + kElbowWeight + kWristWeight);
  }

  // Targets for the standard torso (SpineBase -> SpineMid -> SpineShoulder -> two collars): the
  // shoulder targets above; the upper spine where both collar bones, at their fixed lengths,
  // reach them (nearest the observed SpineShoulder on the circle where the two spheres meet);
  // the mid spine where the two spine bones reach that (two-bone IK, bending toward the observed
  // SpineMid). Kinect's spine joints slide along the spine from frame to frame; this keeps
  // those length changes out of the shoulders.
  void ComputeTorsoTargets() {
    targets_.assign(joints_.size(), {});
    const int mid = Find("SpineMid"), upper = Find("SpineShoulder");
    const int left = Find("ShoulderLeft"), right = Find("ShoulderRight");
    for (int shoulder : {left, right}) {
      if (shoulder < 0) continue;
      targets_[shoulder].resize(frames_);
      for (int f = 0; f < frames_; ++f) targets_[shoulder][f] = ShoulderTarget(f, shoulder);
    }
    const bool standard = mid == 1 && upper >= 0 && joints_[upper].parent == mid && left >= 0 &&
                          right >= 0 && joints_[joints_[left].parent].parent == upper &&
                          joints_[joints_[right].parent].parent == upper;
    if (!standard) return;
    targets_[upper].resize(frames_);
    targets_[mid].resize(frames_);
    // Where Kinect loses a shoulder (occluded behind the body) its position jumps by
    // decimetres; the torso must not follow that far, so each correction is limited.
    constexpr double kMaxTorsoCorrectionM = 0.10;
    auto limited = [](const Vector3d& observed, const Vector3d& target) {
      const Vector3d shift = target - observed;
      const double norm = shift.norm();
      return norm <= kMaxTorsoCorrectionM
                 ? target
                 : Vector3d(observed + shift * (kMaxTorsoCorrectionM / norm));
    };
    for (int f = 0; f < frames_; ++f) {
      targets_[upper][f] = limited(
          Position(f, upper), SphereMeeting(targets_[left][f], lengths_[left], targets_[right][f],
                                            lengths_[right], Position(f, upper)));
      targets_[mid][f] =
          limited(Position(f, mid), TwoBoneMiddle(Position(f, 0), targets_[upper][f], lengths_[mid],
                                                  lengths_[upper], Position(f, mid)));
    }
  }

  // The point at distance ra from a and rb from b nearest `hint`; where the spheres do not
  // meet, the point between them that splits the gap evenly.
  static Vector3d SphereMeeting(const Vector3d& a, double ra, const Vector3d& b, double rb,
                                const Vector3d& hint) {
    const double d = (b - a).norm();
    if (d < 1e-9 || d < std::abs(ra - rb)) return hint;
    const Vector3d e = (b - a) / d;
    if (d >= ra + rb) return a + e * (ra + (d - ra - rb) / 2);
    const double x = (d * d + ra * ra - rb * rb) / (2 * d);
    const double h = std::sqrt(std::max(ra * ra - x * x, 0.0));
    const Vector3d centre = a + x * e;
    Vector3d toward = hint - centre;
    toward -= toward.dot(e) * e;
    if (toward.norm() < 1e-9) return hint;
    return centre + h * toward.normalized();
  }

  // The middle joint of the chain root -> middle -> end with bone lengths l1 and l2 that puts
  // the end at `end` (or as near as the lengths allow), bent toward `hint`.
  static Vector3d TwoBoneMiddle(const Vector3d& root, const Vector3d& end, double l1, double l2,
                                const Vector3d& hint) {
    const double reach = (end - root).norm();
    if (reach < 1e-9) return hint;
    const Vector3d axis = (end - root) / reach;
    const double d = std::clamp(reach, std::abs(l1 - l2) + 1e-9, l1 + l2 - 1e-9);
    const double x = (l1 * l1 - l2 * l2 + d * d) / (2 * d);
    const double h = std::sqrt(std::max(l1 * l1 - x * x, 0.0));
    Vector3d side = hint - root;
    side -= side.dot(axis) * axis;
    if (side.norm() < 1e-9) return root + l1 * axis;
    return root + x * axis + h * side.normalized();
  }

  void ComputeGlobalFrames() {
    const int n = static_cast<int>(joints_.size());
    lengths_.assign(n, 0.0);
    for (int j = 1; j < n; ++j) {
      if (!joints_[j].rule->collar) lengths_[j] = BoneLength(j);
    }
    ComputeTorsoTargets();
    globals_.assign(static_cast<size_t>(frames_) * n, Matrix3d::Identity());
    for (int f = 0; f < frames_; ++f) {
      std::vector<Matrix3d> g(n, Matrix3d::Identity());
      // Fitted positions along the torso, where joints aim from them (see JointRule).
      std::vector<Vector3d> fitted(n, Vector3d::Zero());
      for (int j = 0; j < n; ++j) {
        const FitJoint& joint = joints_[j];
        const Matrix3d parent = joint.parent >= 0 ? g[joint.parent] : Matrix3d::Identity();
        if (joint.parent < 0) {
          fitted[j] = Position(f, j);
        } else if (joints_[joint.parent].rule->aim_from_fitted && !RestDirection(j).isZero()) {
          fitted[j] = fitted[joint.parent] + parent * RestDirection(j) * lengths_[j];
        } else {
          fitted[j] = joint.rule->collar ? fitted[joint.parent] : Position(f, j);
        }
        g[j] = parent;  // a leaf keeps its parent's orientation
        if (joint.aims_at < 0) continue;
        const Vector3d origin = joint.rule->aim_from_fitted ? fitted[j] : Position(f, j);
        const Vector3d offset = AimTarget(f, joint.aims_at) - origin;
        const Vector3d rest = RestDirection(joint.aims_at);
        const Matrix3d previous = f > 0 ? globals_[Index(f - 1, j)] : parent;
        if (offset.norm() < 1e-9) {
          g[j] = previous;
          continue;
        }
        const Vector3d bone = offset.normalized();
        if (auto aimed = AimedFrame(bone, Hint(f, j, g), rest, joint.rule->twist_axis)) {
          g[j] = *aimed;
        } else {
          // Hint along the bone: turn the previous orientation minimally onto the bone.
          g[j] = Quaterniond::FromTwoVectors(previous * rest, bone).toRotationMatrix() * previous;
        }
      }
      std::copy(g.begin(), g.end(), globals_.begin() + Index(f, 0));
    }
  }

  size_t Index(int frame, int joint) const {
    return static_cast<size_t>(frame) * joints_.size() + joint;
  }

  // Median bone length from the parent, over frames where both ends were really tracked.
  double BoneLength(int joint) const {
    const FitJoint& j = joints_[joint];
    const int a = j.column, b = EffectiveColumn(j.parent);
    std::vector<double> lengths;
    for (int f = 0; f < frames_; ++f) {
      if (original_.is_tracked(f, a) && original_.is_tracked(f, b)) {
        lengths.push_back((Position(f, joint) - Position(f, j.parent)).norm());
      }
    }
    if (lengths.empty()) {
      for (int f = 0; f < frames_; ++f) {
        lengths.push_back((Position(f, joint) - Position(f, j.parent)).norm());
      }
    }
    return Median(std::move(lengths));
  }
  int EffectiveColumn(int joint) const {
    while (joints_[joint].column < 0) joint = joints_[joint].parent;
    return joints_[joint].column;
  }

  Result<FittedStream> Assemble() {
    const int n = static_cast<int>(joints_.size());
    std::vector<Vector3d> offsets(n, Vector3d::Zero());
    offsets[0] = Position(0, 0);
    for (int j = 1; j < n; ++j) {
      const FitJoint& joint = joints_[j];
      if (joint.rule->collar) continue;
      Vector3d direction = RestDirection(j);
      if (direction.isZero()) {
        // Mean observed direction in the parent's frame.
        Vector3d sum = Vector3d::Zero();
        for (int f = 0; f < frames_; ++f) {
          sum += globals_[Index(f, joint.parent)].transpose() *
                 (Position(f, j) - Position(f, joint.parent)).normalized();
        }
        direction = sum.norm() > 1e-9 ? sum.normalized() : Vector3d::UnitY();
      }
      offsets[j] = direction * lengths_[j];
    }
    // Build the raw tree: joints_ is parents-first, so children can be appended in order.
    RawSkeleton raw;
    std::vector<RawJoint*> nodes(n, nullptr);
    // Reserve children capacity first so pointers stay valid while the tree grows.
    std::vector<std::vector<int>> children(n);
    for (int j = 1; j < n; ++j) children[joints_[j].parent].push_back(j);
    raw.roots.resize(1);
    nodes[0] = &raw.roots[0];
    for (int j = 0; j < n; ++j) {
      nodes[j]->name = std::string(joints_[j].rule->name);
      nodes[j]->offset = offsets[j];
      nodes[j]->children.resize(children[j].size());
      for (size_t c = 0; c < children[j].size(); ++c)
        nodes[children[j][c]] = &nodes[j]->children[c];
    }
    auto skeleton = BuildSkeleton(raw);
    if (!skeleton.ok()) return skeleton.error();

    // The built skeleton is depth-first; map fitted joints onto its indices.
    std::vector<int> index(n);
    for (int j = 0; j < n; ++j) index[j] = skeleton->Find(joints_[j].rule->name);

    FittedStream out;
    out.clip = Clip(*skeleton, filled_.NominalFps(), frames_);
    out.frame_times = filled_.times;
    out.stream_joint.assign(n, -1);
    for (int j = 0; j < n; ++j) out.stream_joint[index[j]] = joints_[j].column;
    for (int f = 0; f < frames_; ++f) {
      out.clip.translation(f, index[0]) = Position(f, 0);
      for (int j = 0; j < n; ++j) {
        const Matrix3d parent =
            joints_[j].parent >= 0 ? globals_[Index(f, joints_[j].parent)] : Matrix3d::Identity();
        Quaterniond local(parent.transpose() * globals_[Index(f, j)]);
        local.normalize();
        // Same hemisphere as the previous frame, so interpolation takes the short way.
        if (f > 0 && local.dot(out.clip.rotation(f - 1, index[j])) < 0) local.coeffs() *= -1;
        out.clip.rotation(f, index[j]) = local;
      }
    }
    out.skeleton = std::move(skeleton).value();
    out.filled = filled_;
    return out;
  }

  const SkeletonStream& filled_;
  const SkeletonStream& original_;
  StreamFitOptions options_;
  std::vector<FitJoint> joints_;
  int frames_ = 0;
  std::vector<std::vector<Vector3d>> arm_hints_;
  std::vector<Matrix3d> globals_;  // frame-major model orientation of each fitted joint
  std::vector<double> lengths_;    // fitted bone length from the parent, metres
  std::vector<std::vector<Vector3d>> targets_;  // aim target overrides, per joint, per frame
};

}  // namespace

SkeletonStream FillUntrackedJoints(const SkeletonStream& stream) {
  SkeletonStream out = stream;
  const int frames = stream.frame_count();
  for (int j = 0; j < stream.joint_count(); ++j) {
    int previous = -1;  // last tracked frame before f
    for (int f = 0; f < frames; ++f) {
      if (stream.is_tracked(f, j)) {
        previous = f;
        continue;
      }
      int next = f + 1;
      while (next < frames && !stream.is_tracked(next, j)) ++next;
      if (previous < 0 && next >= frames) break;  // never tracked
      for (int g = f; g < next && g < frames; ++g) {
        Vector3d value;
        if (previous < 0) {
          value = stream.position(next, j);
        } else if (next >= frames) {
          value = stream.position(previous, j);
        } else {
          const double alpha = (stream.times[g] - stream.times[previous]) /
                               (stream.times[next] - stream.times[previous]);
          value = (1 - alpha) * stream.position(previous, j) + alpha * stream.position(next, j);
        }
        const size_t k = static_cast<size_t>(g) * stream.joint_count() + j;
        out.positions[k] = value;
        out.tracked[k] = 1;
      }
      f = next - 1;
    }
  }
  return out;
}

Result<FittedStream> FitSkeletonToStream(const SkeletonStream& stream,
                                         const StreamFitOptions& options) {
  const SkeletonStream filled = FillUntrackedJoints(stream);
  return Fitter(filled, stream, options).Run();
}

}  // namespace vt::motion
