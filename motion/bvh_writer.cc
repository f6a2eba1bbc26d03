// BVH writing: the standard tab-indented layout, numbers formatted with std::to_chars straight
// into the output string.
#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include "base/replace_file.h"
#include "motion/bvh.h"
#include "motion/euler.h"

namespace vt::motion {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
// Digits after the point for lengths (file units) and angles (degrees): a write-read round trip
// reproduces every channel within 5e-7.
constexpr int kDecimals = 6;
// Values smaller than half the last printed digit are written as 0, never as "-0.000000".
constexpr double kPrintedZero = 5e-7;

void AppendFixed(double value, std::string* out) {
  if (std::abs(value) < kPrintedZero) value = 0.0;
  // Fixed notation of the largest double has 309 digits before the point.
  std::array<char, 400> buffer;
  const auto [end, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value,
                                       std::chars_format::fixed, kDecimals);
  if (ec == std::errc()) {
    out->append(buffer.data(), end);
  } else {
    const auto [fallback_end, fallback_ec] =
        std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
    out->append(buffer.data(), fallback_ec == std::errc() ? fallback_end : buffer.data());
  }
}

// The shortest text that reads back as exactly `value`.
void AppendShortest(double value, std::string* out) {
  std::array<char, 64> buffer;
  const auto [end, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  if (ec == std::errc()) out->append(buffer.data(), end);
}

void AppendIndent(int depth, std::string* out) { out->append(static_cast<size_t>(depth), '\t'); }

void AppendOffset(const Eigen::Vector3d& offset, double metres_per_unit, int depth,
                  std::string* out) {
  AppendIndent(depth, out);
  *out += "OFFSET";
  for (int axis = 0; axis < 3; ++axis) {
    *out += ' ';
    AppendFixed(offset[axis] / metres_per_unit, out);
  }
  *out += '\n';
}

// A joint name as one BVH token: whitespace would split it, so it becomes '_'.
std::string TokenName(const std::string& name) {
  std::string out = name;
  for (char& c : out) {
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v') c = '_';
  }
  return out;
}

std::string_view ChannelName(BvhChannel channel) {
  static constexpr std::array<std::string_view, 6> kNames = {"Xposition", "Yposition", "Zposition",
                                                             "Xrotation", "Yrotation", "Zrotation"};
  return kNames[static_cast<int>(channel)];
}

bool IsPosition(BvhChannel channel) { return channel <= BvhChannel::kZposition; }
int ChannelAxis(BvhChannel channel) { return static_cast<int>(channel) % 3; }

bool IsLeaf(const Skeleton& skeleton, int joint) {
  return joint + 1 == skeleton.joint_count() || skeleton.parent(joint + 1) != joint;
}

// Per joint: how it is written. End Sites are written as such only where the file can say so
// (a leaf with a parent); their channels, if any, are dropped.
struct WrittenJoint {
  bool end_site = false;
  std::vector<BvhChannel> channels;
  std::optional<EulerOrder> rotation_order;
};

std::vector<WrittenJoint> PlanJoints(const Skeleton& skeleton,
                                     const std::vector<BvhJointLayout>& layout) {
  std::vector<WrittenJoint> out(static_cast<size_t>(skeleton.joint_count()));
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    WrittenJoint& written = out[j];
    written.end_site =
        layout[j].end_site && skeleton.parent(j) != Skeleton::kNoParent && IsLeaf(skeleton, j);
    if (written.end_site) continue;
    std::array<Axis, 3> axes{};
    int rotation_count = 0;
    for (const BvhChannel channel : layout[j].channels) {
      // Not a channel (a bad cast) or listed twice (a repeated axis): cannot be written back.
      if (static_cast<int>(channel) < 0 || static_cast<int>(channel) > 5) continue;
      if (std::find(written.channels.begin(), written.channels.end(), channel) !=
          written.channels.end()) {
        continue;
      }
      if (!IsPosition(channel)) axes[rotation_count++] = static_cast<Axis>(ChannelAxis(channel));
      written.channels.push_back(channel);
    }
    if (rotation_count > 0) {
      written.rotation_order = EulerOrder::Make(std::span<const Axis>(axes.data(), rotation_count));
    }
  }
  return out;
}

}  // namespace

std::vector<BvhJointLayout> DefaultBvhLayout(const Skeleton& skeleton) {
  std::vector<BvhJointLayout> out(static_cast<size_t>(skeleton.joint_count()));
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    if (skeleton.parent(j) == Skeleton::kNoParent) {
      out[j].channels = {BvhChannel::kXposition, BvhChannel::kYposition, BvhChannel::kZposition};
    }
    out[j].channels.insert(out[j].channels.end(), {BvhChannel::kZrotation, BvhChannel::kYrotation,
                                                   BvhChannel::kXrotation});
  }
  return out;
}

std::string FormatBvh(const BvhDocument& doc) {
  const Skeleton& skeleton = doc.skeleton;
  const int n = skeleton.joint_count();
  const std::vector<BvhJointLayout> layout =
      doc.layout.size() == static_cast<size_t>(n) ? doc.layout : DefaultBvhLayout(skeleton);
  const double metres_per_unit =
      doc.metres_per_unit > 0.0 && std::isfinite(doc.metres_per_unit) ? doc.metres_per_unit : 1.0;
  const std::vector<WrittenJoint> joints = PlanJoints(skeleton, layout);
  size_t channel_count = 0;
  for (const WrittenJoint& joint : joints) channel_count += joint.channels.size();
  const bool clip_matches = doc.clip.joint_count() == n;
  const int frame_count = clip_matches ? doc.clip.frame_count() : 0;

  std::string out;
  // About 11 bytes a value ("-123.456789 "), plus the hierarchy.
  out.reserve(static_cast<size_t>(frame_count) * channel_count * 11 + static_cast<size_t>(n) * 160 +
              64);
  out += "HIERARCHY\n";
  std::vector<int> open;  // joints whose '{' is written and '}' is not, outermost first
  const auto close_until = [&](int parent) {
    while (!open.empty() && open.back() != parent) {
      open.pop_back();
      AppendIndent(static_cast<int>(open.size()), &out);
      out += "}\n";
    }
  };
  for (int j = 0; j < n; ++j) {
    close_until(skeleton.parent(j));
    const int depth = static_cast<int>(open.size());
    AppendIndent(depth, &out);
    if (joints[j].end_site) {
      out += "End Site\n";
    } else {
      out += skeleton.parent(j) == Skeleton::kNoParent ? "ROOT " : "JOINT ";
      out += TokenName(skeleton.name(j));
      out += '\n';
    }
    AppendIndent(depth, &out);
    out += "{\n";
    AppendOffset(skeleton.rest_offset(j), metres_per_unit, depth + 1, &out);
    if (!joints[j].end_site) {
      AppendIndent(depth + 1, &out);
      out += "CHANNELS ";
      out += std::to_string(joints[j].channels.size());
      for (const BvhChannel channel : joints[j].channels) {
        out += ' ';
        out += ChannelName(channel);
      }
      out += '\n';
      if (IsLeaf(skeleton, j)) {
        AppendIndent(depth + 1, &out);
        out += "End Site\n";
        AppendIndent(depth + 1, &out);
        out += "{\n";
        AppendOffset(Eigen::Vector3d::Zero(), 1.0, depth + 2, &out);
        AppendIndent(depth + 1, &out);
        out += "}\n";
      }
    }
    open.push_back(j);
  }
  close_until(Skeleton::kNoParent);

  out += "MOTION\nFrames: ";
  out += std::to_string(frame_count);
  out += "\nFrame Time: ";
  AppendShortest(doc.clip.fps() > 0.0 ? 1.0 / doc.clip.fps() : 1.0 / 30.0, &out);
  out += '\n';

  // Each joint's previous angles, so every frame picks the solution nearest the last one.
  std::vector<EulerAngles> previous(static_cast<size_t>(n), EulerAngles{0.0, 0.0, 0.0});
  for (int f = 0; f < frame_count; ++f) {
    bool first_value = true;
    for (int j = 0; j < n; ++j) {
      const WrittenJoint& joint = joints[j];
      if (joint.channels.empty()) continue;
      EulerAngles angles = {0.0, 0.0, 0.0};
      if (joint.rotation_order) {
        angles = QuaternionToEuler(*joint.rotation_order, doc.clip.rotation(f, j), previous[j]);
        previous[j] = angles;
      }
      const Eigen::Vector3d& translation = doc.clip.translation(f, j);
      int rotation_index = 0;
      for (const BvhChannel channel : joint.channels) {
        if (!first_value) out += ' ';
        first_value = false;
        if (IsPosition(channel)) {
          AppendFixed(translation[ChannelAxis(channel)] / metres_per_unit, &out);
        } else {
          AppendFixed(angles[rotation_index++] * kRadToDeg, &out);
        }
      }
    }
    out += '\n';
  }
  return out;
}

Status WriteBvhFile(const std::string& path, const BvhDocument& doc) {
  const int n = doc.skeleton.joint_count();
  if (doc.clip.joint_count() != n) {
    return Error{path, 0,
                 "cannot write: the clip has " + std::to_string(doc.clip.joint_count()) +
                     " joints, the skeleton " + std::to_string(n)};
  }
  for (int f = 0; f < doc.clip.frame_count(); ++f) {
    for (int j = 0; j < n; ++j) {
      if (!doc.clip.translation(f, j).allFinite() ||
          !doc.clip.rotation(f, j).coeffs().allFinite()) {
        return Error{path, 0,
                     "cannot write: frame " + std::to_string(f) + " of joint '" +
                         doc.skeleton.name(j) + "' is not finite"};
      }
    }
  }
  const std::string text = FormatBvh(doc);
  return ReplaceFile(path, text);
}

}  // namespace vt::motion
