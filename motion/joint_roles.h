// Joint roles: which joint of a skeleton is the pelvis, a shoulder, an elbow, a wrist...
//
// The analysis (paper §3.3: wrist trajectories), the breathing (§4: two spine joints) and the
// conversion to Kinect names all need to find joints by what they are, whatever the skeleton's
// naming convention. Names are matched after normalisation (lower case, namespace prefixes such
// as "mixamorig:" dropped, '_', '-', '.' and spaces removed) against per-role candidate lists in
// priority order, so a convention's specific names win over ambiguous ones: "LeftArm" is the
// shoulder in CMU/MotionBuilder files, where "LeftShoulder" is the collar bone.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "motion/skeleton.h"

namespace vt::motion {

enum class JointRole {
  kPelvis,
  kSpine,  // lower/mid spine: the joint near the root whose rotation bends the torso
  kChest,  // upper spine, at the base of the neck
  kNeck,
  kHead,
  kClavicleLeft,
  kShoulderLeft,
  kElbowLeft,
  kWristLeft,
  kHandLeft,
  kHandTipLeft,
  kThumbLeft,
  kHipLeft,
  kKneeLeft,
  kAnkleLeft,
  kFootLeft,
  kClavicleRight,
  kShoulderRight,
  kElbowRight,
  kWristRight,
  kHandRight,
  kHandTipRight,
  kThumbRight,
  kHipRight,
  kKneeRight,
  kAnkleRight,
  kFootRight,
  kCount
};
inline constexpr int kJointRoleCount = static_cast<int>(JointRole::kCount);

// The role's name as used in messages and JSON ("ShoulderLeft", "Clavicle Left" is "ClavicleLeft").
std::string_view JointRoleName(JointRole role);
// The Kinect v2 joint name for the role, or nullopt (clavicles have none).
std::optional<std::string_view> KinectNameForRole(JointRole role);

// Explicit role assignments by joint name, overriding the name matching.
using JointRoleOverrides = std::map<JointRole, std::string>;

// The joint index playing each role in one skeleton, -1 where none does.
class JointRoles {
 public:
  JointRoles() { joints_.fill(-1); }
  int joint(JointRole role) const { return joints_[static_cast<int>(role)]; }
  bool has(JointRole role) const { return joint(role) >= 0; }
  void set(JointRole role, int joint) { joints_[static_cast<int>(role)] = joint; }
  // The role of `joint`, if it has one.
  std::optional<JointRole> RoleOf(int joint) const;

 private:
  std::array<int, kJointRoleCount> joints_;
};

// Resolves every role for `skeleton`. An override naming a joint the skeleton lacks is an error.
Result<JointRoles> ResolveJointRoles(const Skeleton& skeleton,
                                     const JointRoleOverrides& overrides = {});

// Lower case, namespace prefix ("mixamorig:", "Character1_") dropped, separators removed.
std::string NormaliseJointName(std::string_view name);

}  // namespace vt::motion
