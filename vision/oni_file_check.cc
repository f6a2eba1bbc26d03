#include "vision/oni_file_check.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numbers>
#include <optional>
#include <vector>

namespace vt::vision {
namespace {

// The format's constants (OpenNI2 Source/Core/OniDataRecords.h, as vision/oni_writer.cc writes).
constexpr size_t kFileHeaderSize = 24;  // magic[4], version (u8 u8 u16 u32), max ts u64, max id u32
constexpr uint32_t kRecordHeaderSize = 28;     // magic, type, node, fields, payload (u32), undo u64
constexpr uint32_t kRecordMagic = 0x0052494E;  // "NIR\0"
constexpr uint32_t kNodeTypeDepth = 2;
constexpr uint32_t kCodecUncompressed = 'N' | ('O' << 8) | ('N' << 16) | (uint32_t{'E'} << 24);
constexpr uint64_t kOniPixelFormatDepth1Mm = 100;
// The driver's name buffers (XN_MAX_NAME_LENGTH), the terminating NUL included.
constexpr uint32_t kMaxNameLength = 80;
// The driver's frame buffer holds 1600x1200 at 3 bytes a pixel (PlayerNode::DATA_MAX_SIZE).
constexpr int kMaxWidth = 1600;
constexpr int kMaxHeight = 1200;
constexpr int kMaxFps = 120;
constexpr uint64_t kSeekEntrySize = 20;  // timestamp u64, configuration u32, position u64
constexpr uint32_t kMaxSupportedModes = 64;
constexpr uint32_t kVideoModeSize = 12;  // x, y, fps (u32)

enum RecordType : uint32_t {
  kNodeAdded1004 = 0x02,
  kIntProperty = 0x03,
  kRealProperty = 0x04,
  kStringProperty = 0x05,
  kGeneralProperty = 0x06,
  kNodeRemoved = 0x07,
  kNodeDataBegin = 0x08,
  kNodeStateReady = 0x09,
  kNewData = 0x0A,
  kEnd = 0x0B,
  kNodeAdded1005 = 0x0C,
  kNodeAdded = 0x0D,
  kSeekTable = 0x0E,
};

std::string TypeName(uint32_t type) {
  switch (type) {
    case kNodeAdded1004:
      return "node added, 1.0.0.4";
    case kIntProperty:
      return "int property";
    case kRealProperty:
      return "real property";
    case kStringProperty:
      return "string property";
    case kGeneralProperty:
      return "general property";
    case kNodeRemoved:
      return "node removed";
    case kNodeDataBegin:
      return "data begin";
    case kNodeStateReady:
      return "state ready";
    case kNewData:
      return "new data";
    case kEnd:
      return "end";
    case kNodeAdded1005:
      return "node added, 1.0.0.5";
    case kNodeAdded:
      return "node added";
    case kSeekTable:
      return "seek table";
    default:
      return "type " + std::to_string(type);
  }
}

// Random access to the bytes being checked: memory for the fuzzer, a file for the product (so a
// long recording's frames are skipped, not loaded).
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  virtual uint64_t size() const = 0;
  // Copies `n` bytes at `offset` into `out`; false when they are not all there.
  virtual bool Read(uint64_t offset, void* out, size_t n) = 0;
};

class SpanSource final : public ByteSource {
 public:
  explicit SpanSource(std::span<const uint8_t> bytes) : bytes_(bytes) {}
  uint64_t size() const override { return bytes_.size(); }
  bool Read(uint64_t offset, void* out, size_t n) override {
    if (offset > bytes_.size() || n > bytes_.size() - offset) return false;
    if (n > 0) std::memcpy(out, bytes_.data() + offset, n);
    return true;
  }

 private:
  std::span<const uint8_t> bytes_;
};

class FileSource final : public ByteSource {
 public:
  FileSource(std::ifstream* in, uint64_t size) : in_(in), size_(size) {}
  uint64_t size() const override { return size_; }
  bool Read(uint64_t offset, void* out, size_t n) override {
    if (offset > size_ || n > size_ - offset) return false;
    in_->seekg(static_cast<std::streamoff>(offset));
    in_->read(static_cast<char*>(out), static_cast<std::streamsize>(n));
    return in_->good();
  }

 private:
  std::ifstream* in_;
  uint64_t size_;
};

// A record's fields after its header, decoded in order; every getter fails rather than read
// past their end.
class FieldReader {
 public:
  explicit FieldReader(std::span<const uint8_t> bytes) : bytes_(bytes) {}
  template <typename T>
  bool Get(T* out) {
    if (bytes_.size() - at_ < sizeof(T)) return false;
    std::memcpy(out, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return true;
  }
  // A u32 length (the NUL included), then that many bytes ending in the only NUL.
  bool GetName(std::string* out) {
    uint32_t length = 0;
    if (!Get(&length) || length == 0 || length > kMaxNameLength) return false;
    if (bytes_.size() - at_ < length) return false;
    const auto* text = reinterpret_cast<const char*>(bytes_.data() + at_);
    if (text[length - 1] != '\0' || std::memchr(text, '\0', length - 1) != nullptr) return false;
    out->assign(text, length - 1);
    at_ += length;
    return true;
  }
  // A property's u32 data size, then its data; `data` views it.
  bool GetData(std::span<const uint8_t>* data) {
    uint32_t size = 0;
    if (!Get(&size) || bytes_.size() - at_ < size) return false;
    *data = bytes_.subspan(at_, size);
    at_ += size;
    return true;
  }
  bool done() const { return at_ == bytes_.size(); }
  size_t position() const { return at_; }
  size_t remaining() const { return bytes_.size() - at_; }

 private:
  std::span<const uint8_t> bytes_;
  size_t at_ = 0;
};

template <typename T>
T Load(std::span<const uint8_t> data, size_t at) {
  T value;
  std::memcpy(&value, data.data() + at, sizeof(T));
  return value;
}

// The one depth stream and what its records said so far.
struct DepthNode {
  uint32_t id = 0;
  uint32_t frames_declared = 0;
  uint64_t seek_table_pos = 0;
  // Where the node-added record holds seek_table_pos, for errors about it.
  uint64_t seek_table_pos_at = 0;
  bool ready = false;
  bool data_begun = false;
  bool removed = false;
  std::optional<uint32_t> data_begin_frames;
  // xnMapOutputMode, oniPixelFormat, xnCropping (enabled, x, y, width, height).
  int width = 0;
  int height = 0;
  int fps = 0;
  bool pixel_format_mm = false;
  bool has_cropping = false;
  bool cropping_enabled = false;
  int crop_x = 0, crop_y = 0, crop_width = 0, crop_height = 0;
  std::optional<uint64_t> required_frame_size;
  std::optional<uint64_t> supported_modes_count;
  // Offsets of frames 1, 2, ... and the last frame's timestamp.
  std::vector<uint64_t> frame_offsets;
  uint64_t last_timestamp = 0;
  std::optional<uint64_t> seek_table_at;
};

class OniChecker {
 public:
  OniChecker(ByteSource* source, std::string_view file) : source_(source), file_(file) {}

  Result<OniFileSummary> Run() {
    const uint64_t size = source_->size();
    if (size < kFileHeaderSize)
      return Fail(0, "file is " + std::to_string(size) + " bytes, shorter than the 24-byte header");
    uint8_t header[kFileHeaderSize];
    if (!source_->Read(0, header, sizeof header)) return Fail(0, "cannot read the header");
    if (std::memcmp(header, "NI10", 4) != 0) return Fail(0, "not an OpenNI2 recording (no NI10)");
    const std::span<const uint8_t> h(header, sizeof header);
    const auto major = Load<uint8_t>(h, 4), minor = Load<uint8_t>(h, 5);
    const auto maintenance = Load<uint16_t>(h, 6);
    const auto build = Load<uint32_t>(h, 8);
    if (major != 1 || minor != 0 || maintenance != 1 || build != 0) {
      return Fail(4, "unsupported version " + std::to_string(major) + "." + std::to_string(minor) +
                         "." + std::to_string(maintenance) + "." + std::to_string(build) +
                         " (only 1.0.1.0 is played)");
    }
    max_node_id_ = Load<uint32_t>(h, 20);
    if (max_node_id_ > kOniMaxNodeId) {
      return Fail(20, "max node id " + std::to_string(max_node_id_) + " is above " +
                          std::to_string(kOniMaxNodeId));
    }

    uint64_t at = kFileHeaderSize;
    for (int index = 0;; ++index) {
      if (at == size) return Fail(at, "file ends without an end record");
      std::optional<Error> error = CheckRecord(at, index, &at);
      if (error) return std::move(*error);
      if (ended_) break;
    }
    if (at != size) {
      return Fail(at, std::to_string(size - at) + " bytes after the end record");
    }
    return Finish(size);
  }

 private:
  Error Fail(uint64_t offset, const std::string& reason) const {
    return Error{std::string(file_), 0, "byte " + std::to_string(offset) + where_ + ": " + reason};
  }

  // Checks the record at `at`; on success sets `*next` to the byte after its payload.
  std::optional<Error> CheckRecord(uint64_t at, int index, uint64_t* next) {
    where_.clear();
    uint8_t raw[kRecordHeaderSize];
    if (!source_->Read(at, raw, sizeof raw)) {
      return Fail(at, "file ends inside a record header (record " + std::to_string(index) + ")");
    }
    const std::span<const uint8_t> h(raw, sizeof raw);
    const auto magic = Load<uint32_t>(h, 0);
    const auto type = Load<uint32_t>(h, 4);
    const auto node = Load<uint32_t>(h, 8);
    const auto fields_size = Load<uint32_t>(h, 12);
    const auto payload_size = Load<uint32_t>(h, 16);
    const auto undo = Load<uint64_t>(h, 20);
    where_ = ", record " + std::to_string(index) + " (" + TypeName(type) + ")";
    if (magic != kRecordMagic) return Fail(at, "bad record magic");
    if (fields_size < kRecordHeaderSize || fields_size > kOniMaxFieldsSize) {
      return Fail(at + 12, "fields size " + std::to_string(fields_size) + " is outside [28, " +
                               std::to_string(kOniMaxFieldsSize) + "]");
    }
    const uint64_t end = at + fields_size + payload_size;
    if (end > source_->size()) {
      return Fail(at, "record of " + std::to_string(fields_size + uint64_t{payload_size}) +
                          " bytes runs past the end of the file");
    }
    if (type != kEnd && node > max_node_id_) {
      return Fail(at + 8, "node id " + std::to_string(node) + " is above the header's max " +
                              std::to_string(max_node_id_));
    }
    if (undo != 0 && !std::binary_search(record_starts_.begin(), record_starts_.end(), undo)) {
      return Fail(at + 20, "undo position " + std::to_string(undo) +
                               " is not the start of an earlier record");
    }
    std::vector<uint8_t> fields(fields_size - kRecordHeaderSize);
    if (!source_->Read(at + kRecordHeaderSize, fields.data(), fields.size())) {
      return Fail(at, "cannot read the record's fields");
    }
    FieldReader reader(fields);
    record_starts_.push_back(at);
    const uint64_t fields_at = at + kRecordHeaderSize;
    std::optional<Error> error;
    switch (type) {
      case kNodeAdded:
        error = NodeAdded(fields_at, node, &reader);
        break;
      case kIntProperty:
      case kRealProperty:
      case kStringProperty:
      case kGeneralProperty:
        error = Property(fields_at, type, node, &reader);
        break;
      case kNodeStateReady:
        error = StateReady(at, node);
        break;
      case kNodeDataBegin:
        error = DataBegin(fields_at, node, &reader);
        break;
      case kNewData:
        error = NewData(at, node, payload_size, &reader);
        break;
      case kNodeRemoved:
        error = KnownNode(at, node);
        if (!error) depth_->removed = true;
        break;
      case kSeekTable:
        error = SeekTable(at, node, payload_size);
        break;
      case kEnd:
        ended_ = true;
        break;
      case kNodeAdded1004:
      case kNodeAdded1005:
        return Fail(at, "the node-added records of versions before 1.0.1.0 are not played");
      default:
        return Fail(at + 4, "unknown record type");
    }
    if (error) return error;
    if (type != kNewData && type != kSeekTable && payload_size != 0) {
      return Fail(at + 16, "a payload of " + std::to_string(payload_size) +
                               " bytes on a record that has none");
    }
    if (!reader.done()) {
      return Fail(fields_at + fields.size() - reader.remaining(),
                  std::to_string(reader.remaining()) + " bytes left over in the record's fields");
    }
    *next = end;
    return std::nullopt;
  }

  // The node `node` must be the stream added before, not yet removed.
  std::optional<Error> KnownNode(uint64_t at, uint32_t node) {
    if (!depth_ || depth_->id != node) {
      return Fail(at + 8, "node " + std::to_string(node) + " was not added before");
    }
    if (depth_->removed) return Fail(at + 8, "node " + std::to_string(node) + " was removed");
    return std::nullopt;
  }

  std::optional<Error> NodeAdded(uint64_t at, uint32_t node, FieldReader* reader) {
    std::string name;
    uint32_t node_type = 0, codec = 0, frames = 0;
    uint64_t min_ts = 0, max_ts = 0, seek_table_pos = 0;
    if (!reader->GetName(&name) || !reader->Get(&node_type) || !reader->Get(&codec) ||
        !reader->Get(&frames) || !reader->Get(&min_ts) || !reader->Get(&max_ts) ||
        !reader->Get(&seek_table_pos)) {
      return Fail(at, "fields too short for a node-added record, or a bad node name");
    }
    if (depth_) return Fail(at, "a second stream (only one depth stream is played)");
    if (node_type != kNodeTypeDepth) {
      return Fail(at, "stream '" + name + "' is of node type " + std::to_string(node_type) +
                          ", not depth (2)");
    }
    if (codec != kCodecUncompressed) {
      return Fail(at, "stream '" + name + "' is compressed (only uncompressed depth is played)");
    }
    if (frames == 0) return Fail(at, "stream '" + name + "' declares no frames");
    depth_.emplace();
    depth_->id = node;
    depth_->frames_declared = frames;
    depth_->seek_table_pos = seek_table_pos;
    depth_->seek_table_pos_at = at + reader->position() - sizeof seek_table_pos;
    return std::nullopt;
  }

  std::optional<Error> Property(uint64_t at, uint32_t type, uint32_t node, FieldReader* reader) {
    std::string name;
    std::span<const uint8_t> data;
    if (!reader->GetName(&name) || !reader->GetData(&data)) {
      return Fail(at, "fields too short for a property, or a bad property name");
    }
    where_ += " '" + name + "'";
    if (auto error = KnownNode(at - kRecordHeaderSize, node)) return error;
    DepthNode& d = *depth_;
    auto size_is = [&](size_t expected) -> std::optional<Error> {
      if (data.size() == expected) return std::nullopt;
      return Fail(at, "value of " + std::to_string(data.size()) + " bytes, expected " +
                          std::to_string(expected));
    };
    if (type == kIntProperty || type == kRealProperty) {
      if (auto error = size_is(8)) return error;
    }
    if (type == kStringProperty && (data.empty() || data.back() != 0)) {
      return Fail(at, "string value is not NUL-terminated");
    }
    if (type == kIntProperty) {
      const auto value = Load<uint64_t>(data, 0);
      if (name == "oniPixelFormat") {
        if (value != kOniPixelFormatDepth1Mm) {
          return Fail(at, "pixel format " + std::to_string(value) + " is not depth in mm (100)");
        }
        d.pixel_format_mm = true;
      } else if (name == "oniRequiredFrameSize") {
        d.required_frame_size = value;
      } else if (name == "xnSupportedMapOutputModesCount") {
        if (value == 0 || value > kMaxSupportedModes) {
          return Fail(at, std::to_string(value) + " supported modes, expected 1.." +
                              std::to_string(kMaxSupportedModes));
        }
        d.supported_modes_count = value;
      }
    } else if (type == kGeneralProperty) {
      if (name == "xnMapOutputMode") {
        if (auto error = size_is(kVideoModeSize)) return error;
        const auto width = Load<uint32_t>(data, 0), height = Load<uint32_t>(data, 4);
        const auto fps = Load<uint32_t>(data, 8);
        if (width == 0 || height == 0 || width > kMaxWidth || height > kMaxHeight) {
          return Fail(at, "video mode " + std::to_string(width) + "x" + std::to_string(height) +
                              " is outside 1x1..1600x1200");
        }
        if (fps == 0 || fps > kMaxFps) {
          return Fail(at, std::to_string(fps) + " fps is outside 1..120");
        }
        d.width = static_cast<int>(width);
        d.height = static_cast<int>(height);
        d.fps = static_cast<int>(fps);
      } else if (name == "xnCropping") {
        if (auto error = size_is(12)) return error;
        d.has_cropping = true;
        d.cropping_enabled = Load<int32_t>(data, 0) != 0;
        d.crop_x = Load<uint16_t>(data, 4);
        d.crop_y = Load<uint16_t>(data, 6);
        d.crop_width = Load<uint16_t>(data, 8);
        d.crop_height = Load<uint16_t>(data, 10);
      } else if (name == "xnFOV") {
        if (auto error = size_is(16)) return error;
        for (const double fov : {Load<double>(data, 0), Load<double>(data, 8)}) {
          if (!(fov > 0.0 && fov < std::numbers::pi)) {
            return Fail(at, "field of view " + std::to_string(fov) + " rad is outside (0, pi)");
          }
        }
      } else if (name == "xnSupportedMapOutputModes") {
        if (data.empty() || data.size() % kVideoModeSize != 0 ||
            data.size() / kVideoModeSize > kMaxSupportedModes ||
            (d.supported_modes_count && data.size() != *d.supported_modes_count * kVideoModeSize)) {
          return Fail(at, "a list of " + std::to_string(data.size()) +
                              " bytes does not match the supported modes' count");
        }
      }
    }
    return std::nullopt;
  }

  // What a frame needs of the stream's properties, at the state-ready record and at each frame
  // (a property may change between frames).
  std::optional<Error> CheckPlayable(uint64_t at) const {
    const DepthNode& d = *depth_;
    if (d.width == 0) return Fail(at, "no video mode (xnMapOutputMode) before it");
    if (!d.pixel_format_mm) return Fail(at, "no pixel format (oniPixelFormat) before it");
    if (!d.has_cropping) return Fail(at, "no cropping record (xnCropping) before it");
    if (d.cropping_enabled &&
        (d.crop_width == 0 || d.crop_height == 0 || d.crop_x + d.crop_width > d.width ||
         d.crop_y + d.crop_height > d.height)) {
      return Fail(at, "cropping " + std::to_string(d.crop_width) + "x" +
                          std::to_string(d.crop_height) + " at " + std::to_string(d.crop_x) + "," +
                          std::to_string(d.crop_y) + " is not inside the " +
                          std::to_string(d.width) + "x" + std::to_string(d.height) + " frame");
    }
    return std::nullopt;
  }

  std::optional<Error> StateReady(uint64_t at, uint32_t node) {
    if (auto error = KnownNode(at, node)) return error;
    if (depth_->ready) return Fail(at, "the stream was already ready");
    if (auto error = CheckPlayable(at)) return error;
    depth_->ready = true;
    return std::nullopt;
  }

  std::optional<Error> DataBegin(uint64_t at, uint32_t node, FieldReader* reader) {
    uint32_t frames = 0;
    uint64_t max_ts = 0;
    if (!reader->Get(&frames) || !reader->Get(&max_ts)) {
      return Fail(at, "fields too short for a data-begin record");
    }
    if (auto error = KnownNode(at - kRecordHeaderSize, node)) return error;
    if (!depth_->ready) return Fail(at, "data begins before the stream is ready");
    if (depth_->data_begun) return Fail(at, "a second data-begin record");
    if (frames != depth_->frames_declared) {
      return Fail(at, std::to_string(frames) + " frames, the node-added record says " +
                          std::to_string(depth_->frames_declared));
    }
    depth_->data_begun = true;
    depth_->data_begin_frames = frames;
    return std::nullopt;
  }

  std::optional<Error> NewData(uint64_t at, uint32_t node, uint32_t payload_size,
                               FieldReader* reader) {
    uint64_t timestamp = 0;
    uint32_t frame_number = 0;
    if (!reader->Get(&timestamp) || !reader->Get(&frame_number)) {
      return Fail(at + kRecordHeaderSize, "fields too short for a new-data record");
    }
    if (auto error = KnownNode(at, node)) return error;
    DepthNode& d = *depth_;
    if (!d.data_begun) return Fail(at, "a frame before the data-begin record");
    if (auto error = CheckPlayable(at)) return error;
    const uint64_t expected_number = d.frame_offsets.size() + 1;
    if (frame_number != expected_number) {
      return Fail(at + kRecordHeaderSize + 8, "frame number " + std::to_string(frame_number) +
                                                  ", expected " + std::to_string(expected_number));
    }
    if (expected_number > d.frames_declared) {
      return Fail(at, "more frames than the " + std::to_string(d.frames_declared) + " declared");
    }
    if (!d.frame_offsets.empty() && timestamp < d.last_timestamp) {
      return Fail(at + kRecordHeaderSize, "timestamp " + std::to_string(timestamp) +
                                              " is before the previous frame's " +
                                              std::to_string(d.last_timestamp));
    }
    const uint64_t frame_bytes = static_cast<uint64_t>(d.width) * d.height * sizeof(uint16_t);
    if (payload_size != frame_bytes) {
      return Fail(at + 16, "payload is " + std::to_string(payload_size) + " bytes, a " +
                               std::to_string(d.width) + "x" + std::to_string(d.height) +
                               " depth frame is " + std::to_string(frame_bytes));
    }
    if (d.required_frame_size && *d.required_frame_size != frame_bytes) {
      return Fail(at, "oniRequiredFrameSize " + std::to_string(*d.required_frame_size) +
                          " differs from the frame's " + std::to_string(frame_bytes) + " bytes");
    }
    d.frame_offsets.push_back(at);
    d.last_timestamp = timestamp;
    return std::nullopt;
  }

  std::optional<Error> SeekTable(uint64_t at, uint32_t node, uint32_t payload_size) {
    if (!depth_ || depth_->id != node) {
      return Fail(at + 8, "node " + std::to_string(node) + " was not added before");
    }
    DepthNode& d = *depth_;
    if (d.seek_table_at) return Fail(at, "a second seek table");
    const uint64_t expected = (uint64_t{d.frames_declared} + 1) * kSeekEntrySize;
    if (payload_size != expected) {
      return Fail(at + 16, "seek table of " + std::to_string(payload_size) + " bytes, " +
                               std::to_string(d.frames_declared) + " frames need " +
                               std::to_string(expected));
    }
    if (d.frame_offsets.size() != d.frames_declared) {
      return Fail(at, "seek table before all " + std::to_string(d.frames_declared) +
                          " frames were recorded");
    }
    // Entry 0 is unused (frames count from 1); entry i must point at frame i.
    for (uint32_t i = 1; i <= d.frames_declared; ++i) {
      const uint64_t entry_at = at + kRecordHeaderSize + i * kSeekEntrySize;
      uint64_t position = 0;
      if (!source_->Read(entry_at + 12, &position, sizeof position)) {
        return Fail(entry_at, "cannot read the seek table");
      }
      if (position != d.frame_offsets[i - 1]) {
        return Fail(entry_at + 12, "entry " + std::to_string(i) + " points at byte " +
                                       std::to_string(position) + ", frame " + std::to_string(i) +
                                       " is at " + std::to_string(d.frame_offsets[i - 1]));
      }
    }
    d.seek_table_at = at;
    return std::nullopt;
  }

  Result<OniFileSummary> Finish(uint64_t size) {
    where_.clear();
    if (!depth_) return Fail(kFileHeaderSize, "no depth stream");
    const DepthNode& d = *depth_;
    if (d.frame_offsets.size() != d.frames_declared) {
      return Fail(size, "holds " + std::to_string(d.frame_offsets.size()) + " frames, " +
                            std::to_string(d.frames_declared) + " declared");
    }
    if (d.seek_table_pos != 0 && d.seek_table_at != d.seek_table_pos) {
      return Fail(d.seek_table_pos_at, "the node-added record's seek table position " +
                                           std::to_string(d.seek_table_pos) +
                                           " is not a seek table of its stream");
    }
    OniFileSummary summary;
    summary.width = d.width;
    summary.height = d.height;
    summary.fps = d.fps;
    summary.frames = static_cast<int>(d.frame_offsets.size());
    summary.bytes = size;
    return summary;
  }

  ByteSource* source_;
  std::string_view file_;
  uint32_t max_node_id_ = 0;
  // Where the record being checked is, for error messages: ", record 7 (new data)".
  std::string where_;
  // Start offsets of the records checked so far, increasing.
  std::vector<uint64_t> record_starts_;
  std::optional<DepthNode> depth_;
  bool ended_ = false;
};

}  // namespace

Result<OniFileSummary> CheckOniBytes(std::span<const uint8_t> bytes, std::string_view file) {
  SpanSource source(bytes);
  return OniChecker(&source, file).Run();
}

Result<OniFileSummary> CheckOniFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path, 0, std::string("cannot open: ") + std::strerror(errno)};
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) return Error{path, 0, "cannot read: not a regular file"};
  FileSource source(&in, static_cast<uint64_t>(size));
  return OniChecker(&source, path).Run();
}

}  // namespace vt::vision
