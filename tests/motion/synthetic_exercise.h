// A synthetic exercise built in code, with known apices, hold and constraints, for the analysis
// and playback tests: a standing figure (Kinect joint names, T-pose rest, y up, facing +z) that
// raises its right arm sideways at constant angular speed from hanging to horizontal, holds it,
// lowers it the same way and rests, elbow straight throughout.
#pragma once

#include <Eigen/Geometry>
#include <numbers>

#include "motion/clip.h"
#include "motion/skeleton.h"

namespace vt::test {

struct SyntheticExercise {
  motion::Skeleton skeleton;
  motion::Clip clip;
  int apex1 = 0;  // last frame of the raise
  int apex2 = 0;  // last frame of the hold
};

inline motion::RawJoint Joint(const char* name, Eigen::Vector3d offset) {
  motion::RawJoint j;
  j.name = name;
  j.offset = offset;
  return j;
}

// rest_s, raise_s, hold_s, lower_s, rest_s again, at `fps`. `elbow_wobble_rad` bends the elbow
// sinusoidally (0: straight, a point constraint on the elbow).
inline SyntheticExercise MakeAbduction(double fps = 30, double rest_s = 0.5, double raise_s = 1.0,
                                       double hold_s = 1.0, double lower_s = 1.0,
                                       double elbow_wobble_rad = 0.0) {
  using Eigen::Vector3d;
  motion::RawSkeleton raw;
  motion::RawJoint root = Joint("SpineBase", {0, 1.0, 0});
  motion::RawJoint mid = Joint("SpineMid", {0, 0.25, 0});
  motion::RawJoint chest = Joint("SpineShoulder", {0, 0.25, 0});
  motion::RawJoint neck = Joint("Neck", {0, 0.08, 0});
  neck.children.push_back(Joint("Head", {0, 0.15, 0}));
  chest.children.push_back(neck);
  for (const bool left : {true, false}) {
    const double side = left ? 1 : -1;
    motion::RawJoint clavicle = Joint(left ? "ClavicleLeft" : "ClavicleRight", {0, 0, 0});
    motion::RawJoint shoulder = Joint(left ? "ShoulderLeft" : "ShoulderRight", {side * 0.18, 0, 0});
    motion::RawJoint elbow = Joint(left ? "ElbowLeft" : "ElbowRight", {side * 0.28, 0, 0});
    elbow.children.push_back(Joint(left ? "WristLeft" : "WristRight", {side * 0.25, 0, 0}));
    shoulder.children.push_back(elbow);
    clavicle.children.push_back(shoulder);
    chest.children.push_back(clavicle);
  }
  mid.children.push_back(chest);
  root.children.push_back(mid);
  raw.roots.push_back(root);
  SyntheticExercise out;
  out.skeleton = motion::BuildSkeleton(raw).value();

  const int rest = static_cast<int>(rest_s * fps), raise = static_cast<int>(raise_s * fps);
  const int hold = static_cast<int>(hold_s * fps), lower = static_cast<int>(lower_s * fps);
  const int frames = rest + raise + hold + lower + rest + 1;
  out.apex1 = rest + raise;
  out.apex2 = rest + raise + hold;
  out.clip = motion::Clip(out.skeleton, fps, frames);
  const int sl = out.skeleton.Find("ShoulderLeft"), sr = out.skeleton.Find("ShoulderRight");
  const int er = out.skeleton.Find("ElbowRight");
  const double pi = std::numbers::pi;
  for (int f = 0; f < frames; ++f) {
    // Right arm elevation: 0 hanging, pi/2 horizontal.
    double elevation = 0;
    if (f >= out.apex1 && f <= out.apex2) {
      elevation = pi / 2;
    } else if (f > rest && f < out.apex1) {
      elevation = pi / 2 * (f - rest) / raise;
    } else if (f > out.apex2 && f < out.apex2 + lower) {
      elevation = pi / 2 * (1.0 - static_cast<double>(f - out.apex2) / lower);
    }
    // Hanging means the arm's rest direction (+x left, -x right) turned down to -y.
    out.clip.rotation(f, sl) = Eigen::Quaterniond(Eigen::AngleAxisd(-pi / 2, Vector3d::UnitZ()));
    out.clip.rotation(f, sr) =
        Eigen::Quaterniond(Eigen::AngleAxisd(pi / 2 - elevation, Vector3d::UnitZ()));
    out.clip.rotation(f, er) = Eigen::Quaterniond(
        Eigen::AngleAxisd(elbow_wobble_rad * std::sin(2 * pi * f / fps), Vector3d::UnitY()));
  }
  return out;
}

}  // namespace vt::test
