#include "motion/skeleton.h"

#include <unordered_set>

namespace vt::motion {

int Skeleton::Find(std::string_view name) const {
  for (int j = 0; j < joint_count(); ++j) {
    if (names_[j] == name) return j;
  }
  return -1;
}

bool Skeleton::IsAncestor(int ancestor, int joint) const {
  for (int p = parents_[joint]; p != kNoParent; p = parents_[p]) {
    if (p == ancestor) return true;
  }
  return false;
}

std::vector<int> Skeleton::Children(int joint) const {
  std::vector<int> out;
  for (int j = joint + 1; j < joint_count(); ++j) {
    if (parents_[j] == joint) out.push_back(j);
  }
  return out;
}

namespace {

// Depth-first walk that appends `joint` and its subtree; returns false with `why` on a bad joint.
bool Append(const RawJoint& joint, int parent, std::unordered_set<std::string>& seen,
            std::vector<std::string>& names, std::vector<int>& parents,
            std::vector<Eigen::Vector3d>& offsets, std::string& why) {
  if (joint.name.empty()) {
    why = "a joint has an empty name";
    return false;
  }
  if (!seen.insert(joint.name).second) {
    why = "joint name '" + joint.name + "' is used twice";
    return false;
  }
  if (!joint.offset.allFinite()) {
    why = "joint '" + joint.name + "' has a non-finite offset";
    return false;
  }
  const int index = static_cast<int>(names.size());
  names.push_back(joint.name);
  parents.push_back(parent);
  offsets.push_back(joint.offset);
  for (const RawJoint& child : joint.children) {
    if (!Append(child, index, seen, names, parents, offsets, why)) return false;
  }
  return true;
}

void AppendRaw(const Skeleton& skeleton, int joint, RawJoint* out) {
  out->name = skeleton.name(joint);
  out->offset = skeleton.rest_offset(joint);
  for (int child : skeleton.Children(joint)) {
    AppendRaw(skeleton, child, &out->children.emplace_back());
  }
}

}  // namespace

Result<Skeleton> BuildSkeleton(const RawSkeleton& raw) {
  Skeleton skeleton;
  std::unordered_set<std::string> seen;
  std::string why;
  for (const RawJoint& root : raw.roots) {
    if (!Append(root, Skeleton::kNoParent, seen, skeleton.names_, skeleton.parents_,
                skeleton.rest_offsets_, why)) {
      return Error{"", 0, why};
    }
  }
  if (skeleton.names_.empty()) return Error{"", 0, "the skeleton has no joints"};
  return skeleton;
}

RawSkeleton ToRawSkeleton(const Skeleton& skeleton) {
  RawSkeleton raw;
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    if (skeleton.parent(j) == Skeleton::kNoParent)
      AppendRaw(skeleton, j, &raw.roots.emplace_back());
  }
  return raw;
}

}  // namespace vt::motion
