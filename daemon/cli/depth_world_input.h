// What the depth-world commands (`synth-depth`, `eval-tracker`) read: a recording as a skeleton
// stream, whichever format it is in, and where the human bodies are.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "base/result.h"
#include "motion/skeleton_stream.h"
#include "vision/depth_manifest.h"
#include "vision/depth_world.h"

namespace vt::cli {

// FILE (.csv as read; .bvh through its skeleton's Kinect-named joints, stream_export.h) as a
// skeleton stream. On failure prints the reason (naming the file) and stores the exit status
// (66 missing, 65 malformed or without frames, 64 unknown extension).
std::optional<motion::SkeletonStream> LoadMotionStream(const std::string& path, int* exit_status);

// `flag` when given, else $VT_BODIES_DIR when set, else the tree's shared/assets/human.
std::string BodiesDir(const std::string& flag);

// A manifest row's recording path: as written when absolute, else inside `data`.
std::string ManifestRecordingPath(const vision::DepthManifestRow& row, const std::string& data);

// The depth world of a manifest row whose sensor is a body sensor (kinect1 or tof; not
// capsule-legacy), its recording read from `data` and its bodies from `bodies`, with
// `augmentation` for a training world. Errors begin with `manifest_name`:line.
Result<std::unique_ptr<vision::DepthWorld>> ManifestRowWorld(
    const vision::DepthManifestRow& row, const std::string& data, const std::string& bodies,
    const std::string& manifest_name, const vision::DepthIntrinsics& intrinsics,
    const vision::TrainingAugmentation& augmentation = {});

}  // namespace vt::cli
