#include "vision/part_forest_file.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "base/c_handle.h"
#include "base/errno_text.h"
#include "base/replace_file.h"
#include "vision/part_forest.h"

namespace vt::vision {
namespace {

constexpr std::array<uint32_t, 256> kCrcTable = [] {
  std::array<uint32_t, 256> table{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t crc = i;
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ ((crc & 1u) ? 0xEDB88320u : 0u);
    table[i] = crc;
  }
  return table;
}();

class Writer {
 public:
  void U8(uint8_t value) { bytes_.push_back(value); }
  void U16(uint16_t value) {
    for (int shift = 0; shift < 16; shift += 8) U8(static_cast<uint8_t>(value >> shift));
  }
  void U32(uint32_t value) {
    for (int shift = 0; shift < 32; shift += 8) U8(static_cast<uint8_t>(value >> shift));
  }
  void I16(int16_t value) { U16(static_cast<uint16_t>(value)); }
  void I32(int32_t value) { U32(static_cast<uint32_t>(value)); }
  void F32(float value) {
    uint32_t bits = 0;
    std::memcpy(&bits, &value, sizeof bits);
    U32(bits);
  }
  void Text(const std::string& text) { bytes_.insert(bytes_.end(), text.begin(), text.end()); }
  std::vector<uint8_t>& bytes() { return bytes_; }

 private:
  std::vector<uint8_t> bytes_;
};

// Reads little-endian values at `at`; the caller checks Left() first.
class Reader {
 public:
  Reader(const uint8_t* data, size_t size) : data_(data), size_(size) {}

  size_t at() const { return at_; }
  size_t Left() const { return size_ - at_; }
  uint8_t U8() { return data_[at_++]; }
  uint16_t U16() {
    const uint16_t value = static_cast<uint16_t>(data_[at_] | (data_[at_ + 1] << 8));
    at_ += 2;
    return value;
  }
  uint32_t U32() {
    uint32_t value = 0;
    for (int i = 3; i >= 0; --i) value = (value << 8) | data_[at_ + static_cast<size_t>(i)];
    at_ += 4;
    return value;
  }
  int16_t I16() { return static_cast<int16_t>(U16()); }
  int32_t I32() { return static_cast<int32_t>(U32()); }
  float F32() {
    const uint32_t bits = U32();
    float value = 0.0f;
    std::memcpy(&value, &bits, sizeof value);
    return value;
  }
  std::string Text(size_t length) {
    std::string text(reinterpret_cast<const char*>(data_ + at_), length);
    at_ += length;
    return text;
  }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t at_ = 0;
};

class ForestParser {
 public:
  ForestParser(const uint8_t* data, size_t size, const std::string& name)
      : data_(data), size_(size), name_(name), in_(data, size) {}

  // Fills class_count and trees, or returns why not.
  std::optional<Error> Run(int* class_count, std::vector<PartForestTree>* trees,
                           std::string* metadata) {
    if (size_ == 0) return Fail(0, "the file is empty");
    if (std::memcmp(data_, kPartForestMagic, std::min(size_, sizeof kPartForestMagic)) != 0) {
      return Fail(0, "not a part forest file (it does not start with \"VTFOREST\")");
    }
    if (size_ < kPartForestHeaderBytes + kPartForestChecksumBytes) {
      return Fail(size_, "truncated: the file is " + std::to_string(size_) +
                             " bytes, a part forest file at least " +
                             std::to_string(kPartForestHeaderBytes + kPartForestChecksumBytes));
    }
    in_.Text(sizeof kPartForestMagic);
    if (const uint32_t version = in_.U32(); version != kPartForestVersion) {
      return Fail(8, "unknown version " + std::to_string(version) + " (this build reads " +
                         std::to_string(kPartForestVersion) + ")");
    }
    const uint32_t classes = in_.U32();
    if (classes < kPartMinClasses || classes > kPartMaxClasses) {
      return Fail(12, "class count " + std::to_string(classes) + " is outside " +
                          std::to_string(kPartMinClasses) + ".." + std::to_string(kPartMaxClasses));
    }
    classes_ = classes;
    const uint32_t tree_count = in_.U32();
    if (tree_count < 1 || tree_count > kPartMaxTrees) {
      return Fail(16, "tree count " + std::to_string(tree_count) + " is outside 1.." +
                          std::to_string(kPartMaxTrees));
    }
    const uint32_t metadata_length = in_.U32();
    if (metadata_length > kPartForestMaxMetadataBytes) {
      return Fail(20, "metadata length " + std::to_string(metadata_length) + " is over " +
                          std::to_string(kPartForestMaxMetadataBytes));
    }
    if (in_.Left() < metadata_length) {
      return Truncated("the metadata's " + std::to_string(metadata_length) + " bytes");
    }
    *metadata = in_.Text(metadata_length);
    for (uint32_t t = 0; t < tree_count; ++t) {
      PartForestTree tree;
      if (std::optional<Error> error = ReadTree(static_cast<int>(t), &tree)) return error;
      trees->push_back(std::move(tree));
    }
    if (in_.Left() < kPartForestChecksumBytes) return Truncated("the 4-byte checksum");
    if (in_.Left() > kPartForestChecksumBytes) {
      const size_t extra = in_.Left() - kPartForestChecksumBytes;
      return Fail(in_.at(), std::to_string(extra) + (extra == 1 ? " byte" : " bytes") +
                                " after the last tree, where only the 4-byte checksum belongs");
    }
    const size_t body = in_.at();
    const uint32_t stored = in_.U32();
    const uint32_t computed = PartForestChecksum(data_, body);
    if (stored != computed) {
      return Fail(body, "checksum " + Hex(stored) + " does not match the contents' " +
                            Hex(computed) + " (the file is damaged)");
    }
    *class_count = static_cast<int>(classes);
    return std::nullopt;
  }

 private:
  static std::string Hex(uint32_t value) {
    char text[16];
    std::snprintf(text, sizeof text, "0x%08x", value);
    return text;
  }

  Error Fail(size_t offset, const std::string& why) const {
    return Error{name_, 0, "byte " + std::to_string(offset) + ": " + where_ + why};
  }
  Error Truncated(const std::string& what) const {
    return Fail(size_, "truncated: the file ends before " + what + " (byte " +
                           std::to_string(in_.at()) + " on)");
  }

  std::optional<Error> ReadTree(int t, PartForestTree* tree) {
    where_ = "tree " + std::to_string(t) + ": ";
    const size_t tree_at = in_.at();
    if (in_.Left() < kPartForestTreeHeaderBytes) return Truncated("the tree's node counts");
    const uint32_t split_count = in_.U32();
    const uint32_t leaf_count = in_.U32();
    // Checked against what is left before anything is allocated for it.
    if (split_count > in_.Left() / kPartForestSplitBytes) {
      return Truncated("its " + std::to_string(split_count) + " split nodes");
    }
    if (leaf_count != split_count + 1) {
      return Fail(tree_at + 4, std::to_string(split_count) + " split nodes and " +
                                   std::to_string(leaf_count) +
                                   " leaves; a binary tree has one leaf more");
    }
    std::vector<uint8_t> split_parents(split_count, 0);
    std::vector<uint8_t> leaf_parents(leaf_count, 0);
    tree->splits.resize(split_count);
    for (uint32_t i = 0; i < split_count; ++i) {
      const size_t at = in_.at();
      PartForestSplit& split = tree->splits[i];
      split.u_x = in_.F32();
      split.u_y = in_.F32();
      split.v_x = in_.F32();
      split.v_y = in_.F32();
      split.left = in_.I32();
      split.right = in_.I32();
      split.threshold_mm = in_.I16();
      const uint16_t reserved = in_.U16();
      const std::string node = "split node " + std::to_string(i) + ": ";
      const float offsets[] = {split.u_x, split.u_y, split.v_x, split.v_y};
      for (size_t k = 0; k < 4; ++k) {
        if (!(std::fabs(offsets[k]) <= kPartMaxOffsetM)) {
          return Fail(at + 4 * k, node + "probe offset " + std::to_string(offsets[k]) +
                                      " is not a number within +-10 m");
        }
      }
      struct Child {
        int32_t child;
        const char* side;
        size_t at;
      };
      for (const auto& [child, side, child_at] :
           {Child{split.left, "left", at + 16}, Child{split.right, "right", at + 20}}) {
        if (child >= 0) {
          if (static_cast<uint32_t>(child) <= i) {
            return Fail(child_at, node + side + " child " + std::to_string(child) +
                                      " points backwards (a child comes after its parent)");
          }
          if (static_cast<uint32_t>(child) >= split_count) {
            return Fail(child_at, node + side + " child " + std::to_string(child) +
                                      " is outside the tree's " + std::to_string(split_count) +
                                      " split nodes");
          }
          if (split_parents[static_cast<size_t>(child)]++ != 0) {
            return Fail(child_at,
                        node + side + " child " + std::to_string(child) + " already has a parent");
          }
        } else {
          const uint32_t leaf = ~static_cast<uint32_t>(child);
          if (leaf >= leaf_count) {
            return Fail(child_at, node + side + " leaf " + std::to_string(leaf) +
                                      " is outside the tree's " + std::to_string(leaf_count) +
                                      " leaves");
          }
          if (leaf_parents[leaf]++ != 0) {
            return Fail(child_at,
                        node + side + " leaf " + std::to_string(leaf) + " already has a parent");
          }
        }
      }
      if (reserved != 0) return Fail(at + 26, node + "reserved bytes are not 0");
    }
    for (uint32_t i = 1; i < split_count; ++i) {
      if (split_parents[i] == 0) {
        return Fail(tree_at, "split node " + std::to_string(i) + " is no node's child");
      }
    }
    for (uint32_t i = 0; split_count > 0 && i < leaf_count; ++i) {
      if (leaf_parents[i] == 0) {
        return Fail(tree_at, "leaf " + std::to_string(i) + " is no node's child");
      }
    }
    // The smallest leaf is 4 bytes: checked before the table is allocated.
    if (leaf_count > in_.Left() / 4) {
      return Truncated("its " + std::to_string(leaf_count) + " leaves");
    }
    tree->leaf_begin.reserve(leaf_count + 1);
    for (uint32_t leaf = 0; leaf < leaf_count; ++leaf) {
      const size_t at = in_.at();
      const std::string node = "leaf " + std::to_string(leaf) + ": ";
      if (in_.Left() < 1) return Truncated("leaf " + std::to_string(leaf));
      const uint8_t entries = in_.U8();
      if (entries < 1 || entries > classes_) {
        return Fail(at, node + std::to_string(entries) + " entries, outside 1.." +
                            std::to_string(classes_));
      }
      if (in_.Left() < size_t{3} * entries) return Truncated("leaf " + std::to_string(leaf));
      int previous = -1;
      for (uint8_t e = 0; e < entries; ++e) {
        const size_t entry_at = in_.at();
        PartLeafEntry entry;
        entry.part = in_.U8();
        entry.weight = in_.U16();
        if (entry.part >= classes_ || entry.part <= previous) {
          return Fail(entry_at, node + "class " + std::to_string(entry.part) +
                                    (entry.part >= classes_ ? " is outside the classes"
                                                            : " does not ascend"));
        }
        if (entry.weight == 0) {
          return Fail(entry_at + 1, node + "class " + std::to_string(entry.part) +
                                        " has weight 0 (only nonzero weights are stored)");
        }
        previous = entry.part;
        tree->leaf_entries.push_back(entry);
      }
      tree->leaf_begin.push_back(static_cast<uint32_t>(tree->leaf_entries.size()));
    }
    where_.clear();
    return std::nullopt;
  }

  const uint8_t* data_;
  size_t size_;
  const std::string& name_;
  Reader in_;
  uint32_t classes_ = 0;
  std::string where_;  // "tree 2: " while a tree is read.
};

}  // namespace

uint32_t PartForestChecksum(const uint8_t* data, size_t size) {
  uint32_t crc = 0xFFFFFFFFu;
  for (size_t i = 0; i < size; ++i) crc = kCrcTable[(crc ^ data[i]) & 0xFFu] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFu;
}

std::vector<uint8_t> PartForest::Serialize() const {
  Writer out;
  for (const char c : kPartForestMagic) out.U8(static_cast<uint8_t>(c));
  out.U32(kPartForestVersion);
  out.U32(static_cast<uint32_t>(class_count_));
  out.U32(static_cast<uint32_t>(trees_.size()));
  out.U32(static_cast<uint32_t>(metadata.size()));
  out.Text(metadata);
  for (const PartForestTree& tree : trees_) {
    out.U32(static_cast<uint32_t>(tree.splits.size()));
    out.U32(static_cast<uint32_t>(tree.leaf_count()));
    for (const PartForestSplit& split : tree.splits) {
      out.F32(split.u_x);
      out.F32(split.u_y);
      out.F32(split.v_x);
      out.F32(split.v_y);
      out.I32(split.left);
      out.I32(split.right);
      out.I16(split.threshold_mm);
      out.U16(0);
    }
    for (size_t leaf = 0; leaf < tree.leaf_count(); ++leaf) {
      out.U8(static_cast<uint8_t>(tree.leaf_begin[leaf + 1] - tree.leaf_begin[leaf]));
      for (uint32_t e = tree.leaf_begin[leaf]; e < tree.leaf_begin[leaf + 1]; ++e) {
        out.U8(tree.leaf_entries[e].part);
        out.U16(tree.leaf_entries[e].weight);
      }
    }
  }
  out.U32(PartForestChecksum(out.bytes().data(), out.bytes().size()));
  return std::move(out.bytes());
}

Result<PartForest> PartForest::Parse(const uint8_t* data, size_t size, const std::string& name) {
  int class_count = 0;
  std::vector<PartForestTree> trees;
  std::string text;
  if (std::optional<Error> error =
          ForestParser(data, size, name).Run(&class_count, &trees, &text)) {
    return *error;
  }
  PartForest forest(class_count, std::move(trees));
  forest.metadata = std::move(text);
  return forest;
}

Status PartForest::Save(const std::string& path) const {
  if (metadata.size() > kPartForestMaxMetadataBytes) {
    return Error{path, 0,
                 "cannot write: metadata of " + std::to_string(metadata.size()) +
                     " bytes is over the format's " + std::to_string(kPartForestMaxMetadataBytes)};
  }
  const std::vector<uint8_t> bytes = Serialize();
  return ReplaceFile(path,
                     std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

Result<PartForest> PartForest::Load(const std::string& path) {
  UniqueFile file(std::fopen(path.c_str(), "rb"));
  if (file == nullptr) return Error{path, 0, "cannot open: " + ErrnoText(errno)};
  std::error_code ec;
  const uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return Error{path, 0, "cannot read: " + ec.message()};
  if (size > kPartForestMaxFileBytes) {
    return Error{path, 0,
                 "is " + std::to_string(size) + " bytes, over the " +
                     std::to_string(kPartForestMaxFileBytes) + " a part forest may have"};
  }
  std::vector<uint8_t> bytes(static_cast<size_t>(size));
  if (std::fread(bytes.data(), 1, bytes.size(), file.get()) != bytes.size() ||
      std::ferror(file.get())) {
    return Error{path, 0, "cannot read: " + ErrnoText(errno)};
  }
  return Parse(bytes.data(), bytes.size(), path);
}

}  // namespace vt::vision
