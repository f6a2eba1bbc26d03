// The depth world (depth_world.h): one seeded draw of body, clothes, room and sensor placement
// per recording, then per frame: pose, skin, render, sensor model.
#include "vision/depth_world.h"

#include <algorithm>
#include <filesystem>
#include <numbers>
#include <sstream>

#include "motion/kinect_joints.h"
#include "vision/body_variation.h"
#include "vision/recording_world.h"
#include "vision/scene_render.h"
#include "vision/seeded_draw.h"

namespace vt::vision {
namespace {

using Eigen::Vector3d;

constexpr const char* kHiresSuffix = "_hires.glb";
// How far the skin (and clothes) reach beyond the joints, metres.
constexpr double kSkinPaddingM = 0.12;
constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;

std::string BodyPath(const std::string& dir, const std::string& name) {
  return (std::filesystem::path(dir) / (name + kHiresSuffix)).string();
}

Result<HumanBody> LoadBodyByName(const std::string& dir, const std::string& text) {
  auto name = ParseBodyName(text);
  if (!name) return name.error();
  auto a = LoadHumanBody(BodyPath(dir, name->a));
  if (!a) return a.error();
  if (name->b.empty() || name->weight_b <= 0.0) return a;
  auto b = LoadHumanBody(BodyPath(dir, name->b));
  if (!b) return b.error();
  return BlendBodies(*a, *b, name->weight_b);
}

std::string Fixed(double value, int digits) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(digits);
  out << value;
  return out.str();
}

}  // namespace

Result<DepthSensorKind> ParseDepthSensorKind(std::string_view text) {
  if (text == "kinect1") return DepthSensorKind::kKinect1;
  if (text == "tof") return DepthSensorKind::kTimeOfFlight;
  return Error{"", 0, "unknown sensor \"" + std::string(text) + "\" (kinect1 or tof)"};
}

const char* DepthSensorKindName(DepthSensorKind kind) {
  return kind == DepthSensorKind::kKinect1 ? "kinect1" : "tof";
}

std::vector<std::string> BodyNames(const std::string& bodies_dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(bodies_dir, ec)) {
    const std::string file = entry.path().filename().string();
    const std::string suffix = kHiresSuffix;
    if (file.size() > suffix.size() && file.ends_with(suffix)) {
      names.push_back(file.substr(0, file.size() - suffix.size()));
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

Result<std::unique_ptr<DepthWorld>> DepthWorld::Create(const motion::SkeletonStream& recording,
                                                       const DepthWorldOptions& options,
                                                       const std::string& name) {
  std::unique_ptr<DepthWorld> world(new DepthWorld());
  world->options_ = options;
  // One generator draws everything, always in this order, so a seed names one world.
  std::mt19937 rng(options.seed);

  // The bodies a random draw picks from: the patient for "random", always the walker.
  const std::vector<std::string> all_bodies = BodyNames(options.bodies_dir);
  std::string body_name = options.body;
  if (body_name == "random") {
    if (all_bodies.empty()) {
      return Error{options.bodies_dir, 0, "no *" + std::string(kHiresSuffix) + " body here"};
    }
    body_name = all_bodies[PickIndex(&rng, all_bodies.size())];
  }
  auto body = LoadBodyByName(options.bodies_dir, body_name);
  if (!body) return body.error();

  world->scene_ = options.scene;
  if (options.random_scene) {
    constexpr SceneKind kKinds[] = {SceneKind::kStanding, SceneKind::kChair, SceneKind::kWheelchair,
                                    SceneKind::kTable};
    world->scene_ = kKinds[PickIndex(&rng, 4)];
  }
  const bool seated = IsSeatedScene(world->scene_);

  // The recording turned into the room once, its SpineBase at the floor for now; the body's bones
  // toward its (arms, shoulders, trunk; legs only standing).
  auto placed = RecordingToWorld(recording, 0.0, name);
  if (!placed) return placed.error();
  LengthLimits limits;
  limits.scale_legs = !seated;
  const BodyLengths target = SymmetricLengths(MedianKinectLengths(placed->frames));
  const HumanBody scaled = ScaledToLengths(*body, target, limits);
  const Clothing clothing = RandomClothing(&rng);
  DressedBody dressed = Dress(scaled, clothing);
  world->body_ = std::move(dressed.body);

  // Then raised to where this body's SpineBase is, standing or seated.
  Raise(&*placed,
        seated ? SeatedSpineBaseHeight(world->body_) : StandingSpineBaseHeight(world->body_));
  world->world_ = AtRate(*placed, options.fps);
  if (seated) SeatLegs(world->body_, &world->world_);
  if (world->world_.frames.empty()) return Error{name, 0, "no frames"};
  // The augmentation draws from its own generator, so the world's other draws stay as they are.
  std::mt19937 augmentation_rng(AugmentationSeed(options.seed));
  const bool arm_rested =
      options.augmentation.rest_arm && RestIdleArm(&augmentation_rng, &world->world_);
  JitterArms(options.augmentation.arm_jitter_rad, &augmentation_rng, &world->world_);
  if (options.augmentation.occluders) {
    world->occluder_passes_ = RandomOccluderPasses(
        world->world_.times.back() - world->world_.times.front(), &augmentation_rng);
  }

  RoomRequest request;
  JointBounds(world->world_, &request.person_low, &request.person_high);
  // The room asks for the skin's bounds: the joints padded by a trunk's half depth and the head
  // above its joint, so no wall or backrest cuts into the body.
  request.person_low -= Vector3d(kSkinPaddingM, 0.0, kSkinPaddingM);
  request.person_high += Vector3d(kSkinPaddingM, kSkinPaddingM, kSkinPaddingM);
  if (seated) {
    const KinectFrame& first = world->world_.frames.front();
    const auto& base = first[motion::kinect::kSpineBase];
    const auto& knee_left = first[motion::kinect::kKneeLeft];
    const auto& knee_right = first[motion::kinect::kKneeRight];
    if (base) request.hip_centre = *base;
    if (knee_left && knee_right) request.knee_height_m = 0.5 * (knee_left->y() + knee_right->y());
  }
  const RoomOptions room_options = RandomRoomOptions(world->scene_, &rng);
  const std::vector<TriangleMesh> room = BuildRoom(request, room_options);

  bool drawn = false;
  SensorPlacementRanges placement = options.placement;
  if (world->scene_ == SceneKind::kArmsInFront) {
    // The person faces the sensor, which stands about shoulder-high: hands reaching forward
    // reach toward its lens and hide the trunk behind them.
    placement.azimuth_max_rad = std::min(placement.azimuth_max_rad, kArmsInFrontMaxTurnRad);
    placement.height_min_m = std::max(placement.height_min_m, kArmsInFrontMinSensorHeightM);
  }
  world->sensor_pose_ =
      RandomDepthSensorPose(world->world_, options.intrinsics, placement, &rng, &drawn);
  for (TriangleMesh mesh : room) {
    for (Eigen::Vector3f& p : mesh.positions) {
      p = world->sensor_pose_.ToSensor(p.cast<double>()).cast<float>();
    }
    world->room_.push_back(std::move(mesh));
  }

  world->person_.triangles = world->body_.triangles;
  world->person_.vertex_albedo = std::move(dressed.vertex_albedo);
  world->person_.vertex_parts = std::move(dressed.vertex_parts);
  world->person_.label = SurfaceLabel::kPerson;
  world->poser_ = std::make_unique<BodyPoser>(world->body_);
  world->noise_rng_.seed(rng());
  world->structured_light_ = std::make_unique<StructuredLightSensor>(options.structured_light);
  world->tof_ = std::make_unique<TofSensor>(options.time_of_flight);

  // Drawn last, so that a world with or without a walker has the same body, room and placement.
  const bool walker_drawn = rng() % 3 == 0;
  const bool walker = options.bystander == BystanderChoice::kAlways ||
                      (options.bystander == BystanderChoice::kRandom && walker_drawn);
  const std::string walker_name =
      all_bodies.empty() ? body_name : all_bodies[PickIndex(&rng, all_bodies.size())];
  const Clothing walker_clothing = RandomClothing(&rng);
  if (walker) {
    // Behind the rearmost point of the patient and the furniture, before the back wall.
    double rear_z = request.person_low.z();
    for (const TriangleMesh& mesh : room) {
      if (mesh.label != SurfaceLabel::kFurniture) continue;
      for (const Eigen::Vector3f& p : mesh.positions) rear_z = std::min(rear_z, double{p.z()});
    }
    world->bystander_walk_ =
        RandomBystanderWalk(rear_z, rear_z - room_options.back_wall_gap_m, &rng);
  }
  if (world->bystander_walk_) {
    auto walker_body = LoadBodyByName(options.bodies_dir, walker_name);
    if (!walker_body) return walker_body.error();
    DressedBody walker_dressed = Dress(*walker_body, walker_clothing);
    world->bystander_body_ = std::move(walker_dressed.body);
    world->bystander_.triangles = world->bystander_body_.triangles;
    world->bystander_.vertex_albedo = std::move(walker_dressed.vertex_albedo);
    world->bystander_.label = SurfaceLabel::kBystander;
    world->bystander_poser_ = std::make_unique<BodyPoser>(world->bystander_body_);
  }

  const DepthSensorPose& pose = world->sensor_pose_;
  world->description_ =
      "body " + body_name + ", sleeves " +
      (clothing.sleeve == Sleeve::kNone    ? "none"
       : clothing.sleeve == Sleeve::kShort ? "short"
                                           : "long") +
      ", scene " + SceneKindName(world->scene_) + ", sensor " +
      DepthSensorKindName(options.sensor) + " " + Fixed(pose.distance_m, 2) + " m away, " +
      Fixed(pose.height_m, 2) + " m high, tilt " + Fixed(pose.tilt_rad * kDegreesPerRadian, 1) +
      " deg, person turned " + Fixed(pose.azimuth_rad * kDegreesPerRadian, 1) + " deg" +
      (drawn ? "" : " (fallback placement)") +
      (world->bystander_walk_ ? ", " + walker_name + " walking behind" : "") +
      (options.augmentation.arm_jitter_rad > 0.0
           ? ", arms turned up to " +
                 Fixed(options.augmentation.arm_jitter_rad * kDegreesPerRadian, 0) + " deg"
           : "") +
      (arm_rested ? ", the other arm resting across the body" : "") +
      (world->occluder_passes_.empty()
           ? ""
           : ", " + std::to_string(world->occluder_passes_.size()) + " boards held in front");
  return world;
}

DepthImage DepthWorld::Render(int index, KinectFrame* truth) {
  const KinectFrame& frame = world_.frames[static_cast<size_t>(index)];
  const BodyPose pose = poser_->Pose(frame);
  const auto skinning = SkinningTransforms(body_, pose.local_rotations, pose.root_translation);
  SkinVertices(body_, skinning, &skinned_);
  person_.positions.resize(skinned_.size());
  const Eigen::Isometry3f to_sensor = sensor_pose_.world_to_sensor.cast<float>();
  for (size_t v = 0; v < skinned_.size(); ++v) person_.positions[v] = to_sensor * skinned_[v];

  std::vector<const TriangleMesh*> meshes;
  meshes.reserve(room_.size() + 2);
  meshes.push_back(&person_);
  if (bystander_walk_) {
    const KinectFrame walker = BystanderJoints(bystander_body_, *bystander_walk_,
                                               world_.times[static_cast<size_t>(index)]);
    const BodyPose walker_pose = bystander_poser_->Pose(walker);
    const auto walker_skinning = SkinningTransforms(bystander_body_, walker_pose.local_rotations,
                                                    walker_pose.root_translation);
    SkinVertices(bystander_body_, walker_skinning, &skinned_);
    bystander_.positions.resize(skinned_.size());
    for (size_t v = 0; v < skinned_.size(); ++v) bystander_.positions[v] = to_sensor * skinned_[v];
    meshes.push_back(&bystander_);
  }
  for (const TriangleMesh& mesh : room_) meshes.push_back(&mesh);
  // The true joints in the sensor frame, which a board held in front is placed by.
  const double t_s = world_.times[static_cast<size_t>(index)] - world_.times.front();
  const auto pass = std::find_if(occluder_passes_.begin(), occluder_passes_.end(),
                                 [t_s](const OccluderPass& p) { return p.Contains(t_s); });
  const bool occluded = pass != occluder_passes_.end();
  KinectFrame joints;
  if (truth || occluded) {
    joints = PosedKinectJoints(body_, skinning);
    for (auto& joint : joints) {
      if (joint) joint = sensor_pose_.ToSensor(*joint);
    }
  }
  if (occluded) {
    if (auto board = OccluderMesh(*pass, joints)) {
      occluder_ = std::move(*board);
      meshes.push_back(&occluder_);
    }
  }
  RenderIdealDepth(meshes, options_.intrinsics, 0.2f, &render_scratch_, &ideal_);

  const uint64_t timestamp_us =
      static_cast<uint64_t>(std::llround(world_.times[static_cast<size_t>(index)] * 1e6));
  DepthImage image = options_.sensor == DepthSensorKind::kKinect1
                         ? structured_light_->Capture(ideal_, &noise_rng_, timestamp_us)
                         : tof_->Capture(ideal_, &noise_rng_, timestamp_us);
  if (truth) *truth = joints;
  return image;
}

SynthesizedDepth RenderAll(DepthWorld* world) {
  SynthesizedDepth out;
  out.truth = EmptyKinectStream();
  out.truth.metadata = {
      {"units", "m"},
      {"frame", "camera (x: sensor's left, y: up, z: from sensor toward the person)"},
      {"fps", Fixed(world->fps(), 0)}};
  for (int f = 0; f < world->frame_count(); ++f) {
    KinectFrame truth;
    out.frames.push_back(world->Render(f, &truth));
    AppendKinectFrame(truth, f / world->fps(), &out.truth);
  }
  return out;
}

}  // namespace vt::vision
