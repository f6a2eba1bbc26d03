// The part forest (vision/part_forest.h) and its file (vision/part_forest_file.h), on synthetic
// scenes of discs and squares before a wall (part_forest_scenes.h), whose classes (which shape,
// which half of a disc) only the geometry around a pixel tells apart.
#include "vision/part_forest.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "part_forest_scenes.h"
#include "test_support.h"
#include "vision/part_forest_file.h"
#include "vision/part_forest_probe.h"

namespace vt::vision {
namespace {

using test::kShapeClassCount;

// Small enough to train in a fraction of a second on 160x120 scenes.
PartForestOptions SmallOptions() {
  PartForestOptions options;
  options.class_count = kShapeClassCount;
  options.trees = 3;
  options.max_depth = 14;
  options.min_samples_split = 10;
  options.pixels_per_image = 500;
  options.candidate_features = 80;
  options.max_offset_m = 0.35;
  options.seed = 7;
  return options;
}

const std::vector<PartTrainingImage>& TrainingScenes() {
  static const auto* scenes = new std::vector<PartTrainingImage>(test::ShapeScenes(40, 11, 160));
  return *scenes;
}

// Scenes no training saw.
const std::vector<PartTrainingImage>& HeldOutScenes() {
  static const auto* scenes = new std::vector<PartTrainingImage>(test::ShapeScenes(12, 12, 160));
  return *scenes;
}

const PartForest& TinyForest();

const PartForest& ShapeForest() {
  static const auto* forest = new PartForest(*PartForest::Train(TrainingScenes(), SmallOptions()));
  return *forest;
}

int ArgMax(const float* posterior, int count) {
  return static_cast<int>(std::max_element(posterior, posterior + count) - posterior);
}

// Over the labelled pixels of `images`: the share classified right, and per class the share of
// its pixels classified as it (recall).
struct Scores {
  double accuracy = 0.0;
  std::vector<double> recall;
};

Scores Evaluate(const PartForest& forest, const std::vector<PartTrainingImage>& images) {
  const int classes = forest.class_count();
  std::vector<double> right(static_cast<size_t>(classes), 0.0);
  std::vector<double> total(static_cast<size_t>(classes), 0.0);
  std::vector<float> posteriors;
  for (const PartTrainingImage& image : images) {
    std::vector<int> pixels;
    for (size_t i = 0; i < image.labels.size(); ++i) {
      if (image.labels[i] != kUnlabelledPixel) pixels.push_back(static_cast<int>(i));
    }
    forest.ClassifyPixels(image.depth, pixels, &posteriors);
    for (size_t i = 0; i < pixels.size(); ++i) {
      const uint8_t label = image.labels[static_cast<size_t>(pixels[i])];
      total[label] += 1.0;
      right[label] += ArgMax(&posteriors[i * static_cast<size_t>(classes)], classes) == label;
    }
  }
  Scores scores;
  double all_right = 0.0;
  double all = 0.0;
  for (int c = 0; c < classes; ++c) {
    all_right += right[static_cast<size_t>(c)];
    all += total[static_cast<size_t>(c)];
    scores.recall.push_back(total[static_cast<size_t>(c)] > 0.0
                                ? right[static_cast<size_t>(c)] / total[static_cast<size_t>(c)]
                                : 0.0);
  }
  scores.accuracy = all_right / all;
  return scores;
}

TEST(PartForest, RefusesBadOptionsAndImages) {
  const std::vector<PartTrainingImage> images(TrainingScenes().begin(),
                                              TrainingScenes().begin() + 2);
  auto refused = [&](const PartForestOptions& options, const std::string& words) {
    auto forest = PartForest::Train(images, options);
    if (forest.ok()) return ::testing::AssertionFailure() << "accepted";
    if (forest.error().reason.find(words) == std::string::npos) {
      return ::testing::AssertionFailure() << forest.error().Message();
    }
    return ::testing::AssertionSuccess();
  };
  PartForestOptions options = SmallOptions();
  options.class_count = 1;
  EXPECT_TRUE(refused(options, "class_count 1 is outside 2..64"));
  options.class_count = 65;
  EXPECT_TRUE(refused(options, "class_count 65"));
  options = SmallOptions();
  options.trees = 0;
  EXPECT_TRUE(refused(options, "trees 0"));
  options = SmallOptions();
  options.max_depth = -1;
  EXPECT_TRUE(refused(options, "max_depth -1"));
  options = SmallOptions();
  options.min_samples_split = 1;
  EXPECT_TRUE(refused(options, "min_samples_split 1"));
  options = SmallOptions();
  options.candidate_thresholds = 65;
  EXPECT_TRUE(refused(options, "candidate_thresholds 65"));
  options = SmallOptions();
  options.max_offset_m = 0.0;
  EXPECT_TRUE(refused(options, "max_offset_m 0"));
  options = SmallOptions();
  options.unary_share = 1.5;
  EXPECT_TRUE(refused(options, "unary_share 1.5"));
  options = SmallOptions();
  options.threads = 0;
  EXPECT_TRUE(refused(options, "threads 0"));
  // A label that is no class (the wall's label is 0..3 here, so 3 classes are too few).
  options = SmallOptions();
  options.class_count = 3;
  EXPECT_TRUE(refused(options, "image 0: pixel"));

  std::vector<PartTrainingImage> bad = images;
  bad[1].labels.pop_back();
  EXPECT_FALSE(PartForest::Train(bad, SmallOptions()).ok());
  bad = images;
  for (auto& image : bad) std::fill(image.labels.begin(), image.labels.end(), kUnlabelledPixel);
  auto unlabelled = PartForest::Train(bad, SmallOptions());
  ASSERT_FALSE(unlabelled.ok());
  EXPECT_NE(unlabelled.error().reason.find("no labelled pixel"), std::string::npos);
  EXPECT_FALSE(PartForest::Train({}, SmallOptions()).ok());
}

// The mean of the classes' recalls (the wall, the larger class by far, does not dominate it).
double MeanRecall(const Scores& scores) {
  double sum = 0.0;
  for (const double recall : scores.recall) sum += recall;
  return sum / static_cast<double>(scores.recall.size());
}

TEST(PartForest, LearnsShapesFromTheirSurroundings) {
  const PartForest& forest = ShapeForest();
  EXPECT_EQ(forest.tree_count(), 3);
  EXPECT_EQ(forest.class_count(), kShapeClassCount);
  EXPECT_LE(forest.depth(), 14);
  const Scores held_out = Evaluate(forest, HeldOutScenes());
  EXPECT_GT(held_out.accuracy, 0.95);
  EXPECT_GT(MeanRecall(held_out), 0.85);
  // Squares and discs differ only at the corners: the hardest (0.7 measured).
  for (int c = 0; c < kShapeClassCount; ++c) {
    EXPECT_GT(held_out.recall[static_cast<size_t>(c)], 0.65) << "class " << c;
  }

  // One split cannot tell four classes apart from their surroundings.
  PartForestOptions stump = SmallOptions();
  stump.max_depth = 1;
  auto shallow = PartForest::Train(TrainingScenes(), stump);
  ASSERT_TRUE(shallow.ok());
  EXPECT_EQ(shallow->depth(), 1);
  EXPECT_LT(MeanRecall(Evaluate(*shallow, HeldOutScenes())), MeanRecall(held_out) - 0.25);
}

// A torso (square) with a hand (small disc) resting just in front of it, on noisy depth: the hand
// is about 2 % of the labelled pixels (the wall is not labelled), and near its rim its depth
// steps are within the noise, so the leaves there mix hand and torso samples.
std::vector<PartTrainingImage> HandScenes(int count, uint32_t seed, double noise_mm = 12.0) {
  std::mt19937 rng(seed);
  std::vector<PartTrainingImage> images;
  for (int i = 0; i < count; ++i) {
    test::ShapeScene scene;
    scene.wall_label = kUnlabelledPixel;
    scene.noise_mm = noise_mm;
    scene.noise_seed = seed * 1000 + static_cast<uint32_t>(i);
    test::SceneShape torso;
    torso.disc = false;
    torso.z_m = UniformDraw(&rng, 1.8, 2.6);
    torso.size_m = UniformDraw(&rng, 0.25, 0.32);
    torso.x_m = UniformDraw(&rng, -0.2, 0.2) * torso.z_m;
    torso.y_m = UniformDraw(&rng, -0.15, 0.15) * torso.z_m;
    torso.label_left = torso.label_right = 0;
    test::SceneShape hand;
    hand.size_m = UniformDraw(&rng, 0.045, 0.055);
    hand.z_m = torso.z_m - UniformDraw(&rng, 0.02, 0.04);
    hand.x_m = torso.x_m + UniformDraw(&rng, -0.6, 0.6) * torso.size_m;
    hand.y_m = torso.y_m + UniformDraw(&rng, -0.6, 0.6) * torso.size_m;
    hand.label_left = hand.label_right = 1;
    scene.shapes = {torso, hand};
    images.push_back(test::RenderShapeScene(scene, test::SceneIntrinsics(160)));
  }
  return images;
}

TEST(PartForest, BalancedSamplingLearnsARareClass) {
  const std::vector<PartTrainingImage> training = HandScenes(30, 3);
  const std::vector<PartTrainingImage> held_out = HandScenes(10, 4);
  size_t hand = 0;
  size_t labelled = 0;
  for (const auto& image : training) {
    hand += static_cast<size_t>(std::count(image.labels.begin(), image.labels.end(), 1));
    labelled +=
        image.labels.size() -
        static_cast<size_t>(std::count(image.labels.begin(), image.labels.end(), kUnlabelledPixel));
  }
  const double share = static_cast<double>(hand) / static_cast<double>(labelled);
  EXPECT_GT(share, 0.01);
  EXPECT_LT(share, 0.03);

  PartForestOptions options = SmallOptions();
  options.class_count = 2;
  // With 100 pixels an image the hand gives about a quarter of the samples balanced, 2 % not.
  options.pixels_per_image = 100;
  auto balanced = PartForest::Train(training, options);
  options.balance_classes = false;
  auto uniform = PartForest::Train(training, options);
  ASSERT_TRUE(balanced.ok() && uniform.ok());
  const double balanced_recall = Evaluate(*balanced, held_out).recall[1];
  const double uniform_recall = Evaluate(*uniform, held_out).recall[1];
  // Measured 0.94 and 0.71 (seeds 8 and 9: 0.91 and 0.75, 0.90 and 0.60).
  EXPECT_GT(balanced_recall, 0.85);
  EXPECT_LT(uniform_recall, balanced_recall - 0.12);
}

TEST(PartForest, SameSeedSameBytesWhateverTheThreads) {
  const std::vector<PartTrainingImage> images(TrainingScenes().begin(),
                                              TrainingScenes().begin() + 16);
  auto train = [&](int threads, uint32_t seed) {
    PartForestOptions options = SmallOptions();
    options.threads = threads;
    options.seed = seed;
    auto forest = PartForest::Train(images, options);
    EXPECT_TRUE(forest.ok());
    return forest.ok() ? forest->Serialize() : std::vector<uint8_t>{};
  };
  const std::vector<uint8_t> one = train(1, 7);
  EXPECT_TRUE(train(3, 7) == one);
  EXPECT_TRUE(train(2, 7) == one);
  EXPECT_FALSE(train(1, 8) == one);
}

TEST(PartForest, ClassifiesAlikeAtEveryResolution) {
  // Trained at 320x240, classifying one scene at 320x240 and 640x480: the probes' offsets are
  // metres, so they land on the same surfaces at both sizes. Compared on the shapes' pixels (the
  // wall agrees whatever the probes do): 95 % agree (offsets taken as 320x240 pixels at both
  // sizes: 21 %).
  PartForestOptions options = SmallOptions();
  options.pixels_per_image = 1000;
  auto forest = PartForest::Train(test::ShapeScenes(16, 21, 320), options);
  ASSERT_TRUE(forest.ok());
  std::mt19937 rng(22);
  int agree = 0;
  int compared = 0;
  int right_small = 0;
  int right_large = 0;
  std::vector<float> small(kShapeClassCount);
  std::vector<float> large(kShapeClassCount);
  for (int scene_index = 0; scene_index < 4; ++scene_index) {
    const test::ShapeScene scene = test::RandomShapeScene(&rng);
    const PartTrainingImage at320 = test::RenderShapeScene(scene, test::SceneIntrinsics(320));
    const PartTrainingImage at640 = test::RenderShapeScene(scene, test::SceneIntrinsics(640));
    for (int v = 0; v < 240; ++v) {
      for (int u = 0; u < 320; ++u) {
        const uint8_t label = at320.labels[static_cast<size_t>(v * 320 + u)];
        if (label == test::kWallClass) continue;
        forest->Classify(at320.depth, u, v, small.data());
        // The 640 pixel whose centre is nearest this one's (a quarter of a 320 pixel away).
        forest->Classify(at640.depth, 2 * u, 2 * v, large.data());
        const int a = ArgMax(small.data(), kShapeClassCount);
        const int b = ArgMax(large.data(), kShapeClassCount);
        agree += a == b;
        right_small += a == label;
        right_large += b == at640.labels[static_cast<size_t>(2 * v * 640 + 2 * u)];
        ++compared;
      }
    }
  }
  ASSERT_GT(compared, 5000);
  EXPECT_GT(agree, 0.9 * compared) << agree << " of " << compared;
  // Right at both sizes, so the agreement is not on something trivial (0.74 measured).
  EXPECT_GT(right_small, 0.65 * compared) << right_small << " of " << compared;
  EXPECT_GT(right_large, 0.65 * compared) << right_large << " of " << compared;
}

TEST(PartForest, ClassifyAndClassifyPixelsAgree) {
  const PartForest& forest = ShapeForest();
  const PartTrainingImage& image = HeldOutScenes()[0];
  std::vector<int> pixels;
  for (int i = 0; i < static_cast<int>(image.labels.size()); i += 3) pixels.push_back(i);
  pixels.push_back(-1);
  pixels.push_back(static_cast<int>(image.labels.size()));
  std::vector<float> all;
  forest.ClassifyPixels(image.depth, pixels, &all);
  ASSERT_EQ(all.size(), pixels.size() * kShapeClassCount);
  std::vector<float> one(kShapeClassCount);
  for (size_t i = 0; i + 2 < pixels.size(); ++i) {
    forest.Classify(image.depth, pixels[i] % 160, pixels[i] / 160, one.data());
    ASSERT_EQ(std::memcmp(one.data(), &all[i * kShapeClassCount], sizeof(float) * one.size()), 0)
        << "pixel " << pixels[i];
    float sum = 0.0f;
    for (const float p : one) sum += p;
    ASSERT_NEAR(sum, 1.0f, 1e-5f);
  }
  // Off the image: zeros.
  for (size_t i = pixels.size() - 2; i < pixels.size(); ++i) {
    for (int c = 0; c < kShapeClassCount; ++c) EXPECT_EQ(all[i * kShapeClassCount + c], 0.0f);
  }
  forest.Classify(image.depth, 160, 0, one.data());
  for (const float p : one) EXPECT_EQ(p, 0.0f);
}

TEST(PartForest, ClassifyPixelsMatchesClassifyOnAnyImage) {
  // Random readings (holes, far ones) on images of odd sizes, whose last pixel the eight-at-a-time
  // walk (part_forest_avx2.cc, where the processor has AVX2) must read apart from the others.
  std::mt19937 rng(9);
  for (const auto& [width, height] : {std::pair{9, 7}, std::pair{31, 17}, std::pair{1, 1}}) {
    DepthIntrinsics intrinsics;
    intrinsics.width = width;
    intrinsics.height = height;
    DepthImage image = DepthImage::Empty(intrinsics);
    for (uint16_t& mm : image.depth_mm) {
      const size_t kind = PickIndex(&rng, 4);
      mm = kind == 0 ? 0 : static_cast<uint16_t>(kind == 1 ? rng() : 500 + PickIndex(&rng, 3000));
    }
    image.depth_mm.front() = 1200;
    image.depth_mm.back() = 1500;  // Not a hole nor far: what is read there matters.
    std::vector<int> pixels(image.depth_mm.size());
    for (size_t i = 0; i < pixels.size(); ++i) pixels[i] = static_cast<int>(i);
    for (const PartForest* forest : {&ShapeForest(), &TinyForest()}) {
      std::vector<float> all;
      forest->ClassifyPixels(image, pixels, &all);
      std::vector<float> one(kShapeClassCount);
      for (size_t i = 0; i < pixels.size(); ++i) {
        forest->Classify(image, pixels[i] % width, pixels[i] / width, one.data());
        ASSERT_EQ(std::memcmp(one.data(), &all[i * one.size()], sizeof(float) * one.size()), 0)
            << width << "x" << height << " pixel " << i;
      }
    }
  }
}

TEST(PartForest, EveryWalkReachesTheSameLeaves) {
  // ClassifyPixels takes the AVX2 walk where it can; the portable one (lanes) serves the other
  // processors, so it is checked here directly, against a plain walk of one pixel at a time.
  using part_forest_internal::ProbeImage;
  using part_forest_internal::ProbeOrigin;
  const PartTrainingImage& scene = HeldOutScenes()[2];
  const ProbeImage image = ProbeImage::Of(scene.depth);
  std::vector<ProbeOrigin> origins;
  for (int i = 0; i < static_cast<int>(scene.labels.size()); i += 7) {
    origins.push_back(ProbeOrigin::At(image, i % 160, i / 160));
  }
  const uint32_t count = static_cast<uint32_t>(origins.size());
  for (const PartForestTree& tree : ShapeForest().trees()) {
    std::vector<uint32_t> plain(count);
    for (uint32_t p = 0; p < count; ++p) {
      int32_t node = 0;
      while (node >= 0) {
        const PartForestSplit& split = tree.splits[static_cast<size_t>(node)];
        node = part_forest_internal::Response(
                   image, origins[p], part_forest_internal::Offsets(split)) < split.threshold_mm
                   ? split.left
                   : split.right;
      }
      plain[p] = ~static_cast<uint32_t>(node);
    }
    std::vector<uint32_t> lanes(count);
    part_forest_internal::WalkLeaves(image, tree.splits.data(), origins.data(), count,
                                     lanes.data());
    EXPECT_TRUE(lanes == plain);
    std::vector<uint32_t> avx2(count);
    if (part_forest_internal::WalkLeavesAvx2(image, tree.splits.data(), tree.splits.size(),
                                             origins.data(), count, avx2.data())) {
      EXPECT_TRUE(avx2 == plain);
    }
  }
}

TEST(PartForest, HolesReadAsBackground) {
  // A hole beside a pixel reads as the background constant, like a probe off the image: a scene
  // with the wall removed (holes) classifies like one with the wall at the constant's depth.
  std::mt19937 rng(5);
  test::ShapeScene scene = test::RandomShapeScene(&rng);
  scene.wall_z_m = kPartBackgroundDepthMm / 1000.0;
  const PartTrainingImage far = test::RenderShapeScene(scene, test::SceneIntrinsics(160));
  DepthImage holes = far.depth;
  for (uint16_t& mm : holes.depth_mm) {
    if (mm == kPartBackgroundDepthMm) mm = 0;
  }
  std::vector<int> pixels(far.labels.size());
  for (size_t i = 0; i < pixels.size(); ++i) pixels[i] = static_cast<int>(i);
  std::vector<float> a;
  std::vector<float> b;
  ShapeForest().ClassifyPixels(far.depth, pixels, &a);
  ShapeForest().ClassifyPixels(holes, pixels, &b);
  EXPECT_TRUE(a == b);
}

// ---- The file ----

// A forest of a few nodes, so every byte of its file can be tried.
const PartForest& TinyForest() {
  static const auto* forest = [] {
    PartForestOptions options = SmallOptions();
    options.trees = 2;
    options.max_depth = 3;
    options.pixels_per_image = 200;
    auto trained = PartForest::Train(test::ShapeScenes(4, 31, 80), options);
    trained->metadata = "seed 7; four scenes";
    return new PartForest(*trained);
  }();
  return *forest;
}

Result<PartForest> ParseBytes(const std::vector<uint8_t>& bytes) {
  return PartForest::Parse(bytes.data(), bytes.size(), "tiny.forest");
}

// The checksum rewritten for the bytes as they now are, so that a check behind it is reached.
void Reseal(std::vector<uint8_t>* bytes) {
  const uint32_t crc = PartForestChecksum(bytes->data(), bytes->size() - 4);
  for (int i = 0; i < 4; ++i)
    (*bytes)[bytes->size() - 4 + i] = static_cast<uint8_t>(crc >> (8 * i));
}

void PutU32(std::vector<uint8_t>* bytes, size_t at, uint32_t value) {
  for (int i = 0; i < 4; ++i) (*bytes)[at + i] = static_cast<uint8_t>(value >> (8 * i));
}

// The error must name the file and start with the byte offset, and say `words`.
::testing::AssertionResult RefusedAt(const std::vector<uint8_t>& bytes, size_t offset,
                                     const std::string& words) {
  auto parsed = ParseBytes(bytes);
  if (parsed.ok()) return ::testing::AssertionFailure() << "accepted";
  const Error& error = parsed.error();
  const std::string prefix = "byte " + std::to_string(offset) + ": ";
  if (error.file != "tiny.forest" || error.reason.rfind(prefix, 0) != 0 ||
      error.reason.find(words) == std::string::npos) {
    return ::testing::AssertionFailure() << error.Message();
  }
  return ::testing::AssertionSuccess();
}

// Where tree 0's split node i starts.
size_t SplitAt(size_t i) {
  return kPartForestHeaderBytes + TinyForest().metadata.size() + kPartForestTreeHeaderBytes +
         i * kPartForestSplitBytes;
}

TEST(PartForestFile, SavesAndLoadsTheSameForest) {
  const PartForest& forest = ShapeForest();
  const auto dir = vt::test::TempDir("part_forest");
  const std::string path = (dir / "shapes.forest").string();
  PartForest copy = forest;
  copy.metadata = "manifest dev.csv\nseed 7\n";
  ASSERT_TRUE(copy.Save(path).ok());
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  auto loaded = PartForest::Load(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().Message();
  EXPECT_EQ(loaded->metadata, copy.metadata);
  EXPECT_TRUE(loaded->Serialize() == copy.Serialize());
  EXPECT_EQ(loaded->node_count(), forest.node_count());
  EXPECT_EQ(loaded->depth(), forest.depth());
  const PartTrainingImage& image = HeldOutScenes()[1];
  std::vector<int> pixels(image.labels.size());
  for (size_t i = 0; i < pixels.size(); ++i) pixels[i] = static_cast<int>(i);
  std::vector<float> a;
  std::vector<float> b;
  forest.ClassifyPixels(image.depth, pixels, &a);
  loaded->ClassifyPixels(image.depth, pixels, &b);
  EXPECT_TRUE(a == b);
  std::filesystem::remove_all(dir);
}

TEST(PartForestFile, SaveAndLoadErrorsNameThePath) {
  const std::string missing = "/nonexistent-dir/x.forest";
  Status saved = TinyForest().Save(missing);
  ASSERT_FALSE(saved.ok());
  EXPECT_EQ(saved.error().file, missing);
  auto loaded = PartForest::Load(missing);
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.error().file, missing);
  EXPECT_NE(loaded.error().reason.find("cannot open"), std::string::npos);

  const auto dir = vt::test::TempDir("part_forest_bad");
  const std::string path = (dir / "bad.forest").string();
  std::ofstream(path, std::ios::binary) << "VTFOREST and then nonsense";
  loaded = PartForest::Load(path);
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.error().file, path);
  std::filesystem::remove_all(dir);
}

TEST(PartForestFile, TinyForestHasSeveralNodes) {
  // The cases below edit tree 0's split nodes 0 and 1.
  ASSERT_GE(TinyForest().trees()[0].splits.size(), 3u);
  ASSERT_TRUE(ParseBytes(TinyForest().Serialize()).ok());
}

TEST(PartForestFile, RefusesEveryTruncation) {
  const std::vector<uint8_t> bytes = TinyForest().Serialize();
  for (size_t size = 0; size < bytes.size(); ++size) {
    const std::vector<uint8_t> prefix(bytes.begin(), bytes.begin() + static_cast<ptrdiff_t>(size));
    auto parsed = PartForest::Parse(prefix.data(), prefix.size(), "tiny.forest");
    ASSERT_FALSE(parsed.ok()) << size << " bytes accepted";
    ASSERT_EQ(parsed.error().file, "tiny.forest");
    ASSERT_EQ(parsed.error().reason.rfind("byte ", 0), 0u) << parsed.error().reason;
  }
  EXPECT_TRUE(RefusedAt({bytes.begin(), bytes.begin() + 20}, 20, "truncated"));
  EXPECT_TRUE(RefusedAt({bytes.begin(), bytes.end() - 4}, bytes.size() - 4,
                        "ends before the 4-byte checksum"));
  EXPECT_TRUE(RefusedAt({bytes.begin(), bytes.end() - 5}, bytes.size() - 5, "truncated"));
}

TEST(PartForestFile, RefusesEveryChangedByte) {
  // Each check below first, then the checksum: no single damaged byte gets through.
  const std::vector<uint8_t> bytes = TinyForest().Serialize();
  for (size_t i = 0; i < bytes.size(); ++i) {
    std::vector<uint8_t> damaged = bytes;
    damaged[i] ^= 0x10;
    auto parsed = ParseBytes(damaged);
    ASSERT_FALSE(parsed.ok()) << "byte " << i << " changed and accepted";
    ASSERT_EQ(parsed.error().file, "tiny.forest");
  }
  std::vector<uint8_t> damaged = bytes;
  damaged[SplitAt(0) + 24] ^= 1;  // The root's threshold: only the checksum can tell.
  EXPECT_TRUE(RefusedAt(damaged, bytes.size() - 4, "checksum"));
}

TEST(PartForestFile, RefusesAnotherMagicVersionOrCount) {
  const std::vector<uint8_t> bytes = TinyForest().Serialize();
  std::vector<uint8_t> edited = bytes;
  edited[0] = 'X';
  EXPECT_TRUE(RefusedAt(edited, 0, "not a part forest file"));
  EXPECT_TRUE(RefusedAt({}, 0, "empty"));
  edited = bytes;
  PutU32(&edited, 8, 2);
  Reseal(&edited);
  EXPECT_TRUE(RefusedAt(edited, 8, "unknown version 2"));
  for (const uint32_t classes : {0u, 1u, 65u}) {
    edited = bytes;
    PutU32(&edited, 12, classes);
    Reseal(&edited);
    EXPECT_TRUE(RefusedAt(edited, 12, "class count " + std::to_string(classes) + " is outside"));
  }
  for (const uint32_t trees : {0u, 65u}) {
    edited = bytes;
    PutU32(&edited, 16, trees);
    Reseal(&edited);
    EXPECT_TRUE(RefusedAt(edited, 16, "tree count"));
  }
  edited = bytes;
  PutU32(&edited, 20, 0xFFFFFFu);
  Reseal(&edited);
  EXPECT_TRUE(RefusedAt(edited, 20, "metadata length"));
  edited = bytes;
  PutU32(&edited, 20, 60000);
  Reseal(&edited);
  EXPECT_TRUE(RefusedAt(edited, bytes.size(), "truncated: the file ends before the metadata"));
  // One tree fewer than the file holds: the second tree's bytes are left over.
  edited = bytes;
  PutU32(&edited, 16, 1);
  Reseal(&edited);
  auto parsed = ParseBytes(edited);
  ASSERT_FALSE(parsed.ok());
  EXPECT_NE(parsed.error().reason.find("bytes after the last tree"), std::string::npos)
      << parsed.error().reason;
}

TEST(PartForestFile, RefusesBadNodeCounts) {
  const std::vector<uint8_t> bytes = TinyForest().Serialize();
  const size_t tree_at = SplitAt(0) - kPartForestTreeHeaderBytes;
  std::vector<uint8_t> edited = bytes;
  PutU32(&edited, tree_at, 0x7FFFFFF0u);
  Reseal(&edited);
  EXPECT_TRUE(RefusedAt(edited, bytes.size(), "split nodes"));
  edited = bytes;
  const uint32_t splits = static_cast<uint32_t>(TinyForest().trees()[0].splits.size());
  PutU32(&edited, tree_at + 4, splits);
  Reseal(&edited);
  EXPECT_TRUE(RefusedAt(edited, tree_at + 4, "a binary tree has one leaf more"));
}

TEST(PartForestFile, RefusesBadChildren) {
  const std::vector<uint8_t> bytes = TinyForest().Serialize();
  const PartForestTree& tree = TinyForest().trees()[0];
  const uint32_t splits = static_cast<uint32_t>(tree.splits.size());
  auto with_child = [&](size_t node, bool left, int32_t child) {
    std::vector<uint8_t> edited = bytes;
    PutU32(&edited, SplitAt(node) + (left ? 16 : 20), static_cast<uint32_t>(child));
    Reseal(&edited);
    return edited;
  };
  // The root's left child is split 1 (depth first); the tests go through both sides.
  ASSERT_EQ(tree.splits[0].left, 1);
  EXPECT_TRUE(RefusedAt(with_child(0, true, 0), SplitAt(0) + 16, "points backwards"));
  EXPECT_TRUE(RefusedAt(with_child(1, false, 1), SplitAt(1) + 20, "points backwards"));
  EXPECT_TRUE(RefusedAt(with_child(1, true, 0), SplitAt(1) + 16, "points backwards"));
  EXPECT_TRUE(RefusedAt(with_child(0, false, static_cast<int32_t>(splits)), SplitAt(0) + 20,
                        "is outside the tree's"));
  EXPECT_TRUE(RefusedAt(with_child(0, true, ~static_cast<int32_t>(splits + 1)), SplitAt(0) + 16,
                        "leaf " + std::to_string(splits + 1) + " is outside"));
  EXPECT_TRUE(RefusedAt(with_child(0, true, INT32_MIN), SplitAt(0) + 16, "is outside"));
  // Two parents for one node: the root's right child made its left one (split 1) too.
  EXPECT_TRUE(RefusedAt(with_child(0, false, 1), SplitAt(0) + 20, "already has a parent"));
  // A leaf given to two parents leaves another leaf without one.
  const int32_t some_leaf = tree.splits[splits - 1].right;
  ASSERT_LT(some_leaf, 0);
  auto parsed = ParseBytes(with_child(splits - 1, true, some_leaf));
  ASSERT_FALSE(parsed.ok());
  EXPECT_NE(parsed.error().reason.find("already has a parent"), std::string::npos);
}

TEST(PartForestFile, RefusesBadValues) {
  const std::vector<uint8_t> bytes = TinyForest().Serialize();
  std::vector<uint8_t> edited = bytes;
  PutU32(&edited, SplitAt(1), 0x7FC00000u);  // NaN
  Reseal(&edited);
  EXPECT_TRUE(RefusedAt(edited, SplitAt(1), "probe offset"));
  edited = bytes;
  PutU32(&edited, SplitAt(1) + 12, 0x42C80000u);  // 100 m
  Reseal(&edited);
  EXPECT_TRUE(RefusedAt(edited, SplitAt(1) + 12, "within +-10 m"));
  edited = bytes;
  edited[SplitAt(0) + 27] = 1;
  Reseal(&edited);
  EXPECT_TRUE(RefusedAt(edited, SplitAt(0) + 26, "reserved"));

  // Leaf 0 of tree 0: its entry count, then (class, weight) entries.
  const PartForestTree& tree = TinyForest().trees()[0];
  const size_t leaf_at = SplitAt(tree.splits.size());
  const int entries = bytes[leaf_at];
  ASSERT_GE(entries, 1);
  edited = bytes;
  edited[leaf_at] = 0;
  Reseal(&edited);
  EXPECT_TRUE(RefusedAt(edited, leaf_at, "leaf 0: 0 entries"));
  edited = bytes;
  edited[leaf_at] = kShapeClassCount + 1;
  Reseal(&edited);
  EXPECT_TRUE(RefusedAt(edited, leaf_at, "leaf 0: 5 entries, outside 1..4"));
  edited = bytes;
  edited[leaf_at + 1] = kShapeClassCount;
  Reseal(&edited);
  EXPECT_TRUE(RefusedAt(edited, leaf_at + 1, "is outside the classes"));
  edited = bytes;
  edited[leaf_at + 2] = 0;
  edited[leaf_at + 3] = 0;
  Reseal(&edited);
  EXPECT_TRUE(RefusedAt(edited, leaf_at + 2, "weight 0"));
  if (entries >= 2) {
    edited = bytes;
    edited[leaf_at + 4] = edited[leaf_at + 1];
    Reseal(&edited);
    EXPECT_TRUE(RefusedAt(edited, leaf_at + 4, "does not ascend"));
  }
}

TEST(PartForestFile, RefusesTrailingBytes) {
  std::vector<uint8_t> bytes = TinyForest().Serialize();
  const size_t end = bytes.size();
  bytes.insert(bytes.end() - 4, {0, 0, 0});
  Reseal(&bytes);
  EXPECT_TRUE(RefusedAt(bytes, end - 4, "3 bytes after the last tree"));
  bytes = TinyForest().Serialize();
  bytes.push_back(0);
  auto parsed = ParseBytes(bytes);
  ASSERT_FALSE(parsed.ok());
  EXPECT_NE(parsed.error().reason.find("1 byte after the last tree"), std::string::npos);
}

}  // namespace
}  // namespace vt::vision
