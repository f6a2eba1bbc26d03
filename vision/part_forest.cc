#include "vision/part_forest.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <utility>

#include "vision/part_forest_probe.h"

namespace vt::vision {
namespace {

using part_forest_internal::Offsets;
using part_forest_internal::ProbeImage;
using part_forest_internal::ProbeOrigin;
using part_forest_internal::Response;
using part_forest_internal::V4f;
using part_forest_internal::WalkLeaves;
using part_forest_internal::WalkLeavesAvx2;

// Whether `image` can be read: a size of 1..65535 each way (so pixel indices fit 32 bits) and as
// many pixels as it says. Nothing is read of any other image.
bool Readable(const DepthImage& image) {
  return image.width() > 0 && image.height() > 0 && image.width() <= 65535 &&
         image.height() <= 65535 &&
         image.depth_mm.size() ==
             static_cast<size_t>(image.width()) * static_cast<size_t>(image.height());
}

// The leaf of `tree` that the pixel at `at` reaches.
inline size_t LeafOf(const PartForestTree& tree, const ProbeImage& image, const ProbeOrigin& at) {
  if (tree.splits.empty()) return 0;
  const PartForestSplit* splits = tree.splits.data();
  int32_t node = 0;
  while (node >= 0) {
    const PartForestSplit& split = splits[node];
    node = Response(image, at, Offsets(split)) < split.threshold_mm ? split.left : split.right;
  }
  return static_cast<size_t>(~node);
}

// Adds row `leaf` of a leaf_count x count table to `sum`, four classes at a time.
inline void AddRow(const float* table, size_t leaf, size_t count, float* sum) {
  const float* row = table + leaf * count;
  size_t c = 0;
  for (; c + 4 <= count; c += 4) {
    V4f a;
    V4f b;
    std::memcpy(&a, sum + c, sizeof a);
    std::memcpy(&b, row + c, sizeof b);
    a += b;
    std::memcpy(sum + c, &a, sizeof a);
  }
  for (; c < count; ++c) sum[c] += row[c];
}

}  // namespace

PartForest::PartForest(int class_count, std::vector<PartForestTree> trees)
    : class_count_(class_count), trees_(std::move(trees)) {
  const size_t classes = static_cast<size_t>(class_count_);
  posteriors_.reserve(trees_.size());
  for (const PartForestTree& tree : trees_) {
    std::vector<float> table(tree.leaf_count() * classes, 0.0f);
    for (size_t leaf = 0; leaf < tree.leaf_count(); ++leaf) {
      uint32_t sum = 0;
      for (uint32_t e = tree.leaf_begin[leaf]; e < tree.leaf_begin[leaf + 1]; ++e) {
        sum += tree.leaf_entries[e].weight;
      }
      for (uint32_t e = tree.leaf_begin[leaf]; e < tree.leaf_begin[leaf + 1]; ++e) {
        const PartLeafEntry& entry = tree.leaf_entries[e];
        table[leaf * classes + entry.part] =
            static_cast<float>(static_cast<double>(entry.weight) / sum);
      }
    }
    posteriors_.push_back(std::move(table));
  }
}

size_t PartForest::node_count() const {
  size_t count = 0;
  for (const PartForestTree& tree : trees_) count += tree.splits.size() + tree.leaf_count();
  return count;
}

int PartForest::depth() const {
  int deepest = 0;
  for (const PartForestTree& tree : trees_) {
    if (tree.splits.empty()) continue;
    // Children come after their parents, so one forward pass gives every node's depth.
    std::vector<int> depth(tree.splits.size(), 0);
    for (size_t i = 0; i < tree.splits.size(); ++i) {
      for (const int32_t child : {tree.splits[i].left, tree.splits[i].right}) {
        if (child >= 0) {
          depth[static_cast<size_t>(child)] = depth[i] + 1;
        } else {
          deepest = std::max(deepest, depth[i] + 1);
        }
      }
    }
  }
  return deepest;
}

void PartForest::Classify(const DepthImage& image, int u, int v, float* posterior) const {
  const size_t classes = static_cast<size_t>(class_count_);
  std::fill(posterior, posterior + classes, 0.0f);
  if (!Readable(image) || u < 0 || v < 0 || u >= image.width() || v >= image.height()) return;
  const ProbeImage probe_image = ProbeImage::Of(image);
  const ProbeOrigin at = ProbeOrigin::At(probe_image, u, v);
  for (size_t t = 0; t < trees_.size(); ++t) {
    AddRow(posteriors_[t].data(), LeafOf(trees_[t], probe_image, at), classes, posterior);
  }
  const float mean = 1.0f / static_cast<float>(trees_.size());
  for (size_t c = 0; c < classes; ++c) posterior[c] *= mean;
}

void PartForest::ClassifyPixels(const DepthImage& image, const std::vector<int>& pixels,
                                std::vector<float>* out) const {
  const size_t classes = static_cast<size_t>(class_count_);
  out->assign(pixels.size() * classes, 0.0f);
  if (!Readable(image)) return;
  const ProbeImage probe_image = ProbeImage::Of(image);
  const int width = image.width();
  const int size = width * image.height();
  float* sums = out->data();
  // Pixels go in blocks: their probe origins are found once, then walked down each tree in turn,
  // each tree's row added in Classify's order, so both give the same floats.
  constexpr size_t kBlock = 256;
  std::array<ProbeOrigin, kBlock> origins;
  std::array<uint32_t, kBlock> slots;  // The block's pixels' indices in `pixels`.
  std::array<uint32_t, kBlock> leaves;
  for (size_t first = 0; first < pixels.size();) {
    uint32_t count = 0;
    for (; first < pixels.size() && count < kBlock; ++first) {
      const int pixel = pixels[first];
      if (pixel < 0 || pixel >= size) continue;  // Outside the image: zeros.
      origins[count] = ProbeOrigin::At(probe_image, pixel % width, pixel / width);
      slots[count++] = static_cast<uint32_t>(first);
    }
    for (size_t t = 0; t < trees_.size(); ++t) {
      const std::vector<PartForestSplit>& splits = trees_[t].splits;
      if (splits.empty()) {
        std::fill(leaves.begin(), leaves.begin() + count, 0u);
      } else if (!WalkLeavesAvx2(probe_image, splits.data(), splits.size(), origins.data(), count,
                                 leaves.data())) {
        WalkLeaves(probe_image, splits.data(), origins.data(), count, leaves.data());
      }
      for (uint32_t p = 0; p < count; ++p) {
        AddRow(posteriors_[t].data(), leaves[p], classes, sums + slots[p] * classes);
      }
    }
  }
  const float mean = 1.0f / static_cast<float>(trees_.size());
  for (float& sum : *out) sum *= mean;
}

namespace part_forest_internal {

void WalkLeaves(const ProbeImage& image, const PartForestSplit* splits, const ProbeOrigin* origins,
                uint32_t count, uint32_t* leaves) {
  // A walk is a chain of dependent loads (the node, the depths its probes read, the child), so
  // kLanes walks go on at once, a lane taking the next pixel when its walk ends, and the processor
  // overlaps their chains (4 lanes: 1.5 times faster than one; more gained nothing measured).
  constexpr int kLanes = 8;
  std::array<int32_t, kLanes> node;
  std::array<uint32_t, kLanes> pixel;
  uint32_t next = 0;
  int active = 0;
  for (; active < kLanes && next < count; ++active) {
    node[static_cast<size_t>(active)] = 0;
    pixel[static_cast<size_t>(active)] = next++;
  }
  while (active > 0) {
    for (int lane = 0; lane < active; ++lane) {
      const size_t l = static_cast<size_t>(lane);
      const PartForestSplit& split = splits[node[l]];
      node[l] = Response(image, origins[pixel[l]], Offsets(split)) < split.threshold_mm
                    ? split.left
                    : split.right;
      if (node[l] >= 0) continue;
      leaves[pixel[l]] = ~static_cast<uint32_t>(node[l]);
      if (next < count) {
        node[l] = 0;
        pixel[l] = next++;
        continue;
      }
      // None left: the last lane takes this one's place (it has not stepped this round).
      --active;
      node[l] = node[static_cast<size_t>(active)];
      pixel[l] = pixel[static_cast<size_t>(active)];
      --lane;
    }
  }
}

}  // namespace part_forest_internal

}  // namespace vt::vision
