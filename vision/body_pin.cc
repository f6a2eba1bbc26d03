// Pinning a posed body onto observed joints (body_pin.h).
#include "vision/body_pin.h"

#include <algorithm>
#include <array>
#include <string>

#include "motion/kinect_joints.h"
#include "vision/body_pose.h"

namespace vt::vision {
namespace {

using Eigen::Affine3f;
using Eigen::Matrix3f;
using Eigen::Vector3f;

namespace kinect = motion::kinect;

// A bone and the Kinect point it carries (PROVENANCE.md, "Kinect v2 mapping"), in the order the
// pins are applied: parents before children, so a child is pinned where its parent put it. The
// clavicles are not pinned: a tracker's or a fitted skeleton's shoulder points sit level with
// the neck's base, and pulling the body's shoulders up to them shrugs it; the upper arm is aimed
// from where the clavicle put its head, so the elbow and the wrist are still met.
struct Pin {
  const char* bone;
  int point;
};
constexpr std::array<Pin, 8> kPins = {{
    {"upperarm_l", kinect::kElbowLeft},
    {"lowerarm_l", kinect::kWristLeft},
    {"upperarm_r", kinect::kElbowRight},
    {"lowerarm_r", kinect::kWristRight},
    {"thigh_l", kinect::kKneeLeft},
    {"calf_l", kinect::kAnkleLeft},
    {"thigh_r", kinect::kKneeRight},
    {"calf_r", kinect::kAnkleRight},
}};

Vector3f Bind(const HumanBody& body, int point) {
  return KinectBindPoint(body, point).cast<float>();
}

bool HasBind(const HumanBody& body, int point) {
  return body.kinect_bind_positions.count(std::string(motion::kKinectJointNames[point])) != 0;
}

// Applies `correction` to bone `bone` and, rigidly (its rotation `turn` about each child's posed
// head, carried to where the correction puts that head), to everything below it.
void Correct(const HumanBody& body, int bone, const Affine3f& correction, const Matrix3f& turn,
             std::vector<Affine3f>* skinning) {
  const size_t n = body.joints.size();
  std::vector<Affine3f> applied(n);
  std::vector<uint8_t> below(n, 0);
  for (size_t j = static_cast<size_t>(bone); j < n; ++j) {
    const int parent = body.joints[j].parent;
    if (static_cast<int>(j) == bone) {
      applied[j] = correction;
    } else if (parent == bone) {
      const Vector3f head = (*skinning)[j] * body.joints[j].head.cast<float>();
      applied[j] = Eigen::Translation3f(correction * head) * turn * Eigen::Translation3f(-head);
    } else if (parent >= 0 && below[static_cast<size_t>(parent)]) {
      applied[j] = applied[static_cast<size_t>(parent)];
    } else {
      continue;
    }
    below[j] = 1;
  }
  for (size_t j = 0; j < n; ++j) {
    if (below[j]) (*skinning)[j] = applied[j] * (*skinning)[j];
  }
}

// Scales the whole posed body about its SpineBase so that its trunk is the frame's.
void ScaleToTrunk(const HumanBody& body, const KinectFrame& frame, const PinLimits& limits,
                  std::vector<Affine3f>* skinning) {
  const auto& base = frame[kinect::kSpineBase];
  const auto& top = frame[kinect::kSpineShoulder];
  if (!base || !top) return;
  const KinectFrame posed = PosedKinectJoints(body, *skinning);
  const auto& posed_base = posed[kinect::kSpineBase];
  const auto& posed_top = posed[kinect::kSpineShoulder];
  if (!posed_base || !posed_top) return;
  const double posed_length = (*posed_top - *posed_base).norm();
  if (posed_length < 1e-3) return;
  const double scale =
      std::clamp((*top - *base).norm() / posed_length, limits.min_scale, limits.max_scale);
  const Vector3f pivot = posed_base->cast<float>();
  const Affine3f about = Eigen::Translation3f(pivot) * Eigen::Scaling(static_cast<float>(scale)) *
                         Eigen::Translation3f(-pivot);
  for (Affine3f& m : *skinning) m = about * m;
}

}  // namespace

void PinToJoints(const HumanBody& body, const KinectFrame& frame, std::vector<Affine3f>* skinning,
                 const PinLimits& limits) {
  if (skinning->size() != body.joints.size()) return;
  ScaleToTrunk(body, frame, limits, skinning);
  for (const Pin& pin : kPins) {
    const int bone = body.JointIndex(pin.bone);
    const auto& target = frame[static_cast<size_t>(pin.point)];
    if (bone < 0 || !target || !HasBind(body, pin.point)) continue;
    const Affine3f& m = (*skinning)[static_cast<size_t>(bone)];
    const Vector3f pivot = m * body.joints[static_cast<size_t>(bone)].head.cast<float>();
    const Vector3f reach = m * Bind(body, pin.point) - pivot;
    const Vector3f wanted = target->cast<float>() - pivot;
    if (reach.norm() < 1e-3f || wanted.norm() < 1e-3f) continue;
    const Matrix3f turn = Eigen::Quaternionf::FromTwoVectors(reach, wanted).toRotationMatrix();
    const float stretch =
        std::clamp(wanted.norm() / reach.norm(), static_cast<float>(limits.min_stretch),
                   static_cast<float>(limits.max_stretch));
    const Vector3f axis = wanted.normalized();
    // Stretch along the bone only, so the limb keeps its girth.
    const Matrix3f along = Matrix3f::Identity() + (stretch - 1.0f) * axis * axis.transpose();
    const Affine3f correction =
        Eigen::Translation3f(pivot) * Affine3f(along * turn) * Eigen::Translation3f(-pivot);
    Correct(body, bone, correction, turn, skinning);
  }
}

}  // namespace vt::vision
