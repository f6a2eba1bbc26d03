#include "vision/oni_writer.h"

#include <cmath>
#include <cstring>
#include <fstream>

namespace vt::vision {
namespace {

// Record types and ids of the format (OniDataRecords.h).
constexpr uint32_t kRecordMagic = 0x0052494E;  // "NIR\0"
constexpr uint32_t kIntProperty = 0x03;
constexpr uint32_t kRealProperty = 0x04;
constexpr uint32_t kGeneralProperty = 0x06;
constexpr uint32_t kNodeRemoved = 0x07;
constexpr uint32_t kNodeDataBegin = 0x08;
constexpr uint32_t kNodeStateReady = 0x09;
constexpr uint32_t kNewData = 0x0A;
constexpr uint32_t kEnd = 0x0B;
constexpr uint32_t kNodeAdded = 0x0D;
constexpr uint32_t kSeekTable = 0x0E;
constexpr uint32_t kNodeTypeDepth = 2;
constexpr uint32_t kCodecUncompressed = 'N' | ('O' << 8) | ('N' << 16) | (uint32_t{'E'} << 24);
constexpr uint32_t kNodeId = 1;
constexpr size_t kRecordHeaderSize = 28;  // magic, type, node, fields, payload (u32), undo (u64).
constexpr uint64_t kOniPixelFormatDepth1Mm = 100;
constexpr uint64_t kXnPixelFormatGray16 = 4;
constexpr uint16_t kMaxDepthMm = 10000;

// Little-endian byte writer (the format is the x86 memory image of packed structs).
class Bytes {
 public:
  template <typename T>
  void Put(T value) {
    PutRaw(&value, sizeof(T));
  }
  void PutRaw(const void* data, size_t size) {
    const size_t at = data_.size();
    data_.resize(at + size);
    if (size > 0) std::memcpy(data_.data() + at, data, size);
  }
  void PutString(const std::string& s) {
    Put(static_cast<uint32_t>(s.size() + 1));
    PutRaw(s.c_str(), s.size() + 1);
  }
  template <typename T>
  void PatchAt(size_t offset, T value) {
    std::memcpy(data_.data() + offset, &value, sizeof(T));
  }
  size_t size() const { return data_.size(); }
  std::vector<uint8_t>& data() { return data_; }

 private:
  std::vector<uint8_t> data_;
};

// Starts a record; returns its offset. Its fields size is patched by EndFields.
size_t BeginRecord(Bytes* out, uint32_t type, uint32_t node, uint64_t undo) {
  const size_t start = out->size();
  out->Put(kRecordMagic);
  out->Put(type);
  out->Put(node);
  out->Put(static_cast<uint32_t>(kRecordHeaderSize));  // fieldsSize, patched below.
  out->Put(uint32_t{0});                               // payloadSize.
  out->Put(undo);
  return start;
}
void EndFields(Bytes* out, size_t start, uint32_t payload_size = 0) {
  out->PatchAt(start + 12, static_cast<uint32_t>(out->size() - start - payload_size));
  out->PatchAt(start + 16, payload_size);
}

void GeneralProperty(Bytes* out, uint32_t type, const std::string& name, const void* data,
                     uint32_t size) {
  const size_t start = BeginRecord(out, type, kNodeId, 0);
  out->PutString(name);
  out->Put(size);
  out->PutRaw(data, size);
  EndFields(out, start);
}
void IntProperty(Bytes* out, const std::string& name, uint64_t value) {
  GeneralProperty(out, kIntProperty, name, &value, sizeof value);
}

void NodeAdded(Bytes* out, uint32_t frames, uint64_t max_ts, uint64_t seek_table_pos) {
  const size_t start = BeginRecord(out, kNodeAdded, kNodeId, 0);
  out->PutString("Depth");
  out->Put(kNodeTypeDepth);
  out->Put(kCodecUncompressed);
  out->Put(frames);
  out->Put(uint64_t{0});  // Min timestamp.
  out->Put(max_ts);
  out->Put(seek_table_pos);
  EndFields(out, start);
}

}  // namespace

Result<std::vector<uint8_t>> EncodeOni(const std::vector<DepthImage>& frames, int fps) {
  if (frames.empty()) return Error{"", 0, "no depth frames to write"};
  if (fps < 1 || fps > 120) return Error{"", 0, "fps must be 1..120, got " + std::to_string(fps)};
  const DepthIntrinsics& k = frames.front().intrinsics;
  const size_t pixels = static_cast<size_t>(k.width) * k.height;
  if (k.width <= 0 || k.height <= 0 || k.width > 65535 || k.height > 65535) {
    return Error{"", 0, "bad frame size"};
  }
  for (size_t i = 0; i < frames.size(); ++i) {
    const auto& f = frames[i];
    if (f.width() != k.width || f.height() != k.height || f.depth_mm.size() != pixels) {
      return Error{"", 0, "frame " + std::to_string(i) + " differs in size from frame 0"};
    }
    if (i > 0 && f.timestamp_us < frames[i - 1].timestamp_us) {
      return Error{
          "", 0,
          "frame " + std::to_string(i) + " is stamped before frame " + std::to_string(i - 1)};
    }
  }
  const auto frame_count = static_cast<uint32_t>(frames.size());
  const uint64_t base_ts = frames.front().timestamp_us;
  const uint64_t max_ts = frames.back().timestamp_us - base_ts;
  Bytes out;
  // File header: identity, version 1.0.1.0, max timestamp, max node id.
  out.PutRaw("NI10", 4);
  out.Put(uint8_t{1});
  out.Put(uint8_t{0});
  out.Put(uint16_t{1});
  out.Put(uint32_t{0});
  out.Put(max_ts);
  out.Put(kNodeId);

  const size_t node_added_pos = out.size();
  NodeAdded(&out, frame_count, max_ts, 0);  // Seek table position patched at the end.
  const auto frame_bytes = static_cast<uint32_t>(pixels * sizeof(uint16_t));
  IntProperty(&out, "oniRequiredFrameSize", frame_bytes);
  IntProperty(&out, "xnIsGenerating", 1);
  IntProperty(&out, "xnDeviceMaxDepth", kMaxDepthMm);
  IntProperty(&out, "xnSupportedMapOutputModesCount", 1);
  const uint32_t mode[3] = {static_cast<uint32_t>(k.width), static_cast<uint32_t>(k.height),
                            static_cast<uint32_t>(fps)};
  GeneralProperty(&out, kGeneralProperty, "xnSupportedMapOutputModes", mode, sizeof mode);
  GeneralProperty(&out, kGeneralProperty, "xnMapOutputMode", mode, sizeof mode);
  const uint32_t supported_formats = 1u << 3;  // Bit field: m_bGrayscale16Bit.
  GeneralProperty(&out, kGeneralProperty, "xnSupportedPixelFormats", &supported_formats,
                  sizeof supported_formats);
  IntProperty(&out, "xnPixelFormat", kXnPixelFormatGray16);
  IntProperty(&out, "oniPixelFormat", kOniPixelFormatDepth1Mm);
  const double fov[2] = {k.hfov_rad, k.vfov_rad};
  GeneralProperty(&out, kGeneralProperty, "xnFOV", fov, sizeof fov);
  // The player plays no frame without a cropping record (enabled, x, y, width, height).
  IntProperty(&out, "Cropping", 1);
  Bytes cropping;
  cropping.Put(int32_t{0});
  cropping.Put(uint16_t{0});
  cropping.Put(uint16_t{0});
  cropping.Put(static_cast<uint16_t>(k.width));
  cropping.Put(static_cast<uint16_t>(k.height));
  GeneralProperty(&out, kGeneralProperty, "xnCropping", cropping.data().data(),
                  static_cast<uint32_t>(cropping.size()));
  IntProperty(&out, "Mirror", 1);
  IntProperty(&out, "xnMirror", 0);
  (void)kRealProperty;

  size_t start = BeginRecord(&out, kNodeStateReady, kNodeId, 0);
  EndFields(&out, start);
  start = BeginRecord(&out, kNodeDataBegin, kNodeId, 0);
  out.Put(frame_count);
  out.Put(max_ts);
  EndFields(&out, start);

  std::vector<uint64_t> frame_pos(frames.size());
  uint64_t previous = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    frame_pos[i] = out.size();
    start = BeginRecord(&out, kNewData, kNodeId, previous);
    out.Put(frames[i].timestamp_us - base_ts);
    out.Put(static_cast<uint32_t>(i + 1));  // Frame numbers start at 1.
    const size_t fields_end = out.size();
    out.PutRaw(frames[i].depth_mm.data(), frame_bytes);
    out.PatchAt(start + 12, static_cast<uint32_t>(fields_end - start));
    out.PatchAt(start + 16, frame_bytes);
    previous = frame_pos[i];
  }

  start = BeginRecord(&out, kNodeRemoved, kNodeId, node_added_pos);
  EndFields(&out, start);
  const uint64_t seek_table_pos = out.size();
  start = BeginRecord(&out, kSeekTable, kNodeId, 0);
  const size_t seek_fields_end = out.size();
  // Entry 0 is empty (frames count from 1): timestamp u64, configuration u32, position u64.
  out.Put(uint64_t{0});
  out.Put(uint32_t{0});
  out.Put(uint64_t{0});
  for (size_t i = 0; i < frames.size(); ++i) {
    out.Put(frames[i].timestamp_us - base_ts);
    out.Put(uint32_t{0});
    out.Put(frame_pos[i]);
  }
  out.PatchAt(start + 12, static_cast<uint32_t>(seek_fields_end - start));
  out.PatchAt(start + 16, static_cast<uint32_t>(out.size() - seek_fields_end));
  start = BeginRecord(&out, kEnd, 0, 0);
  EndFields(&out, start);

  // The node-added record again, now with the seek table's position (same size, in place).
  Bytes patched;
  NodeAdded(&patched, frame_count, max_ts, seek_table_pos);
  std::memcpy(out.data().data() + node_added_pos, patched.data().data(), patched.size());
  return std::move(out.data());
}

Status WriteOniFile(const std::string& path, const std::vector<DepthImage>& frames, int fps) {
  auto bytes = EncodeOni(frames, fps);
  if (!bytes.ok()) return Error{path, 0, bytes.error().reason};
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) return Error{path, 0, "cannot open for writing"};
  file.write(reinterpret_cast<const char*>(bytes->data()),
             static_cast<std::streamsize>(bytes->size()));
  file.close();
  if (!file) return Error{path, 0, "write failed"};
  return {};
}

}  // namespace vt::vision
