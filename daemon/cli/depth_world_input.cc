// Recordings and bodies for the depth-world commands (depth_world_input.h).
#include "daemon/cli/depth_world_input.h"

#include <cstdlib>
#include <filesystem>

#include "daemon/cli/command.h"
#include "daemon/cli/shipped_config_dir.h"
#include "motion/joint_roles.h"
#include "motion/motion_file.h"
#include "motion/skeleton_stream_csv.h"
#include "motion/stream_export.h"

namespace vt::cli {

std::optional<motion::SkeletonStream> LoadMotionStream(const std::string& path, int* exit_status) {
  auto format = motion::MotionFormatOf(path);
  if (!format.ok()) {
    *exit_status = Fail(kExitUsage, format.error().Message());
    return std::nullopt;
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    *exit_status = Fail(kExitNoInput, path + ": cannot open");
    return std::nullopt;
  }
  motion::SkeletonStream stream;
  if (*format == motion::MotionFormat::kSkeletonStreamCsv) {
    // As recorded: no skeleton fit, which a stream does not need to be rendered.
    auto read = motion::ReadSkeletonStreamCsvFile(path);
    if (!read.ok()) {
      *exit_status = Fail(kExitDataErr, read.error().Message());
      return std::nullopt;
    }
    stream = std::move(read).value();
  } else {
    auto file = motion::ReadMotionFile(path);
    if (!file.ok()) {
      *exit_status = Fail(kExitDataErr, file.error().Message());
      return std::nullopt;
    }
    auto roles = motion::ResolveJointRoles(file->document.skeleton);
    if (!roles.ok()) {
      *exit_status = Fail(kExitDataErr, path + ": " + roles.error().reason);
      return std::nullopt;
    }
    stream = motion::ExportSkeletonStream(file->document.skeleton, file->document.clip, *roles);
  }
  if (stream.frame_count() == 0) {
    *exit_status = Fail(kExitDataErr, path + ": no frames");
    return std::nullopt;
  }
  return stream;
}

std::string BodiesDir(const std::string& flag) {
  if (!flag.empty()) return flag;
  if (const char* env = std::getenv("VT_BODIES_DIR"); env != nullptr && *env != '\0') return env;
  return ShippedBodiesDir();
}

std::string ManifestRecordingPath(const vision::DepthManifestRow& row, const std::string& data) {
  std::filesystem::path path(row.recording);
  if (path.is_relative()) path = std::filesystem::path(data) / path;
  return path.string();
}

Result<std::unique_ptr<vision::DepthWorld>> ManifestRowWorld(
    const vision::DepthManifestRow& row, const std::string& data, const std::string& bodies,
    const std::string& manifest_name, const vision::DepthIntrinsics& intrinsics,
    const vision::TrainingAugmentation& augmentation) {
  const std::string path = ManifestRecordingPath(row, data);
  if (row.sensor == vision::DepthSensor::kCapsuleLegacy) {
    return Error{manifest_name, row.line, "capsule-legacy has no depth world"};
  }
  int status = 0;
  // LoadMotionStream prints its reason; the error says which row it was.
  const std::optional<motion::SkeletonStream> stream = LoadMotionStream(path, &status);
  if (!stream) return Error{manifest_name, row.line, "cannot read " + path};
  vision::DepthWorldOptions options;
  options.intrinsics = intrinsics;
  options.augmentation = augmentation;
  options.seed = row.seed;
  options.body = vision::FormatBodyName(row.body);
  options.bodies_dir = bodies;
  options.scene = row.scene;
  options.sensor = row.sensor == vision::DepthSensor::kTof ? vision::DepthSensorKind::kTimeOfFlight
                                                           : vision::DepthSensorKind::kKinect1;
  auto world = vision::DepthWorld::Create(*stream, options, path);
  if (!world) return Error{manifest_name, row.line, world.error().Message()};
  return world;
}

}  // namespace vt::cli
