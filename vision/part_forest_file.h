// The part forest's file (PartForest::Serialize, Parse, Save and Load in vision/part_forest.h).
// Little-endian, no padding:
//   header, 24 bytes: magic "VTFOREST"; u32 version (1); u32 class count (2..64); u32 tree count
//     (1..64); u32 metadata length (at most kPartForestMaxMetadataBytes)
//   the metadata: that many bytes of free text
//   per tree: u32 split count S, u32 leaf count (S + 1), then
//     S split nodes of kPartForestSplitBytes: f32 u_x, u_y, v_x, v_y (finite, within
//     +-kPartMaxOffsetM of vision/part_forest.h); i32 left, right; i16 threshold_mm; u16
//     reserved (0). A child >= 0 is a split node after this one (so no path can loop), < 0 the
//     leaf ~child; every split node but the root (node 0) and every leaf is the child of exactly
//     one split node; S = 0 is a tree of one leaf.
//     S + 1 leaves: u8 entry count (1..class count), then per entry u8 class, u16 weight
//     (1..65535), classes ascending (PartForestTree's quantised distributions).
//   u32 CRC-32 (IEEE 802.3, zlib's crc32) of every byte before it.
// Parse refuses anything else (a short file, another magic or version, a count out of range, an
// index out of range or backwards, a leaf without entries, a damaged checksum, bytes after it)
// with the file's name, the byte offset and what is wrong.
#pragma once

#include <cstddef>
#include <cstdint>

namespace vt::vision {

inline constexpr char kPartForestMagic[8] = {'V', 'T', 'F', 'O', 'R', 'E', 'S', 'T'};
inline constexpr uint32_t kPartForestVersion = 1;
inline constexpr size_t kPartForestHeaderBytes = 24;
inline constexpr size_t kPartForestTreeHeaderBytes = 8;
inline constexpr size_t kPartForestSplitBytes = 28;
inline constexpr size_t kPartForestChecksumBytes = 4;
// Metadata longer than this is refused by Parse and Save.
inline constexpr size_t kPartForestMaxMetadataBytes = 1 << 20;
// Load refuses larger files without reading them (the shipped model is at most 20 MB).
inline constexpr uint64_t kPartForestMaxFileBytes = uint64_t{1} << 30;

// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320) of `size` bytes: what a file's last four
// bytes hold of every byte before them.
uint32_t PartForestChecksum(const uint8_t* data, size_t size);

}  // namespace vt::vision
