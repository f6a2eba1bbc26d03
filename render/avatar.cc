// The on-screen avatars (avatar.h).
#include "render/avatar.h"

#include <array>
#include <string_view>
#include <utility>
#include <vector>

#include "motion/joint_roles.h"
#include "vision/body_name.h"
#include "vision/body_pin.h"
#include "vision/body_variation.h"

namespace vt::render {

Rgba SkinToneColour(SkinTone tone) {
  switch (tone) {
    case SkinTone::kLight:
      return {0.95f, 0.80f, 0.70f, 1.0f};
    case SkinTone::kMediumLight:
      return {0.87f, 0.67f, 0.53f, 1.0f};
    case SkinTone::kMedium:
      return {0.74f, 0.54f, 0.40f, 1.0f};
    case SkinTone::kMediumDark:
      return {0.55f, 0.38f, 0.27f, 1.0f};
    case SkinTone::kDark:
      return {0.36f, 0.24f, 0.17f, 1.0f};
  }
  return {0.87f, 0.67f, 0.53f, 1.0f};
}

AvatarLook TherapistLook(SkinTone skin) {
  AvatarLook look;
  look.skin = SkinToneColour(skin);
  look.top = kTherapistBlue;
  look.trousers = {0.13f, 0.17f, 0.27f, 1.0f};  // navy, nearly black
  look.shoes = {0.20f, 0.20f, 0.22f, 1.0f};     // dark
  look.hair = {0.23f, 0.16f, 0.11f, 1.0f};      // dark brown
  return look;
}

AvatarLook PatientLook(SkinTone skin) {
  AvatarLook look;
  look.skin = SkinToneColour(skin);
  look.top = {0.90f, 0.35f, 0.18f, 1.0f};  // red-orange: the patient's red, warmer
  look.trousers = {0.42f, 0.45f, 0.50f, 1.0f};
  look.shoes = {0.25f, 0.25f, 0.27f, 1.0f};
  look.hair = {0.55f, 0.53f, 0.50f, 1.0f};  // grey
  return look;
}

namespace {

// The vertices at the body's ends: each hand's farthest from its wrist, the crown, and each
// foot's farthest from its ankle forward and back.
std::vector<size_t> Extremities(const vision::HumanBody& body) {
  const std::vector<uint8_t> dominant = vision::DominantJoints(body);
  struct Best {
    double score = -1e30;
    size_t vertex = 0;
  };
  std::array<Best, 7> best;
  const int hand[2] = {body.JointIndex("hand_l"), body.JointIndex("hand_r")};
  const int foot[2] = {body.JointIndex("foot_l"), body.JointIndex("foot_r")};
  for (size_t v = 0; v < body.positions.size(); ++v) {
    if (dominant[v] >= body.joints.size()) continue;
    const Eigen::Vector3d p = body.positions[v].cast<double>();
    const std::string& name = body.joints[dominant[v]].name;
    auto offer = [&](size_t slot, double score) {
      if (score > best[slot].score) best[slot] = {score, v};
    };
    offer(0, p.y());  // the crown
    for (int s = 0; s < 2; ++s) {
      const char* side = s == 0 ? "_l" : "_r";
      const bool hand_part =
          name.size() > 2 && name.substr(name.size() - 2) == side &&
          (name.starts_with("hand") || name.starts_with("index") || name.starts_with("middle") ||
           name.starts_with("ring") || name.starts_with("pinky") || name.starts_with("thumb"));
      if (hand_part && hand[s] >= 0) {
        offer(1 + s, (p - body.joints[static_cast<size_t>(hand[s])].head).norm());
      }
      const bool foot_part =
          name == std::string("foot") + side || name == std::string("ball") + side;
      if (foot_part && foot[s] >= 0) {
        offer(3 + 2 * s, p.z());   // toes
        offer(4 + 2 * s, -p.z());  // heel
      }
    }
  }
  std::vector<size_t> out;
  for (const Best& b : best) {
    if (b.score > -1e30) out.push_back(b.vertex);
  }
  return out;
}

}  // namespace

std::string AvatarBodyFile(const std::string& dir, std::string_view name) {
  return dir + "/" + std::string(name) + "_lowpoly.glb";
}

Avatar::Avatar(std::unique_ptr<vision::HumanBody> body, std::shared_ptr<const AvatarMesh> mesh,
               const AvatarLook& look)
    : body_(std::move(body)),
      mesh_(std::move(mesh)),
      poser_(std::make_unique<vision::BodyPoser>(*body_)),
      look_(look),
      extremities_(Extremities(*body_)) {}

Avatar::Avatar(Avatar&&) noexcept = default;
Avatar& Avatar::operator=(Avatar&&) noexcept = default;
Avatar::~Avatar() = default;

Result<Avatar> Avatar::Load(const std::string& path, const AvatarLook& look) {
  auto body = vision::LoadHumanBody(path);
  if (!body) return body.error();
  auto mesh = BuildAvatarMesh(*body);
  if (!mesh) return Error{path, 0, mesh.error().reason};
  return Avatar(std::make_unique<vision::HumanBody>(std::move(*body)),
                std::make_shared<const AvatarMesh>(std::move(*mesh)), look);
}

Result<Avatar> Avatar::LoadNamed(const std::string& dir, std::string_view name,
                                 const AvatarLook& look) {
  auto parsed = vision::ParseBodyName(name);
  if (!parsed) return parsed.error();
  if (parsed->is_blend()) {
    return Error{"", 0, "body \"" + std::string(name) + "\": an avatar is one body, not a blend"};
  }
  return Load(AvatarBodyFile(dir, parsed->a), look);
}

BodyDrawable Avatar::Pose(const vision::KinectFrame& frame) {
  const vision::BodyPose pose = poser_->Pose(frame);
  std::vector<Eigen::Affine3f> skinning =
      vision::SkinningTransforms(*body_, pose.local_rotations, pose.root_translation);
  vision::PinToJoints(*body_, frame, &skinning);
  BodyDrawable drawable;
  drawable.mesh = mesh_;
  drawable.bones.reserve(skinning.size());
  for (const Eigen::Affine3f& m : skinning) drawable.bones.emplace_back(m.matrix().topRows<3>());
  drawable.palette[static_cast<size_t>(AvatarRegion::kSkin)] = look_.skin;
  drawable.palette[static_cast<size_t>(AvatarRegion::kTop)] = look_.top;
  drawable.palette[static_cast<size_t>(AvatarRegion::kTrousers)] = look_.trousers;
  drawable.palette[static_cast<size_t>(AvatarRegion::kShoes)] = look_.shoes;
  drawable.palette[static_cast<size_t>(AvatarRegion::kHair)] = look_.hair;
  for (const size_t v : extremities_) {
    drawable.extremities.push_back(vision::SkinVertex(*body_, skinning, v).cast<double>());
  }
  return drawable;
}

BodyDrawable Avatar::Pose(const motion::Skeleton& skeleton, const motion::ModelPose& pose) {
  auto roles = motion::ResolveJointRoles(skeleton);
  return Pose(roles ? vision::KinectFrameOf(*roles, pose) : vision::KinectFrame{});
}

vision::KinectFrame Avatar::KinectJointsOf(const BodyDrawable& drawable) const {
  std::vector<Eigen::Affine3f> skinning;
  skinning.reserve(drawable.bones.size());
  for (const auto& rows : drawable.bones) {
    Eigen::Affine3f m = Eigen::Affine3f::Identity();
    m.matrix().topRows<3>() = rows;
    skinning.push_back(m);
  }
  return vision::PosedKinectJoints(*body_, skinning);
}

void Avatar::Reset() { poser_->Reset(); }

}  // namespace vt::render
