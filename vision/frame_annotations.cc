#include "vision/frame_annotations.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>

#include "base/split.h"
#include "vision/depth_tracker.h"

namespace vt::vision {
namespace {

bool ParseNumber(std::string_view text, double* out) {
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, *out);
  return ec == std::errc() && ptr == end && std::isfinite(*out);
}

}  // namespace

Result<std::vector<FrameAnnotation>> ReadFrameAnnotations(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Error{path, 0, "cannot open"};
  std::vector<FrameAnnotation> out;
  bool header = false;
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      if (line != "file,person,joint,u,v") {
        return Error{path, number, "expected the header file,person,joint,u,v"};
      }
      header = true;
      continue;
    }
    const std::vector<std::string_view> f = SplitFields(line);
    if (f.size() != 5) {
      return Error{path, number, "expected 5 fields, found " + std::to_string(f.size())};
    }
    FrameAnnotation a;
    a.file = std::string(f[0]);
    a.joint = std::string(f[2]);
    a.line = number;
    double person = 0;
    if (a.file.empty()) return Error{path, number, "no file name"};
    if (!ParseNumber(f[1], &person) || person < 1 || person != std::floor(person)) {
      return Error{path, number,
                   "person must be a whole number from 1, got \"" + std::string(f[1]) + "\""};
    }
    a.person = static_cast<int>(person);
    const auto joint = std::find(kDepthTrackerJoints.begin(), kDepthTrackerJoints.end(), a.joint);
    if (joint == kDepthTrackerJoints.end()) {
      return Error{path, number, "\"" + a.joint + "\" is not a joint the tracker gives"};
    }
    a.tracker_joint = static_cast<size_t>(joint - kDepthTrackerJoints.begin());
    if (!ParseNumber(f[3], &a.u) || !ParseNumber(f[4], &a.v) || a.u < 0 || a.v < 0) {
      return Error{path, number, "u and v must be pixels (numbers >= 0)"};
    }
    out.push_back(std::move(a));
  }
  if (!header) return Error{path, 0, "no header line"};
  return out;
}

double ImagePlaneErrorM(const DepthImage& image, const RawDepthFrameLayout& layout,
                        const Eigen::Vector3d& point, const FrameAnnotation& annotation) {
  constexpr int kWindowPx = 7;
  const Eigen::Vector2d projected = image.intrinsics.Project(point);
  // Back into the file's columns (ReadRawDepthFrame flips a true camera view).
  const double file_u = layout.mirrored ? projected.x() : layout.width - 1 - projected.x();
  const double distance_px = std::hypot(file_u - annotation.u, projected.y() - annotation.v);
  std::vector<uint16_t> around;
  const int cu = ImageColumnOfFileColumn(layout, static_cast<int>(std::lround(annotation.u)));
  const int cv = static_cast<int>(std::lround(annotation.v));
  for (int v = cv - kWindowPx; v <= cv + kWindowPx; ++v) {
    for (int u = cu - kWindowPx; u <= cu + kWindowPx; ++u) {
      if (u < 0 || v < 0 || u >= image.width() || v >= image.height()) continue;
      if (image.at(u, v) != 0) around.push_back(image.at(u, v));
    }
  }
  double z = point.z();
  if (!around.empty()) {
    std::nth_element(around.begin(), around.begin() + around.size() / 2, around.end());
    z = around[around.size() / 2] / 1000.0;
  }
  return distance_px * z / layout.fx;
}

}  // namespace vt::vision
