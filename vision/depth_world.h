// The depth world (issue #18): a recording of a person becomes the depth frames a real sensor
// would give of a skinned, dressed human body (vision/human_body.h, vision/body_variation.h)
// moving as the recording does (vision/body_pose.h), in a room with furniture
// (vision/room_scene.h), seen from a drawn placement (vision/depth_sensor_pose.h) through a
// structured-light or time-of-flight model (vision/structured_light_sensor.h, tof_sensor.h), with
// the body's own joints in the sensor frame as ground truth. Deterministic for a seed.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "base/result.h"
#include "motion/skeleton_stream.h"
#include "vision/body_pose.h"
#include "vision/bystander.h"
#include "vision/depth_image.h"
#include "vision/depth_sensor_pose.h"
#include "vision/ideal_depth.h"
#include "vision/room_scene.h"
#include "vision/scene_render.h"
#include "vision/structured_light_sensor.h"
#include "vision/tof_sensor.h"
#include "vision/training_augmentation.h"

namespace vt::vision {

enum class DepthSensorKind { kKinect1, kTimeOfFlight };
// "kinect1" or "tof".
Result<DepthSensorKind> ParseDepthSensorKind(std::string_view text);
const char* DepthSensorKindName(DepthSensorKind kind);

// Whether a second person walks behind the patient (vision/bystander.h).
enum class BystanderChoice { kRandom, kNever, kAlways };

// SceneKind::kArmsInFront: the person turned at most this far from facing the sensor, and the
// sensor at least this high (the standing ranges are vision/depth_sensor_pose.h's).
inline constexpr double kArmsInFrontMaxTurnRad = 0.174533;  // 10 degrees
inline constexpr double kArmsInFrontMinSensorHeightM = 1.1;

struct DepthWorldOptions {
  // A body of `bodies_dir` (`male_average`, the *_hires.glb file's stem without _hires), a blend
  // `A+B@W`, or "random" (drawn from the seed).
  std::string body = "male_average";
  std::string bodies_dir;
  SceneKind scene = SceneKind::kStanding;
  bool random_scene = false;  // Draw the scene kind from the seed instead.
  DepthSensorKind sensor = DepthSensorKind::kKinect1;
  DepthIntrinsics intrinsics;
  uint32_t seed = 1;
  // Frames come at the sensor's rate (30 Hz for both kinds), resampled from the recording's.
  double fps = 30.0;
  SensorPlacementRanges placement;
  // kRandom: one world in three, where the room behind the patient is wide enough (0.7 m).
  BystanderChoice bystander = BystanderChoice::kRandom;
  StructuredLightOptions structured_light;
  TofOptions time_of_flight;
  // Training worlds only (vision/training_augmentation.h); off, a seed names the same world.
  TrainingAugmentation augmentation;
};

// The names of the shipped bodies (*_hires.glb stems) in `bodies_dir`, sorted.
std::vector<std::string> BodyNames(const std::string& bodies_dir);

class DepthWorld {
 public:
  // Places `recording` (named `name` in errors) in a room and prepares the body; errors name
  // the recording or the body file.
  static Result<std::unique_ptr<DepthWorld>> Create(const motion::SkeletonStream& recording,
                                                    const DepthWorldOptions& options,
                                                    const std::string& name);

  int frame_count() const { return static_cast<int>(world_.frames.size()); }
  double fps() const { return options_.fps; }
  // Frame `index`'s depth image and (optional) the body's 25 Kinect joints in the sensor frame.
  // Frames must be rendered in order from 0 (the poser carries limb twist frame to frame).
  DepthImage Render(int index, KinectFrame* truth = nullptr);
  // The ideal depth (labels, normals, albedo) of the frame Render drew last.
  const IdealDepth& last_ideal() const { return ideal_; }
  // What was drawn: body, clothing, scene, sensor placement (for logs and .oni metadata).
  const std::string& description() const { return description_; }
  SceneKind scene() const { return scene_; }
  bool has_bystander() const { return bystander_walk_.has_value(); }
  const DepthSensorPose& sensor_pose() const { return sensor_pose_; }
  // The patient's body as dressed and scaled for this world (its rig names the parts of
  // last_ideal().part).
  const HumanBody& body() const { return body_; }

 private:
  DepthWorld() = default;

  DepthWorldOptions options_;
  SceneKind scene_ = SceneKind::kStanding;
  HumanBody body_;
  std::unique_ptr<BodyPoser> poser_;
  WorldRecording world_;
  DepthSensorPose sensor_pose_;
  std::vector<TriangleMesh> room_;  // In the sensor frame.
  TriangleMesh person_;             // Triangles, albedo and parts fixed; positions per frame.
  std::vector<Eigen::Vector3f> skinned_;
  // Kept between frames so that a frame allocates only its output image.
  SceneRenderScratch render_scratch_;
  IdealDepth ideal_;
  std::unique_ptr<StructuredLightSensor> structured_light_;
  std::unique_ptr<TofSensor> tof_;
  // The walker behind the patient, if this world has one.
  std::optional<BystanderWalk> bystander_walk_;
  HumanBody bystander_body_;
  std::unique_ptr<BodyPoser> bystander_poser_;
  TriangleMesh bystander_;
  // Boards held in front of the body (training worlds with augmentation.occluders).
  std::vector<OccluderPass> occluder_passes_;
  TriangleMesh occluder_;
  std::mt19937 noise_rng_;
  std::string description_;
};

// Every frame of `world` with its ground truth as a skeleton stream (the 25 Kinect v2 joints,
// sensor frame, times from 0 at the world's rate).
struct SynthesizedDepth {
  std::vector<DepthImage> frames;
  motion::SkeletonStream truth;
};
SynthesizedDepth RenderAll(DepthWorld* world);

}  // namespace vt::vision
