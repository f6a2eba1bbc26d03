// Hand annotations of real depth frames (eval/real-frames.csv): where a person's joints are, in a
// frame's own pixels, for the frames that come without ground truth (../shared/data/depth-real).
// The tracker's joints are scored against them in the image plane (ImagePlaneErrorM), since an
// annotator sees a joint's place on the picture, not its depth behind the skin.
#pragma once

#include <string>
#include <vector>

#include "base/result.h"
#include "vision/depth_image.h"
#include "vision/raw_depth_frame.h"

namespace vt::vision {

struct FrameAnnotation {
  std::string file;          // the frame's file name
  int person = 1;            // which person of the frame (>= 1)
  std::string joint;         // Kinect v2 name
  size_t tracker_joint = 0;  // its index in kDepthTrackerJoints
  double u = 0, v = 0;       // the file's pixels: column from the left, row from the top
  int line = 0;              // in the annotations file
};

// Reads `path`: `#` comments, the header `file,person,joint,u,v`, then one annotation a line.
// Errors name the file and line: a missing field, a number that is not one, a joint the tracker
// does not give. Whether a pixel lies on its frame is the caller's to check (it knows the size).
Result<std::vector<FrameAnnotation>> ReadFrameAnnotations(const std::string& path);

// The distance in the image plane, metres, between `point` (sensor frame, as the tracker gives
// it for `image`, read with `layout`) and the annotated pixel, at the depth of the surface seen
// there: the median reading within 7 px of it, or the point's own depth when there is none.
double ImagePlaneErrorM(const DepthImage& image, const RawDepthFrameLayout& layout,
                        const Eigen::Vector3d& point, const FrameAnnotation& annotation);

}  // namespace vt::vision
