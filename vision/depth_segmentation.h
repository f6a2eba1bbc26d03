// Person segmentation in a depth frame: the pixels of the one person in front of the sensor,
// without the floor, the walls and other objects. First step of the depth tracker.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <vector>

#include "vision/depth_image.h"

namespace vt::vision {

struct SegmentationOptions {
  // Depth range a person may stand in, metres (the sensor's reliable range, and short of the
  // room's back wall).
  double min_depth_m = 0.5;
  double max_depth_m = 3.3;
  // Neighbouring pixels belong to the same surface when their depths differ by less than this
  // (metres); a person's silhouette jumps by far more against the background.
  double connect_jump_m = 0.06;
  // Points closer than this to the fitted floor plane (metres) are floor.
  double floor_margin_m = 0.04;
  // A region smaller than this (pixels at 320x240; scaled with the image area) is not a person.
  int min_person_pixels = 800;
  // Smaller regions that touch the person across at most limb_gap_pixels (at 320x240; scaled
  // with the width) and lie no more than limb_behind_m behind the person's mean depth are the
  // person's limbs, cut off by depth edges; they join from min_limb_pixels (at 320x240, scaled
  // with the area).
  int limb_gap_pixels = 3;
  double limb_behind_m = 0.15;
  int min_limb_pixels = 8;
  // Every `stride`-th pixel in each direction goes into the point cloud (1 = all).
  int cloud_stride = 2;
};

// The floor, as n . p = d (n unit, pointing up; metres), when one was found.
struct FloorPlane {
  bool found = false;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitY();
  double offset_m = 0.0;
};

struct PersonSegment {
  bool found = false;
  // 1 where the pixel belongs to the person (width * height entries).
  std::vector<uint8_t> mask;
  int pixel_count = 0;
  // The person's points, metres, sensor frame (every cloud_stride-th masked pixel).
  std::vector<Eigen::Vector3f> cloud;
  FloorPlane floor;
};

// Finds the floor by RANSAC over the lower third of the image: the plane with the most inliers
// (2 cm) whose normal is within 30 degrees of up, that lies at least 0.3 m below the sensor, and
// under which little of the sample lies (forearms held level are a plane with the legs and the
// real floor under them). Deterministic (a fixed-seed sampler).
FloorPlane FindFloor(const DepthImage& image);

// How much of a person a candidate region holds, from a sample of its pixels (indices v * width
// + u, every kRegionSampleStride-th pixel in each direction): the tracker's body-part
// classifier answers it. Higher is more; 0 or less, none.
using PersonRegionScore = std::function<double(const std::vector<int>& sample)>;
inline constexpr int kRegionSampleStride = 4;

// Segments the person: depth range, floor removal (FindFloor), then 4-connected regions of
// smooth depth; the person is the region of at least min_person_pixels with the best `score`,
// or without one (or when no region scores above 0) the largest, ties to the one nearer the
// image centre; with the limb regions that touch it (SegmentationOptions).
PersonSegment SegmentPerson(const DepthImage& image, const SegmentationOptions& options = {},
                            const PersonRegionScore& score = {});

}  // namespace vt::vision
