// The skeleton: an editable raw tree and the immutable runtime form built from it.
//
// As in ozz-animation (STYLE.md), the raw form is a tree of vectors that readers and the stream
// fitter fill in; BuildSkeleton() validates it and packs it into a flat Skeleton whose joints are
// in depth-first order, every parent before its children, so local-to-model is one forward loop.
// Units: metres everywhere in motion/.
#pragma once

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "base/result.h"

namespace vt::motion {

// One joint of the editable tree: its name, its rest offset from the parent joint (metres, in the
// parent's local frame; for a root, its rest position in model space) and its children.
struct RawJoint {
  std::string name;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<RawJoint> children;
};

// An editable skeleton: one or more root joints.
struct RawSkeleton {
  std::vector<RawJoint> roots;
};

// The runtime skeleton. Immutable once built; joints indexed 0..joint_count()-1 in depth-first
// order, parent(j) < j for every non-root joint.
class Skeleton {
 public:
  static constexpr int kNoParent = -1;

  Skeleton() = default;

  int joint_count() const { return static_cast<int>(names_.size()); }
  const std::string& name(int joint) const { return names_[joint]; }
  // Index of the parent joint, or kNoParent for a root.
  int parent(int joint) const { return parents_[joint]; }
  std::span<const int> parents() const { return parents_; }
  // Rest offset from the parent (metres, parent's frame); for a root, its rest position.
  const Eigen::Vector3d& rest_offset(int joint) const { return rest_offsets_[joint]; }
  std::span<const std::string> names() const { return names_; }

  // Index of the joint with this exact name, or -1.
  int Find(std::string_view name) const;
  // True if `ancestor` lies strictly above `joint` on its path to the root.
  bool IsAncestor(int ancestor, int joint) const;
  // Indices of the direct children of `joint`, in order.
  std::vector<int> Children(int joint) const;

 private:
  friend Result<Skeleton> BuildSkeleton(const RawSkeleton& raw);
  std::vector<std::string> names_;
  std::vector<int> parents_;
  std::vector<Eigen::Vector3d> rest_offsets_;
};

// Packs `raw` into a runtime Skeleton. Rules: at least one joint; every name non-empty and unique;
// every offset finite. Errors name the offending joint; they carry no file (callers add it).
Result<Skeleton> BuildSkeleton(const RawSkeleton& raw);

// The inverse of BuildSkeleton, for editing a built skeleton (e.g. inserting joints).
RawSkeleton ToRawSkeleton(const Skeleton& skeleton);

}  // namespace vt::motion
