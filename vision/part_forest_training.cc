// PartForest::Train (vision/part_forest.h): trees grown greedily by information gain over random
// candidates (Shotton et al., CVPR 2011, section 3.3, Eq. 3-6).
//
// Cost: each node computes every candidate's response for its own samples only (the candidates'
// offsets drawn first), bins them against that candidate's thresholds into one class histogram,
// and sweeps the thresholds; the winner's responses then partition the node's range of the tree's
// sample array in place (stable, so each range stays in image order and a candidate's probes stay
// in the cache of one image at a time). Work per level is O(samples x candidates).
//
// Determinism: a tree draws its pixels from a seed of (seed, tree index), a node its candidates
// from a seed of (tree seed, its path from the root), and the trees are laid out depth-first
// after growing, so the threads that grew which node do not show in the result.
#include <algorithm>
#include <array>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <limits>
#include <memory>
#include <mutex>
#include <numbers>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "vision/part_forest.h"
#include "vision/part_forest_probe.h"

namespace vt::vision {
namespace {

using part_forest_internal::ProbeImage;
using part_forest_internal::ProbeOrigin;
using part_forest_internal::Response;

// SplitMix64 (Steele, Lea and Flood, OOPSLA 2014): tiny state, so every node can have its own
// stream, and the same numbers with every standard library.
class SplitMix {
 public:
  explicit SplitMix(uint64_t seed) : state_(seed) {}

  uint64_t Next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, count), count < 2^32 (multiply-shift).
  size_t Pick(size_t count) { return static_cast<size_t>(((Next() >> 32) * count) >> 32); }
  // Uniform in [low, high).
  double Uniform(double low, double high) {
    return low + (high - low) * (static_cast<double>(Next() >> 11) * 0x1.0p-53);
  }

 private:
  uint64_t state_;
};

uint64_t MixSeed(uint64_t a, uint64_t b) {
  SplitMix mix(a ^ (b * 0xD1B54A32D192ED03ull));
  return mix.Next();
}

// n ln n, the pieces of n * entropy from counts: sum_c c ln c is ln n per sample lower for a pure
// histogram. Tabulated below 2^16, where all but the top nodes' counts fall.
double NLogN(uint32_t n) {
  static const std::vector<double> table = [] {
    std::vector<double> out(1 << 16, 0.0);
    for (size_t i = 1; i < out.size(); ++i) out[i] = static_cast<double>(i) * std::log(i);
    return out;
  }();
  if (n < table.size()) return table[n];
  return static_cast<double>(n) * std::log(static_cast<double>(n));
}

// A training sample: a pixel of an image, with the probe scale its depth gives.
struct TrainingPixel {
  uint32_t image = 0;
  uint16_t u = 0;
  uint16_t v = 0;
  float scale_x = 0.0f;
  float scale_y = 0.0f;
  uint8_t label = 0;
};

// A node as it grows; laid out into PartForestTree once all are done.
struct BuildNode {
  PartForestSplit split;
  BuildNode* left = nullptr;  // Null for a leaf.
  BuildNode* right = nullptr;
  std::vector<PartLeafEntry> leaf;
};

struct TreeState {
  uint64_t seed = 0;
  std::vector<TrainingPixel> pixels;
  BuildNode* root = nullptr;
  // Nodes are added from every thread; a deque keeps their addresses.
  std::mutex nodes_mutex;
  std::deque<BuildNode> nodes;

  BuildNode* NewNode() {
    std::lock_guard<std::mutex> lock(nodes_mutex);
    return &nodes.emplace_back();
  }
};

// A node to grow: the range [begin, end) of its tree's pixels. The root's task first draws them.
struct NodeTask {
  TreeState* tree = nullptr;
  BuildNode* node = nullptr;
  size_t begin = 0;
  size_t end = 0;
  int depth = 0;
  uint64_t path = 1;  // 1 the root; children 2p and 2p + 1.
  bool draw_pixels = false;
};

// Tasks of all trees; a worker takes the newest (depth first, so few ranges are open at once).
class TaskStack {
 public:
  void Push(const NodeTask& task) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      tasks_.push_back(task);
    }
    ready_.notify_one();
  }
  // Waits for a task; false when none is left and none is running (that could add one).
  bool Pop(NodeTask* task) {
    std::unique_lock<std::mutex> lock(mutex_);
    ready_.wait(lock, [&] { return !tasks_.empty() || running_ == 0; });
    if (tasks_.empty()) return false;
    *task = tasks_.back();
    tasks_.pop_back();
    ++running_;
    return true;
  }
  // After a task (and its pushes) are done.
  void Done() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (--running_ == 0 && tasks_.empty()) ready_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable ready_;
  std::vector<NodeTask> tasks_;
  int running_ = 0;
};

// A worker's buffers, grown to the largest node it meets and reused.
struct Scratch {
  std::vector<int16_t> responses;
  std::vector<int16_t> best_responses;
  std::vector<uint8_t> labels;
  std::vector<TrainingPixel> right;
  std::vector<uint32_t> histogram;
  std::vector<uint32_t> pool;
  std::vector<uint32_t> rest;
  std::vector<uint32_t> chosen;
};

// Histograms a candidate's counts are spread over (see Grow).
constexpr size_t kHistogramCopies = 4;
// PartForestOptions::candidate_thresholds at most.
constexpr int kMaxCandidateThresholds = 64;

class ForestTrainer {
 public:
  ForestTrainer(const std::vector<PartTrainingImage>& images, const PartForestOptions& options)
      : images_(images), options_(options) {
    const size_t classes = static_cast<size_t>(options.class_count);
    for (const PartTrainingImage& image : images) {
      ImageIndex index;
      index.probe = ProbeImage::Of(image.depth);
      index.class_begin.assign(classes + 1, 0);
      for (const uint8_t label : image.labels) {
        if (label != kUnlabelledPixel) ++index.class_begin[label + 1u];
      }
      for (size_t c = 0; c < classes; ++c) index.class_begin[c + 1] += index.class_begin[c];
      index.by_class.resize(index.class_begin[classes]);
      std::vector<uint32_t> next(index.class_begin.begin(), index.class_begin.end() - 1);
      for (size_t p = 0; p < image.labels.size(); ++p) {
        const uint8_t label = image.labels[p];
        if (label != kUnlabelledPixel) index.by_class[next[label]++] = static_cast<uint32_t>(p);
      }
      index_.push_back(std::move(index));
    }
  }

  std::vector<PartForestTree> Run() {
    TaskStack tasks;
    for (int t = 0; t < options_.trees; ++t) {
      auto tree = std::make_unique<TreeState>();
      tree->seed = MixSeed(options_.seed, static_cast<uint64_t>(t) + 1);
      tree->root = tree->NewNode();
      NodeTask task;
      task.tree = tree.get();
      task.node = tree->root;
      task.draw_pixels = true;
      tasks.Push(task);
      trees_.push_back(std::move(tree));
    }
    auto work = [&] {
      Scratch scratch;
      NodeTask task;
      while (tasks.Pop(&task)) {
        Grow(task, &scratch, &tasks);
        tasks.Done();
      }
    };
    std::vector<std::thread> threads;
    for (int i = 1; i < options_.threads; ++i) threads.emplace_back(work);
    work();
    for (std::thread& thread : threads) thread.join();

    std::vector<PartForestTree> out;
    for (const auto& tree : trees_) {
      PartForestTree laid_out;
      LayOut(*tree->root, &laid_out);
      out.push_back(std::move(laid_out));
    }
    return out;
  }

 private:
  struct ImageIndex {
    ProbeImage probe;
    // The labelled pixels' indices by class: class c's at [class_begin[c], class_begin[c + 1]).
    std::vector<uint32_t> class_begin;
    std::vector<uint32_t> by_class;
  };

  // Draws `count` of pool[begin, end) to its front in random order (a partial Fisher-Yates).
  static void DrawFront(std::vector<uint32_t>* pool, size_t begin, size_t end, size_t count,
                        SplitMix* random) {
    for (size_t a = 0; a < count; ++a) {
      std::swap((*pool)[begin + a], (*pool)[begin + a + random->Pick(end - begin - a)]);
    }
  }

  // The tree's training pixels, image by image, in pixel order (PartForestOptions::
  // balance_classes says how they are drawn).
  void DrawPixels(TreeState* tree, Scratch* scratch) const {
    SplitMix random(tree->seed);
    const size_t wanted = static_cast<size_t>(options_.pixels_per_image);
    const size_t classes = static_cast<size_t>(options_.class_count);
    for (size_t i = 0; i < index_.size(); ++i) {
      const ImageIndex& index = index_[i];
      std::vector<uint32_t>& pool = scratch->pool;
      std::vector<uint32_t>& chosen = scratch->chosen;
      pool = index.by_class;
      chosen.clear();
      if (options_.balance_classes) {
        size_t present = 0;
        for (size_t c = 0; c < classes; ++c)
          present += index.class_begin[c + 1] > index.class_begin[c];
        const size_t quota = present == 0 ? 0 : wanted / present;
        std::vector<uint32_t>& rest = scratch->rest;
        rest.clear();
        for (size_t c = 0; c < classes; ++c) {
          const size_t begin = index.class_begin[c];
          const size_t end = index.class_begin[c + 1];
          const size_t take = std::min(quota, end - begin);
          DrawFront(&pool, begin, end, take, &random);
          chosen.insert(chosen.end(), pool.begin() + static_cast<ptrdiff_t>(begin),
                        pool.begin() + static_cast<ptrdiff_t>(begin + take));
          rest.insert(rest.end(), pool.begin() + static_cast<ptrdiff_t>(begin + take),
                      pool.begin() + static_cast<ptrdiff_t>(end));
        }
        const size_t fill = std::min(wanted - chosen.size(), rest.size());
        DrawFront(&rest, 0, rest.size(), fill, &random);
        chosen.insert(chosen.end(), rest.begin(), rest.begin() + static_cast<ptrdiff_t>(fill));
      } else {
        const size_t take = std::min(wanted, pool.size());
        DrawFront(&pool, 0, pool.size(), take, &random);
        chosen.assign(pool.begin(), pool.begin() + static_cast<ptrdiff_t>(take));
      }
      std::sort(chosen.begin(), chosen.end());
      const PartTrainingImage& image = images_[i];
      for (const uint32_t p : chosen) {
        const int u = static_cast<int>(p % static_cast<uint32_t>(image.depth.width()));
        const int v = static_cast<int>(p / static_cast<uint32_t>(image.depth.width()));
        const ProbeOrigin at = ProbeOrigin::At(index.probe, u, v);
        TrainingPixel pixel;
        pixel.image = static_cast<uint32_t>(i);
        pixel.u = static_cast<uint16_t>(u);
        pixel.v = static_cast<uint16_t>(v);
        pixel.scale_x = at.scale_x();
        pixel.scale_y = at.scale_y();
        pixel.label = image.labels[p];
        tree->pixels.push_back(pixel);
      }
    }
  }

  // Each pixel's response to the candidate (u_x, u_y, v_x, v_y).
  void Respond(const TrainingPixel* pixels, size_t count, const std::array<float, 4>& offsets,
               int16_t* out) const {
    for (size_t i = 0; i < count; ++i) {
      const TrainingPixel& pixel = pixels[i];
      // As ProbeOrigin::At gives it, so the responses are the ones inference computes.
      const ProbeOrigin at = ProbeOrigin::Of(pixel.u, pixel.v, pixel.scale_x, pixel.scale_y);
      out[i] = static_cast<int16_t>(Response(index_[pixel.image].probe, at, offsets.data()));
    }
  }

  // Makes `node` a leaf of the class counts, its weights the probabilities in 1/65535 (rounded;
  // a class that rounds to 0 is left out).
  static void MakeLeaf(const std::array<uint32_t, kPartMaxClasses>& counts, size_t classes,
                       size_t total, BuildNode* node) {
    for (size_t c = 0; c < classes; ++c) {
      const uint64_t weight = (uint64_t{65535} * counts[c] * 2 + total) / (2 * total);
      if (weight > 0) {
        node->leaf.push_back({static_cast<uint8_t>(c), static_cast<uint16_t>(weight)});
      }
    }
  }

  void Grow(const NodeTask& task, Scratch* scratch, TaskStack* tasks) const {
    TreeState* tree = task.tree;
    if (task.draw_pixels) DrawPixels(tree, scratch);
    const size_t begin = task.draw_pixels ? 0 : task.begin;
    const size_t end = task.draw_pixels ? tree->pixels.size() : task.end;
    const size_t n = end - begin;
    TrainingPixel* pixels = tree->pixels.data() + begin;
    const size_t classes = static_cast<size_t>(options_.class_count);

    std::array<uint32_t, kPartMaxClasses> counts{};
    scratch->labels.resize(n);
    for (size_t i = 0; i < n; ++i) {
      scratch->labels[i] = pixels[i].label;
      ++counts[pixels[i].label];
    }
    std::vector<uint8_t> present;
    for (size_t c = 0; c < classes; ++c) {
      if (counts[c] > 0) present.push_back(static_cast<uint8_t>(c));
    }
    if (task.depth >= options_.max_depth || n < static_cast<size_t>(options_.min_samples_split) ||
        present.size() < 2) {
      MakeLeaf(counts, classes, n, task.node);
      return;
    }

    SplitMix random(MixSeed(tree->seed, task.path));
    const double offset = options_.max_offset_m;
    scratch->responses.resize(n);
    scratch->best_responses.resize(n);
    double best_score = std::numeric_limits<double>::infinity();
    std::array<float, 4> best_offsets{};
    int best_threshold = 0;
    for (int f = 0; f < options_.candidate_features; ++f) {
      std::array<float, 4> offsets{};
      offsets[0] = static_cast<float>(random.Uniform(-offset, offset));
      offsets[1] = static_cast<float>(random.Uniform(-offset, offset));
      if (random.Uniform(0.0, 1.0) >= options_.unary_share) {
        offsets[2] = static_cast<float>(random.Uniform(-offset, offset));
        offsets[3] = static_cast<float>(random.Uniform(-offset, offset));
      }
      int16_t* responses = scratch->responses.data();
      Respond(pixels, n, offsets, responses);

      // Thresholds: responses of random samples, ascending, distinct.
      std::array<int16_t, 2 * kMaxCandidateThresholds> thresholds;
      int k = 0;
      for (; k < options_.candidate_thresholds; ++k) thresholds[k] = responses[random.Pick(n)];
      std::sort(thresholds.begin(), thresholds.begin() + k);
      k = static_cast<int>(std::unique(thresholds.begin(), thresholds.begin() + k) -
                           thresholds.begin());

      // Bin b holds the samples with thresholds[b - 1] <= response < thresholds[b], found by a
      // branchless binary search over the thresholds padded to a power of two with values no
      // response reaches. The counts go to four interleaved histograms: successive samples often
      // share a bin and class, and one histogram would serialise on it.
      int padded = 1;
      while (padded <= k) padded *= 2;
      std::fill(thresholds.begin() + k, thresholds.begin() + padded,
                std::numeric_limits<int16_t>::max());
      const size_t stride = static_cast<size_t>(k + 1) * classes;
      std::vector<uint32_t>& histogram = scratch->histogram;
      histogram.assign(kHistogramCopies * stride, 0);
      const uint8_t* labels = scratch->labels.data();
      for (size_t i = 0; i < n; ++i) {
        const int16_t r = responses[i];
        int bin = 0;
        for (int step = padded / 2; step >= 1; step /= 2) {
          bin += thresholds[static_cast<size_t>(bin + step - 1)] <= r ? step : 0;
        }
        ++histogram[(i % kHistogramCopies) * stride + static_cast<size_t>(bin) * classes +
                    labels[i]];
      }
      for (size_t copy = 1; copy < kHistogramCopies; ++copy) {
        for (size_t b = 0; b < stride; ++b) histogram[b] += histogram[copy * stride + b];
      }

      // Sweep: left of threshold j are bins 0..j. Score = n x the children's weighted entropy.
      std::array<uint32_t, kPartMaxClasses> left{};
      uint32_t left_count = 0;
      bool improved = false;
      for (int j = 0; j < k; ++j) {
        const uint32_t* bin = histogram.data() + static_cast<size_t>(j) * classes;
        for (const uint8_t c : present) {
          left[c] += bin[c];
          left_count += bin[c];
        }
        if (left_count == 0) continue;
        if (left_count == n) break;
        const uint32_t right_count = static_cast<uint32_t>(n) - left_count;
        double score = NLogN(left_count) + NLogN(right_count);
        for (const uint8_t c : present) score -= NLogN(left[c]) + NLogN(counts[c] - left[c]);
        if (score < best_score) {
          best_score = score;
          best_offsets = offsets;
          best_threshold = thresholds[j];
          improved = true;
        }
      }
      if (improved) std::swap(scratch->responses, scratch->best_responses);
    }

    double parent_score = NLogN(static_cast<uint32_t>(n));
    for (const uint8_t c : present) parent_score -= NLogN(counts[c]);
    // No candidate separated anything, or none made the children purer (to rounding).
    if (!(parent_score - best_score > 1e-9 * static_cast<double>(n))) {
      MakeLeaf(counts, classes, n, task.node);
      return;
    }

    // Stable partition: the left samples compacted in place, the right ones through scratch.
    const int16_t* best = scratch->best_responses.data();
    std::vector<TrainingPixel>& right = scratch->right;
    right.clear();
    size_t left_end = 0;
    for (size_t i = 0; i < n; ++i) {
      if (best[i] < best_threshold) {
        pixels[left_end++] = pixels[i];
      } else {
        right.push_back(pixels[i]);
      }
    }
    std::copy(right.begin(), right.end(), pixels + left_end);

    BuildNode* node = task.node;
    node->split.u_x = best_offsets[0];
    node->split.u_y = best_offsets[1];
    node->split.v_x = best_offsets[2];
    node->split.v_y = best_offsets[3];
    node->split.threshold_mm = static_cast<int16_t>(best_threshold);
    node->left = tree->NewNode();
    node->right = tree->NewNode();
    NodeTask child;
    child.tree = tree;
    child.depth = task.depth + 1;
    child.node = node->right;
    child.begin = begin + left_end;
    child.end = end;
    child.path = task.path * 2 + 1;
    tasks->Push(child);
    child.node = node->left;
    child.begin = begin;
    child.end = begin + left_end;
    child.path = task.path * 2;
    tasks->Push(child);
  }

  // Appends `node` and its subtree to `tree` depth-first; returns its child reference.
  static int32_t LayOut(const BuildNode& node, PartForestTree* tree) {
    if (node.left == nullptr) {
      const int32_t leaf = static_cast<int32_t>(tree->leaf_count());
      tree->leaf_entries.insert(tree->leaf_entries.end(), node.leaf.begin(), node.leaf.end());
      tree->leaf_begin.push_back(static_cast<uint32_t>(tree->leaf_entries.size()));
      return ~leaf;
    }
    const size_t index = tree->splits.size();
    tree->splits.push_back(node.split);
    const int32_t left = LayOut(*node.left, tree);
    const int32_t right = LayOut(*node.right, tree);
    tree->splits[index].left = left;
    tree->splits[index].right = right;
    return static_cast<int32_t>(index);
  }

  const std::vector<PartTrainingImage>& images_;
  const PartForestOptions& options_;
  std::vector<ImageIndex> index_;
  std::vector<std::unique_ptr<TreeState>> trees_;
};

std::string Number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

Status CheckOptions(const PartForestOptions& o) {
  auto fail = [](const std::string& why) { return Error{"", 0, "part forest options: " + why}; };
  auto range = [](int value, int low, int high) { return value >= low && value <= high; };
  if (!range(o.class_count, kPartMinClasses, kPartMaxClasses)) {
    return fail("class_count " + std::to_string(o.class_count) + " is outside " +
                std::to_string(kPartMinClasses) + ".." + std::to_string(kPartMaxClasses));
  }
  if (!range(o.trees, 1, kPartMaxTrees)) {
    return fail("trees " + std::to_string(o.trees) + " is outside 1.." +
                std::to_string(kPartMaxTrees));
  }
  if (!range(o.max_depth, 0, kPartMaxDepth)) {
    return fail("max_depth " + std::to_string(o.max_depth) + " is outside 0.." +
                std::to_string(kPartMaxDepth));
  }
  if (o.min_samples_split < 2) {
    return fail("min_samples_split " + std::to_string(o.min_samples_split) + " is below 2");
  }
  if (o.pixels_per_image < 1) {
    return fail("pixels_per_image " + std::to_string(o.pixels_per_image) + " is below 1");
  }
  if (o.candidate_features < 1) {
    return fail("candidate_features " + std::to_string(o.candidate_features) + " is below 1");
  }
  if (!range(o.candidate_thresholds, 1, kMaxCandidateThresholds)) {
    return fail("candidate_thresholds " + std::to_string(o.candidate_thresholds) +
                " is outside 1.." + std::to_string(kMaxCandidateThresholds));
  }
  if (!(o.max_offset_m > 0.0 && o.max_offset_m <= kPartMaxOffsetM)) {
    return fail("max_offset_m " + Number(o.max_offset_m) + " is outside (0, " +
                Number(kPartMaxOffsetM) + "]");
  }
  if (!(o.unary_share >= 0.0 && o.unary_share <= 1.0)) {
    return fail("unary_share " + Number(o.unary_share) + " is outside [0, 1]");
  }
  if (!range(o.threads, 1, 1024)) {
    return fail("threads " + std::to_string(o.threads) + " is outside 1..1024");
  }
  return {};
}

Status CheckImages(const std::vector<PartTrainingImage>& images, int class_count) {
  if (images.empty()) return Error{"", 0, "part forest training: no images"};
  if (images.size() > std::numeric_limits<uint32_t>::max()) {
    return Error{"", 0, "part forest training: more than 2^32 images"};
  }
  size_t labelled = 0;
  for (size_t i = 0; i < images.size(); ++i) {
    auto fail = [&](const std::string& why) {
      return Error{"", 0, "part forest training image " + std::to_string(i) + ": " + why};
    };
    const DepthIntrinsics& in = images[i].depth.intrinsics;
    if (in.width < 1 || in.height < 1 || in.width > 65535 || in.height > 65535) {
      return fail("size " + std::to_string(in.width) + "x" + std::to_string(in.height) +
                  " is outside 1..65535");
    }
    if (!(in.hfov_rad > 0.0 && in.hfov_rad < std::numbers::pi && in.vfov_rad > 0.0 &&
          in.vfov_rad < std::numbers::pi)) {
      return fail("field of view " + Number(in.hfov_rad) + " x " + Number(in.vfov_rad) +
                  " rad is outside (0, pi)");
    }
    const size_t pixels = static_cast<size_t>(in.width) * static_cast<size_t>(in.height);
    if (images[i].depth.depth_mm.size() != pixels) {
      return fail("depth has " + std::to_string(images[i].depth.depth_mm.size()) +
                  " pixels, its size " + std::to_string(pixels));
    }
    if (images[i].labels.size() != pixels) {
      return fail("labels has " + std::to_string(images[i].labels.size()) + " entries, the image " +
                  std::to_string(pixels) + " pixels");
    }
    for (size_t p = 0; p < pixels; ++p) {
      const uint8_t label = images[i].labels[p];
      if (label == kUnlabelledPixel) continue;
      if (label >= class_count) {
        return fail("pixel " + std::to_string(p) + " has label " + std::to_string(label) +
                    ", neither a class (0.." + std::to_string(class_count - 1) +
                    ") nor kUnlabelledPixel");
      }
      ++labelled;
    }
  }
  if (labelled == 0) return Error{"", 0, "part forest training: no labelled pixel in any image"};
  return {};
}

}  // namespace

Result<PartForest> PartForest::Train(const std::vector<PartTrainingImage>& images,
                                     const PartForestOptions& options) {
  if (Status checked = CheckOptions(options); !checked.ok()) return checked.error();
  if (Status checked = CheckImages(images, options.class_count); !checked.ok()) {
    return checked.error();
  }
  ForestTrainer trainer(images, options);
  return PartForest(options.class_count, trainer.Run());
}

}  // namespace vt::vision
