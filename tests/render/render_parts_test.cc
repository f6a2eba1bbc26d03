// The renderer's GL-free parts: meshes, glyph atlases and text layout, PNG files and sinks, the
// KMS sink's failure without a device, back-end names, and the exercise and status scenes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "render/exercise_scene.h"
#include "render/frame_sink.h"
#include "render/gl_context.h"
#include "render/glyph_atlas.h"
#include "render/kms_sink.h"
#include "render/mesh_geometry.h"
#include "render/png_io.h"
#include "render/png_sink.h"
#include "render/status_scene.h"
#include "render_fixtures.h"

namespace vt::render {
namespace {

// The impostors' square covers [-1, 1]^2 exactly once: two triangles of area 2, indices in range.
TEST(UnitMeshes, SquareCoversTheUnitSquareOnce) {
  const UnitMesh square = UnitSquare();
  ASSERT_EQ(square.indices.size(), 6u);
  double area = 0.0;
  for (size_t t = 0; t < square.indices.size(); t += 3) {
    Eigen::Vector2d corner[3];
    for (int k = 0; k < 3; ++k) {
      const uint16_t i = square.indices[t + k];
      ASSERT_LT(i, square.vertices.size() / 4);
      corner[k] = Eigen::Vector2d(square.vertices[4 * i], square.vertices[4 * i + 1]);
      EXPECT_EQ(corner[k].cwiseAbs(), Eigen::Vector2d(1.0, 1.0));
    }
    const Eigen::Vector2d u = corner[1] - corner[0], v = corner[2] - corner[0];
    area += std::abs(u.x() * v.y() - u.y() * v.x()) / 2.0;
  }
  EXPECT_DOUBLE_EQ(area, 4.0);
}

TEST(UnitMeshes, TaperedCylinderHasSideAndTwoCaps) {
  const UnitMesh cylinder = UnitTaperedCylinder(10);
  // Two side rings of 11 and two caps of 1 + 11 vertices; 2 * 10 side and 2 * 10 cap triangles.
  EXPECT_EQ(cylinder.vertices.size() / 4, 2u * 11u + 2u * 12u);
  EXPECT_EQ(cylinder.indices.size() / 3, 40u);
}

TEST(GlyphAtlas, RasterisesDejaVuAtTheAskedLineHeight) {
  auto atlas = BuildGlyphAtlas(kDejaVuSans, 40);
  ASSERT_TRUE(atlas.ok()) << atlas.error().Message();
  EXPECT_EQ(atlas->line_height(), 40);
  EXPECT_GT(atlas->ascender(), 20);
  EXPECT_LT(atlas->ascender(), 40);
  EXPECT_EQ(atlas->glyph_count(), 0u) << "glyphs are added as texts need them";
  const std::vector<ShapedGlyph> a = atlas->Shape("A");
  ASSERT_EQ(a.size(), 1u);
  EXPECT_NE(a[0].glyph_id, 0u);
  const Glyph& glyph = atlas->Add(a[0].glyph_id);
  EXPECT_GT(glyph.width, 10);
  EXPECT_GT(a[0].x_advance, glyph.width / 2.0);
  EXPECT_EQ(atlas->coverage().size(), static_cast<size_t>(atlas->width()) * atlas->height());
  // A character the font lacks shapes to its .notdef glyph (0); the em dash, the narrow no-break
  // space and Latin Extended-A (beyond Latin-1) are in it.
  EXPECT_EQ(atlas->Shape("\xe4\xb8\xad")[0].glyph_id, 0u);
  for (const char* text : {"\xe2\x80\x94", "\xe2\x80\xaf", "\xc5\x91", "\xc5\x81"}) {
    EXPECT_NE(atlas->Shape(text)[0].glyph_id, 0u) << text;
  }
}

TEST(GlyphAtlas, GrowsAsGlyphsAreAddedAndKeepsThoseAlreadyThere) {
  auto atlas = BuildGlyphAtlas(kDejaVuSans, 30);
  ASSERT_TRUE(atlas.ok());
  std::vector<GlyphQuad> quads;
  LayoutText(*atlas, "A", 0, 0, TextDrawable::Align::kLeft, &quads);
  const Glyph a = atlas->Add(atlas->Shape("A")[0].glyph_id);
  auto pixels_of_a = [&] {
    std::vector<uint8_t> out;
    for (int row = 0; row < a.height; ++row) {
      const auto first = atlas->coverage().begin() + (a.y + row) * atlas->width() + a.x;
      out.insert(out.end(), first, first + a.width);
    }
    return out;
  };
  const std::vector<uint8_t> before = pixels_of_a();
  const int64_t generation = atlas->generation();
  const int height = atlas->height();
  LayoutText(*atlas, "A", 0, 0, TextDrawable::Align::kLeft, &quads);
  EXPECT_EQ(atlas->generation(), generation) << "nothing new to add";
  // Enough new glyphs to need more rows.
  LayoutText(*atlas,
             "BCDEFGHIJKLMNOPQRSTUVWXYZ bcdefghijklmnopqrstuvwxyz 0123456789 \xc3\xa4\xc3\xb6", 0,
             0, TextDrawable::Align::kLeft, &quads);
  EXPECT_GT(atlas->generation(), generation);
  EXPECT_GT(atlas->height(), height);
  EXPECT_EQ(pixels_of_a(), before);
  EXPECT_GT(*std::max_element(before.begin(), before.end()), 200);
}

TEST(GlyphAtlas, ShapingKernsPairsTheFontKerns) {
  // DejaVu Sans kerns "AV" and "To": shaped, the pair is narrower than its glyphs' advances.
  auto atlas = BuildGlyphAtlas(kDejaVuSans, 100);
  ASSERT_TRUE(atlas.ok());
  for (const char* pair : {"AV", "To"}) {
    const int together = TextWidth(*atlas, pair);
    const int apart =
        TextWidth(*atlas, std::string(1, pair[0])) + TextWidth(*atlas, std::string(1, pair[1]));
    EXPECT_LT(together, apart) << pair;
  }
}

TEST(GlyphAtlas, LayoutAlignsAndAdvances) {
  auto atlas = BuildGlyphAtlas(kDejaVuSansBold, 30);
  ASSERT_TRUE(atlas.ok());
  const int width = TextWidth(*atlas, "Well done!");
  EXPECT_GT(width, TextWidth(*atlas, "Well"));
  std::vector<GlyphQuad> left, centre;
  LayoutText(*atlas, "Well done!", 100, 10, TextDrawable::Align::kLeft, &left);
  LayoutText(*atlas, "Well done!", 100, 10, TextDrawable::Align::kCentre, &centre);
  ASSERT_EQ(left.size(), 9u);  // the space has no bitmap
  EXPECT_NEAR(left[0].x0 - centre[0].x0, width / 2.0, 1.0);
  for (const GlyphQuad& q : left) {
    EXPECT_GE(q.y0, 10.0f);
    EXPECT_LE(q.y1, 10.0f + 30.0f + 1.0f);
  }
  // UTF-8: "é" is one glyph, whether precomposed or as e + combining acute (HarfBuzz composes
  // it, or places the accent as a mark over the e).
  std::vector<GlyphQuad> accented;
  LayoutText(*atlas, "\xc3\xa9", 0, 0, TextDrawable::Align::kLeft, &accented);
  EXPECT_EQ(accented.size(), 1u);
  std::vector<GlyphQuad> combined;
  LayoutText(*atlas, "e\xcc\x81", 0, 0, TextDrawable::Align::kLeft, &combined);
  ASSERT_FALSE(combined.empty());
  EXPECT_LE(combined.size(), 2u);
  EXPECT_NEAR(TextWidth(*atlas, "e\xcc\x81"), TextWidth(*atlas, "\xc3\xa9"), 1);
}

TEST(GlyphAtlas, MissingFontNamesTheFileAndTheFreeTypeCall) {
  auto atlas = BuildGlyphAtlas("/nonexistent/font.ttf", 30);
  ASSERT_FALSE(atlas.ok());
  EXPECT_NE(atlas.error().Message().find("/nonexistent/font.ttf"), std::string::npos);
  EXPECT_NE(atlas.error().Message().find("FT_New_Face"), std::string::npos);
}

Image Checker(int w, int h) {
  Image image;
  image.Resize(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      uint8_t* p = image.Pixel(x, y);
      p[0] = static_cast<uint8_t>(x * 7);
      p[1] = static_cast<uint8_t>(y * 11);
      p[2] = static_cast<uint8_t>((x + y) % 2 ? 255 : 0);
      p[3] = 255;
    }
  }
  return image;
}

TEST(PngFiles, RoundTripIsExact) {
  const auto dir = test::TempDir("render_png_round_trip");
  const Image image = Checker(17, 9);
  const std::string path = (dir / "checker.png").string();
  ASSERT_TRUE(WritePng(image, path).ok());
  auto read = ReadPng(path);
  ASSERT_TRUE(read.ok()) << read.error().Message();
  EXPECT_EQ(read->width, 17);
  EXPECT_EQ(read->height, 9);
  EXPECT_EQ(read->rgba, image.rgba);
}

TEST(PngFiles, ErrorsNameTheFile) {
  auto missing = ReadPng("/nonexistent/frame.png");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().file, "/nonexistent/frame.png");
  const auto dir = test::TempDir("render_png_errors");
  const std::string not_png = (dir / "text.png").string();
  {
    std::FILE* f = std::fopen(not_png.c_str(), "w");
    std::fputs("hello", f);
    std::fclose(f);
  }
  auto bad = ReadPng(not_png);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().reason.find("not a readable PNG"), std::string::npos);
  EXPECT_FALSE(WritePng(Checker(4, 4), "/nonexistent/dir/out.png").ok());
  EXPECT_FALSE(WritePng(Image{}, (dir / "empty.png").string()).ok());
}

TEST(FrameSinks, PngSequenceNumbersItsFilesAndSnapshotOverwrites) {
  const auto dir = test::TempDir("render_png_sink");
  PngSink sequence = PngSink::Sequence(dir.string());
  EXPECT_EQ(sequence.name(), "png");
  EXPECT_EQ(sequence.PathFor(3), dir.string() + "/frame_00003.png");
  const Image image = Checker(8, 8);
  ASSERT_TRUE(sequence.Show(image, 0).ok());
  ASSERT_TRUE(sequence.Show(image, 1).ok());
  EXPECT_TRUE(std::filesystem::exists(dir / "frame_00000.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "frame_00001.png"));
  PngSink snapshot = PngSink::Snapshot((dir / "last.png").string());
  ASSERT_TRUE(snapshot.Show(image, 0).ok());
  ASSERT_TRUE(snapshot.Show(Checker(5, 3), 1).ok());
  EXPECT_EQ(ReadPng((dir / "last.png").string())->width, 5);
  NullSink none;
  ASSERT_TRUE(none.Show(image, 0).ok());
  EXPECT_EQ(none.frames(), 1);
  EXPECT_EQ(none.name(), "none");
}

TEST(FrameSinks, KmsWithoutADeviceFailsClearly) {
  KmsOptions options;
  options.device = "/nonexistent/dri/card0";
  auto sink = KmsSink::TryOpen(options);
  ASSERT_FALSE(sink.ok());
  EXPECT_NE(sink.error().Message().find("/nonexistent/dri/card0"), std::string::npos);
  EXPECT_NE(sink.error().Message().find("cannot open the DRM device"), std::string::npos);
  EXPECT_THROW(KmsSink::Open(options), std::runtime_error);
  if (!std::filesystem::exists("/dev/dri")) {
    auto scanned = KmsSink::TryOpen();
    ASSERT_FALSE(scanned.ok());
    EXPECT_NE(scanned.error().Message().find("no usable DRM device"), std::string::npos)
        << scanned.error().Message();
  }
}

TEST(GlBackends, NamesRoundTripAndUnknownNamesAreRejected) {
  for (GlBackend backend :
       {GlBackend::kAuto, GlBackend::kEglDevice, GlBackend::kEglSurfaceless, GlBackend::kOsMesa}) {
    auto parsed = ParseGlBackend(GlBackendName(backend));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, backend);
  }
  auto bad = ParseGlBackend("vulkan");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().reason.find("'vulkan'"), std::string::npos);
}

TEST(ExerciseScene, ShowsBothFiguresArrowHighlightAndText) {
  using namespace test_fixtures;
  const ExerciseTick tick = MakeTick(kApexFrame, 20, true);
  const Scene scene = BuildExerciseScene(FrameOf(tick, true, FigureLayout::kSideBySide));
  ASSERT_EQ(scene.figures.size(), 2u);
  EXPECT_FLOAT_EQ(scene.figures[0].colour.b, kTherapistBlue.b);
  EXPECT_FLOAT_EQ(scene.figures[1].colour.r, kPatientRed.r);
  ASSERT_EQ(scene.arrows.size(), 1u);
  EXPECT_NEAR(scene.arrows[0].length_m, 0.25, 1e-12);
  EXPECT_TRUE(test::Near(scene.arrows[0].direction, Eigen::Vector3d::UnitY(), 1e-12));
  ASSERT_EQ(scene.highlights.size(), 1u);
  ASSERT_EQ(scene.texts.size(), 4u);
  EXPECT_EQ(scene.texts[0].text, "Raise your arm higher");
  EXPECT_EQ(scene.texts[1].text, "Repetition 3 of 10");
  // The floor is under the lowest joint sphere of both figures.
  EXPECT_NEAR(scene.floor_height_m, FiguresBounds(scene.figures).min().y(), 1e-12);
  // Both figures are on screen.
  for (const FigureDrawable& figure : scene.figures) {
    for (const Eigen::Vector3d& joint : figure.joints) {
      const Eigen::Vector2d s = scene.camera.ProjectToScreen(joint);
      EXPECT_GT(s.x(), 0.0);
      EXPECT_LT(s.x(), 1.0);
      EXPECT_GT(s.y(), 0.0);
      EXPECT_LT(s.y(), 1.0);
    }
  }
}

TEST(ExerciseScene, ArrowLengthIsClampedAndUntrackedPatientIsLeftOut) {
  using namespace test_fixtures;
  ExerciseTick tick = MakeTick(kApexFrame, 20, true);
  ExerciseFrame frame = FrameOf(tick, true, FigureLayout::kSideBySide);
  frame.arrow->magnitude_m = 5.0;
  EXPECT_DOUBLE_EQ(BuildExerciseScene(frame).arrows[0].length_m, kMaxArrowLengthM);
  frame.arrow->magnitude_m = 0.0;
  EXPECT_DOUBLE_EQ(BuildExerciseScene(frame).arrows[0].length_m, kMinArrowLengthM);
  std::fill(tick.tracked.begin(), tick.tracked.end(), 0);
  const Scene alone = BuildExerciseScene(frame);
  EXPECT_EQ(alone.figures.size(), 1u);
  EXPECT_TRUE(alone.arrows.empty());       // the arrow belongs to the patient's joint
  EXPECT_EQ(alone.highlights.size(), 1u);  // shown on the therapist instead
}

TEST(StatusScene, EachScreenHasItsTitleAndWellDoneShowsTheScore) {
  const Scene start = BuildStatusScene(StatusScreen::kPressStart, {"Title", "Hint", "ignored"});
  ASSERT_EQ(start.texts.size(), 2u);
  EXPECT_EQ(start.texts[0].text, "Title");
  EXPECT_EQ(start.texts[1].text, "Hint");
  const Scene done = BuildStatusScene(StatusScreen::kWellDone, {"Well done!", "Hint", "Score 87"});
  ASSERT_EQ(done.texts.size(), 3u);
  EXPECT_EQ(done.texts[1].text, "Score 87");
  EXPECT_GE(done.texts[0].height, 0.1);  // large type for 2 m
  EXPECT_TRUE(done.figures.empty());
}

}  // namespace
}  // namespace vt::render
