#include "vision/training_augmentation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "motion/kinect_joints.h"
#include "vision/mesh_primitives.h"
#include "vision/seeded_draw.h"

namespace vt::vision {
namespace {

namespace kinect = motion::kinect;
using Eigen::AngleAxisd;
using Eigen::Vector3d;

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// The elbow's bend from straight, at most (radians; 140 degrees).
constexpr double kMaxElbowBendRad = 2.44;
// Per side: the joints the shoulder turns (the elbow and all below it), the forearm's (below the
// elbow).
constexpr int kArmBelowShoulder[2][5] = {
    {kinect::kElbowLeft, kinect::kWristLeft, kinect::kHandLeft, 21, 22},
    {kinect::kElbowRight, kinect::kWristRight, kinect::kHandRight, 23, 24}};
static_assert(motion::kKinectJointNames[21] == "HandTipLeft" &&
              motion::kKinectJointNames[24] == "ThumbRight");

// A slow smooth curve in [-1, 1]: two sines of unrelated frequencies (0.05-0.2 Hz and 0.2-0.5
// Hz), so the offset drifts through a movement rather than repeating with it.
struct SmoothCurve {
  double f1 = 0.1, f2 = 0.3, p1 = 0.0, p2 = 0.0;
  static SmoothCurve Draw(std::mt19937* rng) {
    SmoothCurve c;
    c.f1 = UniformDraw(rng, 0.05, 0.2);
    c.f2 = UniformDraw(rng, 0.2, 0.5);
    c.p1 = UniformDraw(rng, 0.0, kTwoPi);
    c.p2 = UniformDraw(rng, 0.0, kTwoPi);
    return c;
  }
  double At(double t) const {
    return 0.6 * std::sin(kTwoPi * f1 * t + p1) + 0.4 * std::sin(kTwoPi * f2 * t + p2);
  }
};

struct ArmJitter {
  double abduction = 0.0, flexion = 0.0, elbow = 0.0;  // amplitudes, radians
  SmoothCurve abduction_curve, flexion_curve, elbow_curve;
};

void Rotate(const Eigen::Matrix3d& rotation, const Vector3d& about, std::optional<Vector3d>* p) {
  if (*p) **p = about + rotation * (**p - about);
}

// Turns the joints of the arm of `side` below the shoulder (from_elbow false: the elbow and all
// below it) or below the elbow (true) by `rotation` about `about`.
void TurnArm(const Eigen::Matrix3d& rotation, const Vector3d& about, int side, bool from_elbow,
             KinectFrame* frame) {
  for (int k = from_elbow ? 1 : 0; k < 5; ++k)
    Rotate(rotation, about, &(*frame)[static_cast<size_t>(kArmBelowShoulder[side][k])]);
}

void JitterArm(const ArmJitter& jitter, int side, double t, KinectFrame* frame) {
  const auto& shoulder_joint = (*frame)[static_cast<size_t>(kinect::kShoulder[side])];
  const auto& neck = (*frame)[static_cast<size_t>(kinect::kSpineShoulder)];
  const auto& elbow_joint = (*frame)[static_cast<size_t>(kinect::kElbow[side])];
  if (!shoulder_joint || !neck || !elbow_joint) return;
  const Vector3d shoulder = *shoulder_joint;
  // Outward from the trunk and forward, both level.
  Vector3d outward = shoulder - *neck;
  outward.y() = 0.0;
  if (outward.norm() < 1e-6) return;
  outward.normalize();
  Vector3d forward = Vector3d::UnitZ() - Vector3d::UnitZ().dot(outward) * outward;
  forward.normalize();
  const Vector3d down = -Vector3d::UnitY();
  // A positive turn about down x outward moves a hanging arm outward; about down x forward,
  // forward. Abduction only outward, extension (backward) half as far as flexion.
  const double abduction = jitter.abduction * (0.5 + 0.5 * jitter.abduction_curve.At(t));
  double flexion = jitter.flexion * jitter.flexion_curve.At(t);
  if (flexion < 0.0) flexion *= 0.5;
  const Eigen::Matrix3d turn = (AngleAxisd(abduction, down.cross(outward).normalized()) *
                                AngleAxisd(flexion, down.cross(forward).normalized()))
                                   .toRotationMatrix();
  TurnArm(turn, shoulder, side, /*from_elbow=*/false, frame);

  const auto& wrist_joint = (*frame)[static_cast<size_t>(kinect::kWrist[side])];
  if (!wrist_joint) return;
  const Vector3d elbow = *elbow_joint;
  const Vector3d upper = (elbow - shoulder).normalized();
  const Vector3d fore = (*wrist_joint - elbow).normalized();
  const double bend = std::acos(std::clamp(upper.dot(fore), -1.0, 1.0));
  Vector3d axis = upper.cross(fore);
  // A straight arm bends forward.
  if (axis.norm() < 0.05) axis = upper.cross(forward);
  if (axis.norm() < 1e-6) return;
  const double wanted =
      std::clamp(bend + jitter.elbow * jitter.elbow_curve.At(t), 0.0, kMaxElbowBendRad);
  const Eigen::Matrix3d bend_turn = AngleAxisd(wanted - bend, axis.normalized()).toRotationMatrix();
  TurnArm(bend_turn, elbow, side, /*from_elbow=*/true, frame);
}

// The path a side's wrist travels about its shoulder over the recording (metres).
double WristTravel(int side, const WorldRecording& world) {
  double travel = 0.0;
  std::optional<Vector3d> last;
  for (const KinectFrame& frame : world.frames) {
    const auto& shoulder = frame[static_cast<size_t>(kinect::kShoulder[side])];
    const auto& wrist = frame[static_cast<size_t>(kinect::kWrist[side])];
    if (!shoulder || !wrist) continue;
    const Vector3d offset = *wrist - *shoulder;
    if (last) travel += (offset - *last).norm();
    last = offset;
  }
  return travel;
}

// Turns the arm of `side` below `about` (the shoulder, or with from_elbow the elbow; TurnArm) so
// that the segment from `about` to `to` points along `wanted`.
void PointSegment(int side, bool from_elbow, const Vector3d& about, const Vector3d& to,
                  const Vector3d& wanted, KinectFrame* frame) {
  const Vector3d now = to - about;
  if (now.norm() < 1e-6 || wanted.norm() < 1e-6) return;
  TurnArm(Eigen::Quaterniond::FromTwoVectors(now, wanted).normalized().toRotationMatrix(), about,
          side, from_elbow, frame);
}

}  // namespace

bool RestIdleArm(std::mt19937* rng, WorldRecording* world) {
  const double travel[2] = {WristTravel(0, *world), WristTravel(1, *world)};
  const int idle = travel[0] <= travel[1] ? 0 : 1;
  // Drawn always, so a world's other augmentation draws do not depend on the recording.
  const bool rest = UniformDraw(rng, 0.0, 1.0) < 0.5;
  const double flexion = UniformDraw(rng, 10.0, 35.0) * std::numbers::pi / 180.0;
  const double adduction = UniformDraw(rng, 0.0, 15.0) * std::numbers::pi / 180.0;
  const double ahead_m = UniformDraw(rng, 0.15, 0.25);
  const double past_midline_m = UniformDraw(rng, 0.0, 0.15);
  const SmoothCurve sway = SmoothCurve::Draw(rng);
  constexpr double kSwayRad = 4.0 * std::numbers::pi / 180.0;
  // A recording that moves an arm at all (its wrist travels half a metre), and mostly one.
  constexpr double kMovingTravelM = 0.5;
  if (!rest || !(travel[1 - idle] >= kMovingTravelM && travel[1 - idle] >= 2.0 * travel[idle])) {
    return false;
  }
  for (size_t f = 0; f < world->frames.size(); ++f) {
    KinectFrame& frame = world->frames[f];
    const auto& shoulder = frame[static_cast<size_t>(kinect::kShoulder[idle])];
    const auto& other = frame[static_cast<size_t>(kinect::kShoulder[1 - idle])];
    const auto& spine_mid = frame[static_cast<size_t>(kinect::kSpineMid)];
    const auto& elbow = frame[static_cast<size_t>(kinect::kElbow[idle])];
    if (!shoulder || !other || !spine_mid || !elbow) continue;
    // Level directions: inward (toward the other shoulder) and forward.
    Vector3d inward = *other - *shoulder;
    inward.y() = 0.0;
    if (inward.norm() < 1e-6) continue;
    inward.normalize();
    const Vector3d forward =
        (Vector3d::UnitZ() - Vector3d::UnitZ().dot(inward) * inward).normalized();
    const Vector3d down = -Vector3d::UnitY();
    const double swayed = flexion + kSwayRad * sway.At(world->times[f]);
    const Vector3d upper = std::cos(swayed) * std::cos(adduction) * down +
                           std::sin(swayed) * forward +
                           std::cos(swayed) * std::sin(adduction) * inward;
    const Vector3d s = *shoulder;
    PointSegment(idle, false, s, *elbow, upper, &frame);
    const auto& moved_elbow = frame[static_cast<size_t>(kinect::kElbow[idle])];
    const auto& wrist = frame[static_cast<size_t>(kinect::kWrist[idle])];
    if (!moved_elbow || !wrist) continue;
    const Vector3d hand_at = *spine_mid + ahead_m * forward + past_midline_m * inward;
    const Vector3d e = *moved_elbow;
    PointSegment(idle, true, e, *wrist, hand_at - e, &frame);
  }
  return true;
}

void JitterArms(double max_rad, std::mt19937* rng, WorldRecording* world) {
  if (!(max_rad > 0.0)) return;
  ArmJitter arms[2];
  for (ArmJitter& arm : arms) {
    arm.abduction = max_rad * UniformDraw(rng, 0.3, 1.0);
    arm.flexion = max_rad * UniformDraw(rng, 0.3, 1.0);
    arm.elbow = 0.6 * max_rad * UniformDraw(rng, 0.3, 1.0);
    arm.abduction_curve = SmoothCurve::Draw(rng);
    arm.flexion_curve = SmoothCurve::Draw(rng);
    arm.elbow_curve = SmoothCurve::Draw(rng);
  }
  for (size_t f = 0; f < world->frames.size(); ++f) {
    for (int side = 0; side < 2; ++side)
      JitterArm(arms[side], side, world->times[f], &world->frames[f]);
  }
}

std::vector<OccluderPass> RandomOccluderPasses(double duration_s, std::mt19937* rng) {
  // What a board can hide: the arm's joints, the hands, the trunk.
  constexpr int kTargets[] = {kinect::kShoulderLeft, kinect::kShoulderRight, kinect::kElbowLeft,
                              kinect::kElbowRight,   kinect::kWristLeft,     kinect::kWristRight,
                              kinect::kHandLeft,     kinect::kHandRight,     kinect::kSpineMid,
                              kinect::kSpineShoulder};
  std::vector<OccluderPass> passes;
  if (!(duration_s > 0.0)) return passes;
  // One pass per 4 s on average, each 0.4-1.5 s: about a quarter of the frames.
  const int count = std::max(1, static_cast<int>(std::lround(duration_s / 4.0)));
  for (int i = 0; i < count; ++i) {
    OccluderPass pass;
    const double length = UniformDraw(rng, 0.4, 1.5);
    pass.start_s = UniformDraw(rng, 0.0, std::max(0.0, duration_s - length));
    pass.end_s = pass.start_s + length;
    pass.joint = kTargets[PickIndex(rng, std::size(kTargets))];
    pass.width_m = UniformDraw(rng, 0.15, 0.6);
    pass.height_m = UniformDraw(rng, 0.15, 0.7);
    pass.gap_m = UniformDraw(rng, 0.12, 0.6);
    pass.offset_u = UniformDraw(rng, -0.4, 0.4);
    pass.offset_v = UniformDraw(rng, -0.4, 0.4);
    pass.roll_rad = UniformDraw(rng, -0.5, 0.5);
    pass.albedo = static_cast<float>(UniformDraw(rng, 0.15, 0.85));
    passes.push_back(pass);
  }
  return passes;
}

std::optional<TriangleMesh> OccluderMesh(const OccluderPass& pass, const KinectFrame& truth) {
  constexpr double kNearestM = 0.4;
  constexpr double kThicknessM = 0.02;
  const auto& joint = truth[static_cast<size_t>(pass.joint)];
  if (!joint || !(joint->norm() > pass.gap_m + kNearestM)) return std::nullopt;
  // Facing the sensor (at the origin, y up), turned by its roll about the ray.
  const Vector3d z = joint->normalized();
  const Vector3d x0 = Vector3d::UnitY().cross(z).normalized();
  const Vector3d y0 = z.cross(x0);
  const Vector3d x = std::cos(pass.roll_rad) * x0 + std::sin(pass.roll_rad) * y0;
  const Vector3d y = z.cross(x);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = x;
  pose.linear().col(1) = y;
  pose.linear().col(2) = z;
  pose.translation() = *joint - pass.gap_m * z + pass.offset_u * pass.width_m * x +
                       pass.offset_v * pass.height_m * y;
  if (pose.translation().norm() < kNearestM) return std::nullopt;
  return MakeOrientedBox(pose, Vector3d(pass.width_m, pass.height_m, kThicknessM),
                         SurfaceLabel::kFurniture, pass.albedo);
}

}  // namespace vt::vision
