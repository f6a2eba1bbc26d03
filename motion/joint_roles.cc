#include "motion/joint_roles.h"

#include <cctype>
#include <vector>

namespace vt::motion {
namespace {

struct RoleNames {
  std::string name;
  std::optional<std::string> kinect;
  // Normalised candidate joint names, most specific first. "{s}" stands for the side word
  // ("left"/"right") and "{c}" for its letter ("l"/"r").
  std::vector<std::string_view> candidates;
};

// Conventions covered: Kinect v2 (ShoulderLeft, SpineShoulder), CMU/MotionBuilder and Mixamo
// (LeftArm, LeftForeArm, LeftHand, LeftUpLeg, Spine1), Biovision (LeftCollar, LeftUpArm,
// LeftLowArm), the UI-PRMD / 3ds Max style (LeftUpperArm, LeftForearm) and H-Anim/OpenPose-like
// short names (l_shoulder, l_elbow, l_wrist).
const std::vector<RoleNames>& Table() {
  static const std::vector<RoleNames> table = [] {
    std::vector<RoleNames> t(kJointRoleCount);
    auto set = [&](JointRole role, std::string name, std::optional<std::string> kinect,
                   std::vector<std::string_view> candidates) {
      t[static_cast<int>(role)] =
          RoleNames{std::move(name), std::move(kinect), std::move(candidates)};
    };
    set(JointRole::kPelvis, "Pelvis", "SpineBase",
        {"spinebase", "hips", "hip", "pelvis", "waist", "root"});
    set(JointRole::kSpine, "Spine", "SpineMid",
        {"spinemid", "spine", "lowerback", "abdomen", "spine1", "torso"});
    set(JointRole::kChest, "Chest", "SpineShoulder",
        {"spineshoulder", "chest", "spine2", "upperchest", "spine1", "thorax"});
    set(JointRole::kNeck, "Neck", "Neck", {"neck", "neck1", "lowerneck"});
    set(JointRole::kHead, "Head", "Head", {"head"});
    for (const bool left : {true, false}) {
      auto side = [&](JointRole l, JointRole r) { return left ? l : r; };
      const std::string_view s = left ? "Left" : "Right";
      auto named = [&](std::string_view base) { return std::string(base) + std::string(s); };
      auto kin = [&](std::string_view base) -> std::optional<std::string> { return named(base); };
      const std::vector<std::string_view> clavicle =
          left ? std::vector<std::string_view>{"clavicleleft", "leftclavicle", "leftcollar",
                                               "leftshoulder", "lclavicle",    "lcollar"}
               : std::vector<std::string_view>{"clavicleright", "rightclavicle", "rightcollar",
                                               "rightshoulder", "rclavicle",     "rcollar"};
      set(side(JointRole::kClavicleLeft, JointRole::kClavicleRight), named("Clavicle"),
          std::nullopt, clavicle);
      set(side(JointRole::kShoulderLeft, JointRole::kShoulderRight), named("Shoulder"),
          kin("Shoulder"),
          left ? std::vector<std::string_view>{"shoulderleft", "leftarm", "leftuparm",
                                               "leftupperarm", "lhumerus", "lshoulder",
                                               "leftshoulder"}
               : std::vector<std::string_view>{"shoulderright", "rightarm", "rightuparm",
                                               "rightupperarm", "rhumerus", "rshoulder",
                                               "rightshoulder"});
      set(side(JointRole::kElbowLeft, JointRole::kElbowRight), named("Elbow"), kin("Elbow"),
          left ? std::vector<std::string_view>{"elbowleft", "leftforearm", "leftlowarm",
                                               "leftlowerarm", "leftelbow", "lradius", "lelbow"}
               : std::vector<std::string_view>{"elbowright", "rightforearm", "rightlowarm",
                                               "rightlowerarm", "rightelbow", "rradius", "relbow"});
      set(side(JointRole::kWristLeft, JointRole::kWristRight), named("Wrist"), kin("Wrist"),
          left ? std::vector<std::string_view>{"wristleft", "leftwrist", "lwrist", "lefthand",
                                               "lhand"}
               : std::vector<std::string_view>{"wristright", "rightwrist", "rwrist", "righthand",
                                               "rhand"});
      set(side(JointRole::kHandLeft, JointRole::kHandRight), named("Hand"), kin("Hand"),
          left ? std::vector<std::string_view>{"handleft", "lefthandindex1", "lefthandmiddle1",
                                               "leftfingerbase"}
               : std::vector<std::string_view>{"handright", "righthandindex1", "righthandmiddle1",
                                               "rightfingerbase"});
      set(side(JointRole::kHandTipLeft, JointRole::kHandTipRight), named("HandTip"), kin("HandTip"),
          left ? std::vector<std::string_view>{"handtipleft", "lefthandindex1end", "lefthandend"}
               : std::vector<std::string_view>{"handtipright", "righthandindex1end",
                                               "righthandend"});
      set(side(JointRole::kThumbLeft, JointRole::kThumbRight), named("Thumb"), kin("Thumb"),
          left ? std::vector<std::string_view>{"thumbleft", "lthumb", "lefthandthumb1", "leftthumb"}
               : std::vector<std::string_view>{"thumbright", "rthumb", "righthandthumb1",
                                               "rightthumb"});
      set(side(JointRole::kHipLeft, JointRole::kHipRight), named("Hip"), kin("Hip"),
          left ? std::vector<std::string_view>{"hipleft", "leftupleg", "leftupperleg", "leftthigh",
                                               "lefthip", "lfemur", "lhip"}
               : std::vector<std::string_view>{"hipright", "rightupleg", "rightupperleg",
                                               "rightthigh", "righthip", "rfemur", "rhip"});
      set(side(JointRole::kKneeLeft, JointRole::kKneeRight), named("Knee"), kin("Knee"),
          left ? std::vector<std::string_view>{"kneeleft", "leftleg", "leftlowleg", "leftlowerleg",
                                               "leftshin", "leftknee", "ltibia", "lknee"}
               : std::vector<std::string_view>{"kneeright", "rightleg", "rightlowleg",
                                               "rightlowerleg", "rightshin", "rightknee", "rtibia",
                                               "rknee"});
      set(side(JointRole::kAnkleLeft, JointRole::kAnkleRight), named("Ankle"), kin("Ankle"),
          left ? std::vector<std::string_view>{"ankleleft", "leftankle", "leftfoot", "lfoot",
                                               "lankle"}
               : std::vector<std::string_view>{"ankleright", "rightankle", "rightfoot", "rfoot",
                                               "rankle"});
      set(side(JointRole::kFootLeft, JointRole::kFootRight), named("Foot"), kin("Foot"),
          left ? std::vector<std::string_view>{"footleft", "lefttoebase", "lefttoe", "lefttoes",
                                               "ltoes", "ltoe"}
               : std::vector<std::string_view>{"footright", "righttoebase", "righttoe", "righttoes",
                                               "rtoes", "rtoe"});
    }
    return t;
  }();
  return table;
}

}  // namespace

std::string_view JointRoleName(JointRole role) { return Table()[static_cast<int>(role)].name; }

std::optional<std::string_view> KinectNameForRole(JointRole role) {
  const auto& kinect = Table()[static_cast<int>(role)].kinect;
  if (!kinect) return std::nullopt;
  return std::string_view(*kinect);
}

std::optional<JointRole> JointRoles::RoleOf(int joint) const {
  for (int r = 0; r < kJointRoleCount; ++r) {
    if (joints_[r] == joint) return static_cast<JointRole>(r);
  }
  return std::nullopt;
}

std::string NormaliseJointName(std::string_view name) {
  if (const size_t colon = name.rfind(':'); colon != std::string_view::npos) {
    name.remove_prefix(colon + 1);
  }
  std::string out;
  out.reserve(name.size());
  for (char c : name) {
    if (c == '_' || c == '-' || c == '.' || c == ' ') continue;
    out.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  }
  return out;
}

Result<JointRoles> ResolveJointRoles(const Skeleton& skeleton,
                                     const JointRoleOverrides& overrides) {
  std::vector<std::string> normalised;
  normalised.reserve(skeleton.joint_count());
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    normalised.push_back(NormaliseJointName(skeleton.name(j)));
  }
  JointRoles roles;
  std::vector<bool> taken(skeleton.joint_count(), false);
  // Overrides first, so name matching never hands their joints to another role.
  for (const auto& [role, name] : overrides) {
    const int joint = skeleton.Find(name);
    if (joint < 0) {
      return Error{"", 0,
                   "role " + std::string(JointRoleName(role)) + ": no joint named '" + name + "'"};
    }
    roles.set(role, joint);
    taken[joint] = true;
  }
  // Then each role's candidates in priority order, pass by pass, so that e.g. "leftarm"
  // claims the shoulder before "leftshoulder" could; a joint takes at most one role.
  const auto& table = Table();
  size_t longest = 0;
  for (const RoleNames& r : table) longest = std::max(longest, r.candidates.size());
  for (size_t rank = 0; rank < longest; ++rank) {
    for (int r = 0; r < kJointRoleCount; ++r) {
      if (roles.has(static_cast<JointRole>(r)) || rank >= table[r].candidates.size()) continue;
      for (int j = 0; j < skeleton.joint_count(); ++j) {
        if (!taken[j] && normalised[j] == table[r].candidates[rank]) {
          roles.set(static_cast<JointRole>(r), j);
          taken[j] = true;
          break;
        }
      }
    }
  }
  // "LeftShoulder" is the collar bone only where a shoulder joint proper ("LeftArm") exists;
  // in conventions without collar joints it is the shoulder.
  for (auto [clavicle, shoulder] :
       {std::pair{JointRole::kClavicleLeft, JointRole::kShoulderLeft},
        std::pair{JointRole::kClavicleRight, JointRole::kShoulderRight}}) {
    if (roles.has(clavicle) && !roles.has(shoulder) && !overrides.contains(clavicle)) {
      roles.set(shoulder, roles.joint(clavicle));
      roles.set(clavicle, -1);
    }
  }
  return roles;
}

}  // namespace vt::motion
