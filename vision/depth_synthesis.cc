#include "vision/depth_synthesis.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "motion/kinect_joints.h"

namespace vt::vision {
namespace {

constexpr double kNoHit = std::numeric_limits<double>::infinity();

// Distance along the unit ray `dir` from the origin to the capsule's surface, or kNoHit.
// (Ray-capsule: the infinite cylinder's quadratic, then the end spheres; I. Quilez's method.)
double IntersectCapsule(const Eigen::Vector3d& dir, const Capsule& c) {
  const Eigen::Vector3d ba = c.b - c.a;
  const Eigen::Vector3d oa = -c.a;
  const double baba = ba.dot(ba);
  const double bard = ba.dot(dir);
  const double baoa = ba.dot(oa);
  const double rdoa = dir.dot(oa);
  const double oaoa = oa.dot(oa);
  const double r2 = c.radius * c.radius;
  if (baba > 1e-12) {
    const double a = baba - bard * bard;
    const double b = baba * rdoa - baoa * bard;
    const double cc = baba * oaoa - baoa * baoa - r2 * baba;
    const double h = b * b - a * cc;
    if (a > 1e-12 && h >= 0.0) {
      const double t = (-b - std::sqrt(h)) / a;
      const double y = baoa + t * bard;
      if (y > 0.0 && y < baba && t > 0.0) return t;
    }
  }
  // The end spheres: whichever the cylinder test did not settle.
  double best = kNoHit;
  for (const Eigen::Vector3d* centre : {&c.a, &c.b}) {
    const Eigen::Vector3d oc = -*centre;
    const double b = oc.dot(dir);
    const double h = b * b - (oc.dot(oc) - r2);
    if (h < 0.0) continue;
    const double t = -b - std::sqrt(h);
    if (t > 0.0) best = std::min(best, t);
  }
  return best;
}

}  // namespace

std::vector<Capsule> BodyCapsules(const std::vector<std::string>& names,
                                  const std::vector<Eigen::Vector3d>& positions,
                                  const std::vector<uint8_t>& tracked) {
  std::array<const Eigen::Vector3d*, 25> joint{};
  for (size_t i = 0; i < names.size() && i < positions.size(); ++i) {
    const int index = motion::KinectJointIndex(names[i]);
    if (index >= 0 && (i >= tracked.size() || tracked[i] != 0)) joint[index] = &positions[i];
  }
  auto at = [&joint](std::string_view name) { return joint[motion::KinectJointIndex(name)]; };
  std::vector<Capsule> out;
  auto add = [&out](const Eigen::Vector3d* a, const Eigen::Vector3d* b, double radius) {
    if (a != nullptr && b != nullptr) out.push_back({*a, *b, radius});
  };
  const auto* base = at("SpineBase");
  const auto* top = at("SpineShoulder");
  const auto* left = at("ShoulderLeft");
  const auto* right = at("ShoulderRight");
  if (base != nullptr && top != nullptr) {
    const Eigen::Vector3d lateral = (left != nullptr && right != nullptr)
                                        ? Eigen::Vector3d(*right - *left)
                                        : Eigen::Vector3d(-Eigen::Vector3d::UnitX());
    Capsule l, r;
    TorsoCapsules(*base, *top, lateral, &l, &r);
    out.push_back(l);
    out.push_back(r);
  }
  add(left, right, kGirdleRadiusM);
  add(top, at("Neck"), kNeckRadiusM);
  add(at("Neck"), at("Head"), kNeckRadiusM);
  add(at("Head"), at("Head"), kHeadRadiusM);
  for (const char* side : {"Left", "Right"}) {
    const std::string s(side);
    const auto* shoulder = at("Shoulder" + s);
    const auto* elbow = at("Elbow" + s);
    const auto* wrist = at("Wrist" + s);
    add(shoulder, elbow, kUpperArmRadiusM);
    add(elbow, wrist, kForearmRadiusM);
    if (elbow != nullptr && wrist != nullptr) {
      const Eigen::Vector3d hand = HandCentre(*elbow, *wrist);
      out.push_back({hand, hand, kHandRadiusM});
    }
    add(at("Hip" + s), at("Knee" + s), kThighRadiusM);
    add(at("Knee" + s), at("Ankle" + s), kShinRadiusM);
    add(at("Ankle" + s), at("Foot" + s), kFootRadiusM);
  }
  add(at("HipLeft"), at("HipRight"), kPelvisRadiusM);
  return out;
}

DepthImage RenderDepth(const std::vector<Capsule>& capsules, const DepthScene& scene,
                       const DepthIntrinsics& intrinsics, uint64_t timestamp_us) {
  const int w = intrinsics.width;
  const int h = intrinsics.height;
  std::vector<double> z(static_cast<size_t>(w) * h, kNoHit);
  // The background: each pixel's ray against the floor and the wall.
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector3d ray = intrinsics.Ray(u + 0.5, v + 0.5);
      double best = kNoHit;
      if (scene.wall) best = scene.wall_z_m;
      if (scene.floor && ray.y() < -1e-9) {
        const double t = scene.floor_y_m / ray.y();
        if (t > 0.0) best = std::min(best, t);
      }
      z[static_cast<size_t>(v) * w + u] = best;
    }
  }
  // Each capsule only over its projected bounding box, so a frame costs the body's area.
  for (const Capsule& c : capsules) {
    const Eigen::Vector3d lo = c.a.cwiseMin(c.b).array() - c.radius;
    const Eigen::Vector3d hi = c.a.cwiseMax(c.b).array() + c.radius;
    if (hi.z() <= 0.05) continue;
    double u0 = w, u1 = -1, v0 = h, v1 = -1;
    for (int corner = 0; corner < 8; ++corner) {
      Eigen::Vector3d p((corner & 1) ? hi.x() : lo.x(), (corner & 2) ? hi.y() : lo.y(),
                        (corner & 4) ? hi.z() : lo.z());
      p.z() = std::max(p.z(), 0.05);
      const Eigen::Vector2d px = intrinsics.Project(p);
      u0 = std::min(u0, px.x());
      u1 = std::max(u1, px.x());
      v0 = std::min(v0, px.y());
      v1 = std::max(v1, px.y());
    }
    const int ub = std::max(0, static_cast<int>(std::floor(u0)));
    const int ue = std::min(w - 1, static_cast<int>(std::ceil(u1)));
    const int vb = std::max(0, static_cast<int>(std::floor(v0)));
    const int ve = std::min(h - 1, static_cast<int>(std::ceil(v1)));
    for (int v = vb; v <= ve; ++v) {
      for (int u = ub; u <= ue; ++u) {
        const Eigen::Vector3d ray = intrinsics.Ray(u + 0.5, v + 0.5);
        const double norm = ray.norm();
        const double t = IntersectCapsule(ray / norm, c);
        if (t == kNoHit) continue;
        double& depth = z[static_cast<size_t>(v) * w + u];
        depth = std::min(depth, t / norm);  // Range to z: the ray's z component is 1.
      }
    }
  }
  DepthImage image = DepthImage::Empty(intrinsics, timestamp_us);
  for (size_t i = 0; i < z.size(); ++i) {
    if (std::isfinite(z[i]) && z[i] > 0.0) {
      image.depth_mm[i] = static_cast<uint16_t>(std::clamp(std::lround(z[i] * 1000.0), 0L, 65535L));
    }
  }
  return image;
}

void ApplyKinectNoise(const KinectNoise& noise, std::mt19937* rng, DepthImage* image) {
  const int w = image->width();
  const int h = image->height();
  const std::vector<uint16_t> clean = image->depth_mm;
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const auto jump_mm = static_cast<int>(noise.edge_jump_m * 1000.0);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const size_t i = static_cast<size_t>(v) * w + u;
      const int d = clean[i];
      // Draw every random number for every pixel, so one change of a rule does not reshuffle
      // the whole sequence.
      const double g = gauss(*rng);
      const double edge_draw = uniform(*rng);
      const double drop_draw = uniform(*rng);
      if (d == 0) continue;
      const double z = d / 1000.0;
      bool edge = false;
      for (const auto& [du, dv] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int uu = u + du, vv = v + dv;
        if (uu < 0 || vv < 0 || uu >= w || vv >= h) continue;
        const int n = clean[static_cast<size_t>(vv) * w + uu];
        if (n == 0 || std::abs(n - d) > jump_mm) edge = true;
      }
      if ((edge && edge_draw < noise.edge_hole_probability) ||
          drop_draw < noise.dropout_probability || z > noise.max_range_m) {
        image->depth_mm[i] = 0;
        continue;
      }
      const double noisy = z + g * noise.sigma_per_m * z * z;
      // Quantise in disparity (inverse depth): steps of q z^2 in depth.
      const double q = noise.quantisation_per_m;
      const double level = std::round(1.0 / (noisy * q));
      const double quantised = level > 0.0 ? 1.0 / (level * q) : 0.0;
      image->depth_mm[i] =
          static_cast<uint16_t>(std::clamp(std::lround(quantised * 1000.0), 0L, 65535L));
    }
  }
}

std::vector<DepthImage> SynthesizeDepth(const motion::SkeletonStream& stream,
                                        const DepthSynthesisOptions& options) {
  std::vector<DepthImage> out;
  out.reserve(static_cast<size_t>(stream.frame_count()));
  std::mt19937 rng(options.seed);
  const auto joints = static_cast<size_t>(stream.joint_count());
  std::vector<Eigen::Vector3d> positions(joints);
  std::vector<uint8_t> tracked(joints);
  for (int f = 0; f < stream.frame_count(); ++f) {
    for (size_t j = 0; j < joints; ++j) {
      positions[j] = stream.position(f, static_cast<int>(j));
      tracked[j] = stream.is_tracked(f, static_cast<int>(j)) ? 1 : 0;
    }
    const double t = stream.times[f] - stream.times.front();
    const auto stamp = static_cast<uint64_t>(std::llround(std::max(t, 0.0) * 1e6));
    DepthImage image = RenderDepth(BodyCapsules(stream.joint_names, positions, tracked),
                                   options.scene, options.intrinsics, stamp);
    if (options.add_noise) ApplyKinectNoise(options.noise, &rng, &image);
    out.push_back(std::move(image));
  }
  return out;
}

motion::SkeletonStream PlaceBeforeSensor(const motion::SkeletonStream& stream, double distance_m,
                                         double below_m) {
  motion::SkeletonStream out = stream;
  if (stream.frame_count() == 0) return out;
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();
  const int base = stream.JointIndex("SpineBase");
  if (base >= 0 && stream.is_tracked(0, base)) {
    anchor = stream.position(0, base);
  } else {
    int count = 0;
    for (int j = 0; j < stream.joint_count(); ++j) {
      if (!stream.is_tracked(0, j)) continue;
      anchor += stream.position(0, j);
      ++count;
    }
    if (count > 0) anchor /= count;
  }
  const Eigen::Vector3d offset = Eigen::Vector3d(0.0, -below_m, distance_m) - anchor;
  for (auto& p : out.positions) p += offset;
  return out;
}

}  // namespace vt::vision
