#include "vision/depth_segmentation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>

namespace vt::vision {

namespace {

// A floor candidate must lie at least this far below the sensor, metres.
constexpr double kMinSensorHeightM = 0.3;
// Points more than kBelowFloorM under a candidate count against it; more than kMaxBelowShare
// of its inliers and it is not the floor.
constexpr double kBelowFloorM = 0.05;
constexpr double kMaxBelowShare = 0.1;

}  // namespace

FloorPlane FindFloor(const DepthImage& image) {
  const DepthIntrinsics& k = image.intrinsics;
  std::vector<Eigen::Vector3d> points;
  const int step = std::max(1, k.width / 80);
  for (int v = k.height * 2 / 3; v < k.height; v += step) {
    for (int u = 0; u < k.width; u += step) {
      const uint16_t d = image.at(u, v);
      if (d != 0) points.push_back(k.Unproject(u, v, d / 1000.0));
    }
  }
  FloorPlane best;
  if (points.size() < 30) return best;
  std::mt19937 rng(12345);
  std::uniform_int_distribution<size_t> pick(0, points.size() - 1);
  size_t best_inliers = points.size() / 5;  // A floor covers a good part of the lower third.
  for (int iteration = 0; iteration < 60; ++iteration) {
    const Eigen::Vector3d& a = points[pick(rng)];
    const Eigen::Vector3d& b = points[pick(rng)];
    const Eigen::Vector3d& c = points[pick(rng)];
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-9) continue;
    n.normalize();
    if (n.y() < 0) n = -n;
    if (n.y() < std::cos(30.0 * M_PI / 180.0)) continue;
    const double d = n.dot(a);
    // The floor lies below the sensor (the origin): forearms held level in front of the body
    // make a plane too, but one the sensor may look down on from barely above.
    if (-d < kMinSensorHeightM) continue;
    size_t inliers = 0, below = 0;
    for (const auto& p : points) {
      const double distance = n.dot(p) - d;
      inliers += std::abs(distance) < 0.02 ? 1 : 0;
      below += distance < -kBelowFloorM ? 1 : 0;
    }
    // Nothing much lies under a floor; under a forearm lie the legs and the real floor.
    if (static_cast<double>(below) > kMaxBelowShare * static_cast<double>(inliers)) continue;
    if (inliers > best_inliers) {
      best_inliers = inliers;
      best = {true, n, d};
    }
  }
  return best;
}

PersonSegment SegmentPerson(const DepthImage& image, const SegmentationOptions& options,
                            const PersonRegionScore& score) {
  const DepthIntrinsics& k = image.intrinsics;
  const int w = k.width, h = k.height;
  const size_t n = static_cast<size_t>(w) * h;
  PersonSegment out;
  out.mask.assign(n, 0);
  out.floor = FindFloor(image);
  // The rays' x per column and y per row, as DepthIntrinsics::Ray computes them (so the same
  // bits): Unproject per pixel took two tangents each time.
  std::vector<double> ray_x(static_cast<size_t>(w)), ray_y(static_cast<size_t>(h));
  const double xz = k.XzFactor(), yz = k.YzFactor();
  for (int u = 0; u < w; ++u)
    ray_x[static_cast<size_t>(u)] = (static_cast<double>(u) / w - 0.5) * xz;
  for (int v = 0; v < h; ++v)
    ray_y[static_cast<size_t>(v)] = (0.5 - static_cast<double>(v) / h) * yz;
  auto unproject = [&](int u, int v, double z_m) {
    return Eigen::Vector3d(ray_x[static_cast<size_t>(u)] * z_m, ray_y[static_cast<size_t>(v)] * z_m,
                           z_m);
  };
  // Candidate pixels: in range and not floor. Region labels: 0 not candidate, -1 unvisited.
  std::vector<int> label(n, 0);
  const auto min_mm = static_cast<int>(options.min_depth_m * 1000.0);
  const auto max_mm = static_cast<int>(options.max_depth_m * 1000.0);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const size_t i = static_cast<size_t>(v) * w + u;
      const int d = image.depth_mm[i];
      if (d < min_mm || d > max_mm) continue;
      if (out.floor.found) {
        // Only what lies on the floor is floor: a hand that dips below the plane (noise, or a
        // plane a little off) stays the person's.
        const Eigen::Vector3d p = unproject(u, v, d / 1000.0);
        if (std::abs(out.floor.normal.dot(p) - out.floor.offset_m) < options.floor_margin_m) {
          continue;
        }
      }
      label[i] = -1;
    }
  }
  // Regions: candidates joined to their 4-neighbours across depth steps of at most jump_mm.
  // Union-find over the pixels in two raster passes (the room's every pixel is a candidate when
  // the range reaches 4 m, so this is the segmentation's largest cost): each set's root is its
  // first pixel in raster order, so the regions are numbered in the order a flood fill seeded
  // in raster order would number them.
  const auto jump_mm = static_cast<int>(options.connect_jump_m * 1000.0);
  std::vector<int> parent(n);
  auto root_of = [&parent](int i) {
    while (parent[static_cast<size_t>(i)] != i) {
      parent[static_cast<size_t>(i)] = parent[static_cast<size_t>(parent[static_cast<size_t>(i)])];
      i = parent[static_cast<size_t>(i)];
    }
    return i;
  };
  auto join = [&](int a, int b) {
    a = root_of(a);
    b = root_of(b);
    if (a < b)
      parent[static_cast<size_t>(b)] = a;
    else if (b < a)
      parent[static_cast<size_t>(a)] = b;
  };
  auto connected = [&](size_t i, size_t j) {
    return label[j] == -1 && std::abs(image.depth_mm[i] - image.depth_mm[j]) <= jump_mm;
  };
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const size_t i = static_cast<size_t>(v) * w + u;
      if (label[i] != -1) continue;
      parent[i] = static_cast<int>(i);
      if (u > 0 && connected(i, i - 1)) join(static_cast<int>(i), static_cast<int>(i - 1));
      if (v > 0 && connected(i, i - w)) join(static_cast<int>(i), static_cast<int>(i - w));
    }
  }
  std::vector<int> sizes = {0};
  std::vector<double> depth_sum = {0.0};
  // Each region's bounding box, so that the limbs' search below looks only round the person.
  struct Box {
    int u0, v0, u1, v1;  // inclusive
  };
  std::vector<Box> boxes = {{0, 0, -1, -1}};
  std::vector<double> u_sum = {0.0}, v_sum = {0.0};
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const size_t i = static_cast<size_t>(v) * w + u;
      if (label[i] != -1) continue;
      const int root = root_of(static_cast<int>(i));
      int id;
      if (root == static_cast<int>(i)) {
        id = static_cast<int>(sizes.size());
        sizes.push_back(0);
        depth_sum.push_back(0.0);
        u_sum.push_back(0.0);
        v_sum.push_back(0.0);
        boxes.push_back({u, v, u, v});
      } else {
        id = label[static_cast<size_t>(root)];  // numbered when the pass met the root
      }
      label[i] = id;
      const auto r = static_cast<size_t>(id);
      ++sizes[r];
      depth_sum[r] += image.depth_mm[i];
      u_sum[r] += u;
      v_sum[r] += v;
      Box& box = boxes[r];
      box = {std::min(box.u0, u), box.v0, std::max(box.u1, u), v};
    }
  }
  std::vector<double> centre_distance(sizes.size(), 0.0);
  for (size_t id = 1; id < sizes.size(); ++id) {
    centre_distance[id] =
        std::hypot(u_sum[id] / sizes[id] - w / 2.0, v_sum[id] / sizes[id] - h / 2.0);
  }
  const double area_scale = static_cast<double>(n) / (320.0 * 240.0);
  const int min_pixels = static_cast<int>(options.min_person_pixels * area_scale);
  int best = 0;
  for (int id = 1; id < static_cast<int>(sizes.size()); ++id) {
    if (sizes[id] < min_pixels) continue;
    // Prefer the larger region; a region 20 % smaller but much nearer the centre wins.
    const double size_score = sizes[id] / (1.0 + centre_distance[id] / (0.5 * w));
    const double best_score =
        best == 0 ? -1.0 : sizes[best] / (1.0 + centre_distance[best] / (0.5 * w));
    if (size_score > best_score) best = id;
  }
  if (best == 0) return out;
  const auto candidates = std::count_if(sizes.begin() + 1, sizes.end(),
                                        [min_pixels](int size) { return size >= min_pixels; });
  if (score && candidates > 1) {
    // The largest region is often not the person: a chair or a table joined to the legs, a wall
    // within range. Ask which region holds most of a person.
    std::vector<std::vector<int>> samples(sizes.size());
    for (int v = 0; v < h; v += kRegionSampleStride) {
      for (int u = 0; u < w; u += kRegionSampleStride) {
        const int i = v * w + u;
        const int id = label[static_cast<size_t>(i)];
        if (id > 0 && sizes[static_cast<size_t>(id)] >= min_pixels) {
          samples[static_cast<size_t>(id)].push_back(i);
        }
      }
    }
    double best_person = 0.0;
    for (size_t id = 1; id < sizes.size(); ++id) {
      if (samples[id].empty()) continue;
      const double person_score = score(samples[id]);
      if (person_score > best_person) {
        best_person = person_score;
        best = static_cast<int>(id);
      }
    }
  }
  out.found = true;
  // Limbs in front of the body are cut off from it by their depth edges (and the holes along
  // them): a region that touches the person across a few pixels and is not behind the body is
  // the person's too. Twice, so that a forearm attached through its upper arm joins.
  std::vector<uint8_t> person(sizes.size(), 0);
  person[static_cast<size_t>(best)] = 1;
  const double body_mm = depth_sum[static_cast<size_t>(best)] / sizes[best];
  const int min_part = std::max(4, static_cast<int>(options.min_limb_pixels * area_scale));
  const int reach = std::max(1, static_cast<int>(std::lround(options.limb_gap_pixels * w / 320.0)));
  std::vector<uint8_t> near(n, 0), rows(n, 0);
  std::vector<int> column_count(static_cast<size_t>(w));
  Box person_box = boxes[static_cast<size_t>(best)];
  for (int pass = 0; pass < 2; ++pass) {
    // The person's mask dilated by `reach` pixels: a separable box, each pass a sliding count
    // (the columns' counts slide down the rows together, which reads the image in order). Only
    // within the person's box grown by `reach`: nothing farther can touch it.
    const int u0 = std::max(0, person_box.u0 - reach), u1 = std::min(w - 1, person_box.u1 + reach);
    const int v0 = std::max(0, person_box.v0 - reach), v1 = std::min(h - 1, person_box.v1 + reach);
    auto is_person = [&](size_t i) {
      return label[i] > 0 && person[static_cast<size_t>(label[i])] != 0 ? 1 : 0;
    };
    for (int v = v0; v <= v1; ++v) {
      const size_t row = static_cast<size_t>(v) * w;
      int count = 0;
      for (int u = u0; u < std::min(u0 + reach, w); ++u) count += is_person(row + u);
      for (int u = u0; u <= u1; ++u) {
        if (u + reach < w) count += is_person(row + u + reach);
        if (u - reach - 1 >= u0) count -= is_person(row + u - reach - 1);
        rows[row + u] = count > 0 ? 1 : 0;
      }
    }
    std::fill(column_count.begin(), column_count.end(), 0);
    for (int v = v0; v < std::min(v0 + reach, v1 + 1); ++v) {
      const uint8_t* row = &rows[static_cast<size_t>(v) * w];
      for (int u = u0; u <= u1; ++u) column_count[static_cast<size_t>(u)] += row[u];
    }
    std::vector<int> touching(sizes.size(), 0);
    for (int v = v0; v <= v1; ++v) {
      if (v + reach <= v1) {
        const uint8_t* entering = &rows[static_cast<size_t>(v + reach) * w];
        for (int u = u0; u <= u1; ++u) column_count[static_cast<size_t>(u)] += entering[u];
      }
      if (v - reach - 1 >= v0) {
        const uint8_t* leaving = &rows[static_cast<size_t>(v - reach - 1) * w];
        for (int u = u0; u <= u1; ++u) column_count[static_cast<size_t>(u)] -= leaving[u];
      }
      for (int u = u0; u <= u1; ++u) {
        const size_t i = static_cast<size_t>(v) * w + u;
        near[i] = column_count[static_cast<size_t>(u)] > 0 ? 1 : 0;
        if (label[i] > 0 && near[i] != 0) ++touching[static_cast<size_t>(label[i])];
      }
    }
    bool joined = false;
    for (size_t id = 1; id < sizes.size(); ++id) {
      if (person[id] != 0 || touching[id] == 0 || sizes[id] < min_part) continue;
      if (depth_sum[id] / sizes[id] < body_mm + options.limb_behind_m * 1000.0) {
        person[id] = 1;
        joined = true;
        const Box& b = boxes[id];
        person_box = {std::min(person_box.u0, b.u0), std::min(person_box.v0, b.v0),
                      std::max(person_box.u1, b.u1), std::max(person_box.v1, b.v1)};
      }
    }
    // A second pass finds only what touches a region the first one joined.
    if (!joined) break;
  }
  const int stride = std::max(1, options.cloud_stride);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const size_t i = static_cast<size_t>(v) * w + u;
      if (label[i] <= 0 || person[static_cast<size_t>(label[i])] == 0) continue;
      ++out.pixel_count;
      out.mask[i] = 1;
      if (u % stride == 0 && v % stride == 0) {
        out.cloud.push_back(unproject(u, v, image.depth_mm[i] / 1000.0).cast<float>());
      }
    }
  }
  return out;
}

}  // namespace vt::vision
