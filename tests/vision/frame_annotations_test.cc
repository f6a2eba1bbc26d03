// Real depth frames read from bare uint16 files (vision/raw_depth_frame.h) and their hand
// annotations (vision/frame_annotations.h).
#include "vision/frame_annotations.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "test_paths.h"
#include "test_support.h"
#include "vision/depth_tracker.h"

namespace vt::vision {
namespace {

std::string WriteRaw(const std::string& name, int width, int height, uint16_t value,
                     int marked_u = -1, int marked_v = -1) {
  const std::string path = (vt::test::TempDir("raw_depth_frame") / name).string();
  std::ofstream out(path, std::ios::binary);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const uint16_t mm = u == marked_u && v == marked_v ? 4321 : value;
      const char bytes[2] = {static_cast<char>(mm & 0xff), static_cast<char>(mm >> 8)};
      out.write(bytes, 2);
    }
  }
  return path;
}

TEST(RawDepthFrame, ATrueCameraViewIsFlippedIntoTheMirroredImage) {
  RawDepthFrameLayout layout;
  layout.width = 8;
  layout.height = 4;
  layout.fx = layout.fy = 10.0;
  const std::string path = WriteRaw("flip.raw", 8, 4, 1000, 1, 2);
  auto image = ReadRawDepthFrame(path, layout);
  ASSERT_TRUE(image) << image.error().Message();
  EXPECT_EQ(image->at(6, 2), 4321);  // file column 1 is image column 8 - 1 - 1
  EXPECT_EQ(image->at(1, 2), 1000);
  EXPECT_NEAR(image->intrinsics.hfov_rad, 2.0 * std::atan(0.4), 1e-12);
  layout.mirrored = true;
  image = ReadRawDepthFrame(path, layout);
  ASSERT_TRUE(image);
  EXPECT_EQ(image->at(1, 2), 4321);
}

TEST(RawDepthFrame, AFileOfTheWrongSizeIsRefusedByName) {
  RawDepthFrameLayout layout;
  const std::string path = WriteRaw("small.raw", 10, 10, 1000);
  auto image = ReadRawDepthFrame(path, layout);
  ASSERT_FALSE(image);
  EXPECT_NE(image.error().Message().find("small.raw"), std::string::npos);
  EXPECT_NE(image.error().Message().find("640x480"), std::string::npos);
  EXPECT_FALSE(ReadRawDepthFrame(path + ".none", layout));
}

TEST(FrameAnnotations, TheShippedAnnotationsReadAndLieOnTheirFrames) {
  auto annotations = ReadFrameAnnotations(vt::test::ConfigDir() + "/../eval/real-frames.csv");
  ASSERT_TRUE(annotations) << annotations.error().Message();
  EXPECT_GE(annotations->size(), 50u);
  for (const FrameAnnotation& a : *annotations) {
    EXPECT_LT(a.u, 640) << a.line;
    EXPECT_LT(a.v, 480) << a.line;
    EXPECT_EQ(kDepthTrackerJoints[a.tracker_joint], a.joint) << a.line;
    std::ifstream frame(vt::test::SharedDataDir() + "/depth-real/" + a.file);
    EXPECT_TRUE(frame.good()) << a.file;
  }
}

TEST(FrameAnnotations, ABadLineIsNamed) {
  const auto dir = vt::test::TempDir("frame_annotations");
  auto write = [&](const std::string& text) {
    const std::string path = (dir / "a.csv").string();
    std::ofstream(path) << text;
    return ReadFrameAnnotations(path);
  };
  EXPECT_TRUE(write("file,person,joint,u,v\nf.raw,1,Head,1,2\n"));
  auto bad = write("# c\nfile,person,joint,u,v\nf.raw,1,Head,1\n");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().line, 3);
  EXPECT_FALSE(write("file,person,joint,u,v\nf.raw,0,Head,1,2\n"));
  EXPECT_FALSE(write("file,person,joint,u,v\nf.raw,1,Head,x,2\n"));
  EXPECT_FALSE(write("file,person,joint,u,v\nf.raw,1,Toe,1,2\n"));
  EXPECT_FALSE(write("f.raw,1,Head,1,2\n"));
  EXPECT_FALSE(write(""));
}

TEST(FrameAnnotations, TheErrorIsInTheImagePlaneAtTheSurfaceDepth) {
  RawDepthFrameLayout layout;
  layout.width = 64;
  layout.height = 48;
  layout.fx = layout.fy = 50.0;
  auto image = ReadRawDepthFrame(WriteRaw("plane.raw", 64, 48, 2000), layout);
  ASSERT_TRUE(image);
  FrameAnnotation a;
  a.u = 20;
  a.v = 24;
  // A point seen 10 px to the right in the file, at any depth: 10 px at the surface's 2 m.
  const int image_u = ImageColumnOfFileColumn(layout, 30);
  const Eigen::Vector3d point = image->intrinsics.Unproject(image_u, 24, 1.7);
  EXPECT_NEAR(ImagePlaneErrorM(*image, layout, point, a), 10.0 * 2.0 / 50.0, 0.02);
  // No surface around the annotated pixel: the point's own depth.
  DepthImage empty = DepthImage::Empty(image->intrinsics);
  EXPECT_NEAR(ImagePlaneErrorM(empty, layout, point, a), 10.0 * 1.7 / 50.0, 0.02);
}

}  // namespace
}  // namespace vt::vision
