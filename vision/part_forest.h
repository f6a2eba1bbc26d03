// The per-pixel body-part classifier of issue #19: a randomized decision forest on depth-comparison
// features (Shotton et al., "Real-Time Human Pose Recognition in Parts from Single Depth Images",
// CVPR 2011, section 3; the PAMI 2013 version, "Efficient Human Pose Estimation from Single Depth
// Images", section 3). A pixel x of depth d(x) goes down each tree by the response
//   f(I, x) = d(x + u / d(x)) - d(x + v / d(x))                                  (CVPR Eq. 1)
// to the left child when f < threshold (Eq. 3); each leaf holds a distribution over the classes
// and the forest's posterior is the mean of its trees' (Eq. 2). A probe off the image or on a hole
// reads kPartBackgroundDepthMm, the paper's "large positive constant".
//
// Offsets u, v are metres at 1 m depth and become pixels through the image's own focal length
// (fx = width / XzFactor()), so one model classifies every resolution of the same field of view
// alike. Trees grow greedily by information gain (Shannon entropy, Eq. 5-6) over random (u, v,
// threshold) candidates. The runtime form is flat (one array of split nodes per tree, leaves as
// indices into a distribution table), the file form is vision/part_forest_file.h.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "base/result.h"
#include "vision/depth_image.h"

namespace vt::vision {

// A label that makes a pixel no training sample (not classified, or not known).
inline constexpr uint8_t kUnlabelledPixel = 255;
// What a probe reads off the image, on a hole (depth 0), or beyond this depth, millimetres. A
// pixel on a hole is classified as if it were this far.
inline constexpr int kPartBackgroundDepthMm = 10000;
// The range of class counts a forest (and its file) may have.
inline constexpr int kPartMinClasses = 2;
inline constexpr int kPartMaxClasses = 64;
// The most trees a forest (and its file) may have.
inline constexpr int kPartMaxTrees = 64;
// The deepest a tree may grow (PartForestOptions::max_depth).
inline constexpr int kPartMaxDepth = 40;
// The largest probe offset, metres at 1 m (PartForestOptions::max_offset_m, and the file's).
inline constexpr float kPartMaxOffsetM = 10.0f;

// One image to learn from.
struct PartTrainingImage {
  DepthImage depth;             // vision/depth_image.h (uint16 mm, 0 = hole)
  std::vector<uint8_t> labels;  // Per pixel (v * width + u): a class in [0, class_count) or
                                // kUnlabelledPixel.
};

struct PartForestOptions {
  int class_count = 0;            // 2..64, required.
  int trees = 3;                  // 1..64.
  int max_depth = 20;             // 0..40 split levels; 0 gives single-leaf trees.
  int min_samples_split = 50;     // >= 2: a node with fewer samples becomes a leaf.
  int pixels_per_image = 2000;    // >= 1: training pixels drawn per image and tree (see below).
  int candidate_features = 200;   // >= 1: (u, v) pairs tried per node.
  int candidate_thresholds = 12;  // 1..64: thresholds tried per pair, each the response of a
                                  // random sample of the node.
  // Probe offsets are drawn uniformly in [-max_offset_m, max_offset_m]^2, metres at 1 m depth
  // (pixel offset = offset * focal_px / depth_m); in (0, kPartMaxOffsetM].
  double max_offset_m = 0.6;
  // The share of candidates with v = 0 (unary: the probe against the pixel's own depth), [0, 1].
  double unary_share = 0.25;
  // Class-balanced sampling: each image gives up to pixels_per_image / (classes present in it)
  // pixels of every class, the rest of its pixels_per_image drawn uniformly from what is left.
  // Off: pixels_per_image drawn uniformly from the labelled pixels.
  //
  // Why balanced (CVPR 2011 section 3.3 draws its 2000 pixels per image "to ensure a roughly even
  // distribution across body parts" and has 300k images a tree): hands and wrists are 1-2 % of the
  // body's pixels, and a small training set gives them too few samples to split on. Balancing
  // raises their prior in the leaves too, which trades some precision for recall on small parts;
  // the joint proposals need the hand's pixels found more than they need them pure. Measured on
  // 600 depth-world frames (500 pixels each, a held-out world): the arm parts' recall 0.42-0.60
  // balanced, 0.00-0.33 not; the background's 0.92 and 0.98.
  bool balance_classes = true;
  uint32_t seed = 1;
  // Threads that grow nodes (of all trees) in parallel, >= 1. Each tree draws from its own seed
  // (from `seed` and its index) and each node from its tree's seed and its place in the tree, so
  // the forest does not depend on this.
  int threads = 1;
};

// A split node. Offsets are metres at 1 m depth, x along +u (columns), y along +v (rows).
struct PartForestSplit {
  float u_x = 0.0f;
  float u_y = 0.0f;
  float v_x = 0.0f;  // v = (0, 0): a unary feature.
  float v_y = 0.0f;
  // The children: >= 0 a split node of the same tree (always after this one), < 0 the leaf
  // ~child (-1 is leaf 0).
  int32_t left = 0;
  int32_t right = 0;
  int16_t threshold_mm = 0;  // Responses below it go left (CVPR Eq. 3).
};

// One leaf's entry: a class and its weight; a leaf's probability of the class is its weight over
// the sum of the leaf's weights.
struct PartLeafEntry {
  uint8_t part = 0;
  uint16_t weight = 0;  // 1..65535.
};

// One tree. Split nodes in depth-first order, node 0 the root (no splits: the tree is leaf 0).
// Leaf i's entries are leaf_entries[leaf_begin[i], leaf_begin[i + 1]), classes ascending, only
// those with a nonzero weight (the file's quantised form, kept so that a loaded model saves to
// the same bytes).
struct PartForestTree {
  std::vector<PartForestSplit> splits;
  std::vector<uint32_t> leaf_begin = {0};
  std::vector<PartLeafEntry> leaf_entries;

  size_t leaf_count() const { return leaf_begin.size() - 1; }
};

class PartForest {
 public:
  // Grows options.trees trees on the labelled pixels of `images` (each image may have its own
  // size and field of view). Errors name the option or the image that is wrong. Deterministic:
  // the same images, options and seed give the same Serialize() bytes whatever `threads` is.
  static Result<PartForest> Train(const std::vector<PartTrainingImage>& images,
                                  const PartForestOptions& options);

  int class_count() const { return class_count_; }
  int tree_count() const { return static_cast<int>(trees_.size()); }
  // Split nodes and leaves of all trees.
  size_t node_count() const;
  // The deepest leaf of any tree, in split levels (0: every tree is one leaf).
  int depth() const;
  const std::vector<PartForestTree>& trees() const { return trees_; }

  // Classify and ClassifyPixels change nothing, so any number of threads may call them at once.
  // An image whose depth_mm does not hold width x height pixels (or larger than 65535 either
  // way) is not read: every posterior is zeros.
  //
  // The mean posterior over the trees at pixel (u, v): class_count floats into `posterior`,
  // summing to 1 (to rounding); zeros for a pixel outside the image. A hole is classified as a
  // pixel at kPartBackgroundDepthMm.
  void Classify(const DepthImage& image, int u, int v, float* posterior) const;
  // For each pixel index (v * width + u) of `pixels`, its posterior, the same floats as
  // Classify's: out->size() == pixels.size() * class_count, pixel i's at [i * class_count, ...).
  // An index outside the image gets zeros. Several pixels walk at once (eight at a time with
  // AVX2 where the processor has it): 4 times faster than Classify pixel by pixel with AVX2, 1.4
  // times without (measured). Allocates only when `out` is smaller than that.
  void ClassifyPixels(const DepthImage& image, const std::vector<int>& pixels,
                      std::vector<float>* out) const;

  // Free text saved with the model (the trainer puts manifest, seed, options there), at most
  // kPartForestMaxMetadataBytes (vision/part_forest_file.h) to be saved.
  std::string metadata;

  // The file's bytes (vision/part_forest_file.h).
  std::vector<uint8_t> Serialize() const;
  // Reads what Serialize wrote; `name` (the file) is what errors name, with the byte offset and
  // what is wrong. Checks every count, index and the checksum; never reads outside `data`.
  static Result<PartForest> Parse(const uint8_t* data, size_t size, const std::string& name);
  // Writes beside `path` and renames over it, so a crash leaves the old file or the new; errors
  // name the path.
  Status Save(const std::string& path) const;
  static Result<PartForest> Load(const std::string& path);

 private:
  PartForest(int class_count, std::vector<PartForestTree> trees);

  int class_count_ = 0;
  std::vector<PartForestTree> trees_;
  // Per tree, leaf_count x class_count probabilities (the leaves' entries normalised): what
  // inference adds up.
  std::vector<std::vector<float>> posteriors_;
};

}  // namespace vt::vision
