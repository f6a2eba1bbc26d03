#include "vision/room_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "vision/mesh_primitives.h"
#include "vision/seeded_draw.h"

namespace vt::vision {
namespace {

using Eigen::Vector3d;

// Measured on the MakeHuman hires bodies (male_average, male_heavy, male_tall_muscular,
// female_elderly_short, bind pose): the buttocks reach 0.10 m behind the SpineBase, the belly
// 0.13-0.21 m ahead of it, the thighs 0.12 m above the hip-knee line.
constexpr double kButtocksBehindHipM = 0.13;  // 3 cm margin: the backrest never cuts the back.
constexpr double kBellyAheadOfHipM = 0.22;
constexpr double kThighTopAboveHipM = 0.12;
constexpr double kTableThicknessM = 0.03;
constexpr double kTableKneeClearanceM = 0.04;

// Wheelchair parts (typical adult manual chair: 1 in frame tube, 24 x 1 3/8 in tyres, 20 in push
// rims, 10 in armrests above the seat).
constexpr double kTubeRadiusM = 0.0125;
constexpr double kTyreTubeRadiusM = 0.0175;
constexpr double kPushRimRadiusM = 0.265;
constexpr double kArmrestAboveSeatM = 0.23;
constexpr double kLowerRailHeightM = 0.17;
constexpr int kTubeSegments = 8;

// The floor and back wall reach this far to the sides and ahead of the person, so that no ray
// of a sensor up to 3.5 m away and 30 degrees off (vision/depth_sensor_pose.h) passes their ends
// within any depth sensor's range (about 8 m).
constexpr double kRoomHalfWidthM = 20.0;
constexpr double kRoomAheadM = 20.0;
// A side wall ends where a sensor up to 40 degrees off the person's front still sees past it.
constexpr double kSideWallCotangent = 1.19;  // cot(40 degrees)

float UniformF(std::mt19937* rng, double low, double high) {
  return static_cast<float>(UniformDraw(rng, low, high));
}

// The seat every seated kind shares.
struct Seat {
  double x = 0.0;  // Centre.
  double width = 0.46;
  double top = 0.45;    // Height of its top.
  double back = -0.15;  // z of the backrest's front face, the seat's rear edge.
  double front = 0.3;   // z of its front edge.
};

Seat SeatFor(const RoomRequest& request, const RoomOptions& options) {
  Seat seat;
  seat.x = request.hip_centre.x();
  seat.width = options.seat_width_m;
  seat.top = SeatTopHeight(request, options);
  seat.back = std::min(request.person_low.z(), request.hip_centre.z() - kButtocksBehindHipM) -
              options.backrest_gap_m;
  seat.front =
      std::max(request.hip_centre.z() + options.seat_front_ahead_of_hip_m, seat.back + 0.3);
  return seat;
}

TriangleMesh Chair(const Seat& seat, const RoomOptions& options) {
  const SurfaceLabel f = SurfaceLabel::kFurniture;
  const float wood = options.furniture_albedo;
  const double half = 0.5 * seat.width, leg = options.chair_leg_width_m;
  const double cushion = 0.05, panel = 0.025;
  const double rear = seat.back - leg;  // The rear legs stand behind the backrest's front face.
  TriangleMesh chair =
      MakeBox(Vector3d(seat.x - half, seat.top - cushion, rear),
              Vector3d(seat.x + half, seat.top, seat.front), f, options.fabric_albedo);
  for (double side : {-1.0, 1.0}) {
    const double x0 = side < 0 ? seat.x - half : seat.x + half - leg;
    // Front leg to the seat, rear leg on up as the backrest's post.
    AppendMesh(MakeBox(Vector3d(x0, 0.0, seat.front - leg),
                       Vector3d(x0 + leg, seat.top - cushion, seat.front), f, wood),
               &chair);
    AppendMesh(
        MakeBox(Vector3d(x0, 0.0, rear),
                Vector3d(x0 + leg, seat.top + options.backrest_height_m, seat.back), f, wood),
        &chair);
  }
  AppendMesh(
      MakeBox(Vector3d(seat.x - half, seat.top + 0.12, seat.back - panel),
              Vector3d(seat.x + half, seat.top + options.backrest_height_m, seat.back), f, wood),
      &chair);
  return chair;
}

TriangleMesh Tube(const Vector3d& a, const Vector3d& b, float albedo) {
  return MakeCylinder(a, b, kTubeRadiusM, kTubeSegments, true, SurfaceLabel::kFurniture, albedo);
}

// A manual wheelchair under `seat`, armrests kept below `arm_limit_m`.
TriangleMesh Wheelchair(const Seat& seat, const RoomOptions& options, double arm_limit_m) {
  const SurfaceLabel f = SurfaceLabel::kFurniture;
  const float metal = options.furniture_albedo, cloth = options.fabric_albedo;
  const float rubber = options.tyre_albedo;
  const double half = 0.5 * seat.width, top = seat.top;
  const double handle_y = top + options.backrest_height_m + 0.04;
  const double caster_r = 0.5 * options.caster_diameter_m;
  const double caster_z = seat.front - 0.04;  // The caster trails its swivel.
  const double wheel_r = 0.5 * kRearWheelDiameterM;
  const double axle_z = seat.back + 0.06;  // Rear axle a little ahead of the backrest.
  const double arm_top = std::min(top + kArmrestAboveSeatM, arm_limit_m);
  // Sling seat and sling backrest.
  TriangleMesh chair = MakeBox(Vector3d(seat.x - half, top - 0.012, seat.back),
                               Vector3d(seat.x + half, top, seat.front), f, cloth);
  AppendMesh(MakeBox(Vector3d(seat.x - half, top + 0.04, seat.back - 0.012),
                     Vector3d(seat.x + half, top + options.backrest_height_m, seat.back), f, cloth),
             &chair);
  for (double side : {-1.0, 1.0}) {
    const double x = seat.x + side * (half + kTubeRadiusM);  // Side frame.
    const double cane_z = seat.back - kTubeRadiusM;
    AppendMesh(Tube({x, top - 0.02, cane_z}, {x, top - 0.02, seat.front}, metal), &chair);
    AppendMesh(Tube({x, kLowerRailHeightM, cane_z}, {x, kLowerRailHeightM, seat.front}, metal),
               &chair);
    AppendMesh(Tube({x, kLowerRailHeightM, cane_z}, {x, handle_y, cane_z}, metal), &chair);
    AppendMesh(Tube({x, handle_y, cane_z}, {x, handle_y, cane_z - 0.04}, metal), &chair);
    AppendMesh(MakeCylinder({x, handle_y, cane_z - 0.04}, {x, handle_y, cane_z - 0.14}, 0.016,
                            kTubeSegments, true, f, rubber),
               &chair);  // Push handle grip.
    // Front post down to the caster's swivel, fork and caster.
    const double crown_y = 2.0 * caster_r + 0.015;
    AppendMesh(Tube({x, top - 0.02, seat.front}, {x, crown_y + 0.015, seat.front}, metal), &chair);
    AppendMesh(MakeBox({x - 0.025, crown_y, caster_z - 0.015},
                       {x + 0.025, crown_y + 0.015, seat.front + kTubeRadiusM}, f, metal),
               &chair);
    for (double fork : {-1.0, 1.0}) {
      AppendMesh(MakeBox({x + fork * 0.022 - 0.003, caster_r - 0.01, caster_z - 0.012},
                         {x + fork * 0.022 + 0.003, crown_y, caster_z + 0.012}, f, metal),
                 &chair);
    }
    AppendMesh(MakeCylinder({x - 0.015, caster_r, caster_z}, {x + 0.015, caster_r, caster_z},
                            caster_r, 16, true, f, rubber),
               &chair);
    // Armrest: two posts and a pad.
    for (double post_z : {seat.back + 0.08, seat.back + 0.30}) {
      AppendMesh(Tube({x, top - 0.02, post_z}, {x, arm_top - 0.03, post_z}, metal), &chair);
    }
    AppendMesh(MakeBox({x - 0.025, arm_top - 0.03, seat.back + 0.05},
                       {x + 0.025, arm_top, seat.back + 0.33}, f, cloth),
               &chair);
    // Footrest hanger and plate under the feet.
    const double plate_z = seat.front + 0.14;
    AppendMesh(Tube({x, top - 0.02, seat.front}, {x, 0.08, plate_z}, metal), &chair);
    const double inner = seat.x + side * 0.01;
    AppendMesh(MakeBox({std::min(inner, x), 0.05, plate_z - 0.08},
                       {std::max(inner, x), 0.06, plate_z + 0.06}, f, metal),
               &chair);
    // Rear wheel outside the frame: axle plate, hub, tyre, rim and push rim.
    const double wheel_x = x + side * 0.045;
    const Vector3d axle(wheel_x, wheel_r, axle_z), along(1.0, 0.0, 0.0);
    AppendMesh(MakeBox({x - 0.004, kLowerRailHeightM, seat.back - 0.02},
                       {x + 0.004, wheel_r + 0.03, axle_z + 0.03}, f, metal),
               &chair);
    AppendMesh(MakeCylinder({x, wheel_r, axle_z}, {wheel_x + side * 0.03, wheel_r, axle_z}, 0.03,
                            12, true, f, metal),
               &chair);
    AppendMesh(
        MakeTorus(axle, along, wheel_r - kTyreTubeRadiusM, kTyreTubeRadiusM, 48, 8, f, rubber),
        &chair);
    AppendMesh(MakeTorus(axle, along, wheel_r - kTyreTubeRadiusM - 0.02, 0.008, 48, 6, f, metal),
               &chair);
    AppendMesh(MakeTorus(axle + Vector3d(side * 0.035, 0.0, 0.0), along, kPushRimRadiusM, 0.0095,
                         48, 6, f, metal),
               &chair);
  }
  // Cross bar under the seat between the lower rails.
  AppendMesh(Tube({seat.x - half, kLowerRailHeightM, axle_z},
                  {seat.x + half, kLowerRailHeightM, axle_z}, metal),
             &chair);
  return chair;
}

// A four-legged table whose front edge is ahead of the belly.
TriangleMesh Table(const RoomRequest& request, const RoomOptions& options) {
  const SurfaceLabel f = SurfaceLabel::kFurniture;
  const float wood = options.furniture_albedo;
  const double top = TableTopHeight(request, options);
  const double x = request.hip_centre.x(), half = 0.5 * options.table_width_m;
  const double front = request.hip_centre.z() + kBellyAheadOfHipM + options.table_gap_m;
  const double back = front + options.table_depth_m;
  const double leg = 0.05, inset = 0.04;
  TriangleMesh table = MakeBox(Vector3d(x - half, top - kTableThicknessM, front),
                               Vector3d(x + half, top, back), f, wood);
  for (double leg_x : {x - half + inset, x + half - inset - leg}) {
    for (double leg_z : {front + inset, back - inset - leg}) {
      AppendMesh(MakeBox(Vector3d(leg_x, 0.0, leg_z),
                         Vector3d(leg_x + leg, top - kTableThicknessM, leg_z + leg), f, wood),
                 &table);
    }
  }
  return table;
}

}  // namespace

Result<SceneKind> ParseSceneKind(std::string_view text) {
  for (SceneKind kind : {SceneKind::kStanding, SceneKind::kChair, SceneKind::kWheelchair,
                         SceneKind::kTable, SceneKind::kArmsInFront}) {
    if (text == SceneKindName(kind)) return kind;
  }
  return Error{"", 0,
               "unknown scene \"" + std::string(text) +
                   "\" (expected standing, chair, wheelchair, table or arms-front)"};
}

bool IsSeatedScene(SceneKind kind) {
  return kind == SceneKind::kChair || kind == SceneKind::kWheelchair || kind == SceneKind::kTable;
}

const char* SceneKindName(SceneKind kind) {
  switch (kind) {
    case SceneKind::kStanding:
      return "standing";
    case SceneKind::kChair:
      return "chair";
    case SceneKind::kWheelchair:
      return "wheelchair";
    case SceneKind::kTable:
      return "table";
    case SceneKind::kArmsInFront:
      return "arms-front";
  }
  return "standing";
}

RoomOptions RandomRoomOptions(SceneKind kind, std::mt19937* rng) {
  RoomOptions o;
  o.kind = kind;
  // Every field is drawn whatever the kind, so the generator is left in the same state.
  o.back_wall_gap_m = UniformDraw(rng, 0.3, 2.0);
  o.wall_height_m = UniformDraw(rng, 2.4, 3.0);
  o.side_wall = (*rng)() % 2 == 0;
  o.side_wall_left = (*rng)() % 2 == 0;
  o.side_wall_gap_m = UniformDraw(rng, 0.3, 1.5);
  o.floor_albedo = UniformF(rng, 0.15, 0.6);
  o.wall_albedo = UniformF(rng, 0.4, 0.9);
  o.furniture_albedo = UniformF(rng, 0.2, 0.7);
  o.fabric_albedo = UniformF(rng, 0.05, 0.6);
  o.tyre_albedo = UniformF(rng, 0.03, 0.1);
  o.seat_below_hip_m = UniformDraw(rng, 0.04, 0.07);
  o.seat_width_m = UniformDraw(rng, 0.42, 0.50);
  o.seat_front_ahead_of_hip_m = UniformDraw(rng, 0.26, 0.32);
  o.backrest_gap_m = UniformDraw(rng, 0.01, 0.05);
  o.backrest_height_m = UniformDraw(rng, 0.35, 0.50);
  o.chair_leg_width_m = UniformDraw(rng, 0.025, 0.045);
  o.caster_diameter_m = UniformDraw(rng, 0.125, 0.2);
  o.table_top_height_m = UniformDraw(rng, 0.72, 0.76);
  o.table_gap_m = UniformDraw(rng, 0.03, 0.12);
  o.table_width_m = UniformDraw(rng, 0.8, 1.4);
  o.table_depth_m = UniformDraw(rng, 0.6, 0.9);
  return o;
}

RoomOptions RandomRoomOptions(SceneKind kind, uint32_t seed) {
  std::mt19937 rng(seed);
  return RandomRoomOptions(kind, &rng);
}

double SeatTopHeight(const RoomRequest& request, const RoomOptions& options) {
  double support = request.hip_centre.y();
  if (request.knee_height_m > 0.0) support = std::min(support, request.knee_height_m);
  return support - options.seat_below_hip_m;
}

double TableTopHeight(const RoomRequest& request, const RoomOptions& options) {
  return std::max(options.table_top_height_m, request.hip_centre.y() + kThighTopAboveHipM +
                                                  kTableThicknessM + kTableKneeClearanceM);
}

Eigen::AlignedBox3d UpperBodyBox(const RoomRequest& request, const RoomOptions& options) {
  Vector3d low = request.person_low;
  if (IsSeatedScene(options.kind)) {
    double bottom = request.hip_centre.y() + kUpperBodyAboveHipM;
    if (options.kind == SceneKind::kWheelchair)
      bottom = std::max(bottom, kRearWheelDiameterM + 0.01);
    if (options.kind == SceneKind::kTable)
      bottom = std::max(bottom, TableTopHeight(request, options));
    low.y() = std::max(low.y(), bottom);
  }
  Vector3d high = request.person_high;
  high.y() = std::max(high.y(), low.y());
  return Eigen::AlignedBox3d(low, high);
}

std::vector<TriangleMesh> BuildRoom(const RoomRequest& request, const RoomOptions& options) {
  std::vector<TriangleMesh> furniture;
  const double box_bottom = UpperBodyBox(request, options).min().y();
  if (IsSeatedScene(options.kind)) {
    const Seat seat = SeatFor(request, options);
    if (options.kind == SceneKind::kWheelchair) {
      furniture.push_back(Wheelchair(seat, options, box_bottom - 0.02));
    } else {
      furniture.push_back(Chair(seat, options));
    }
    if (options.kind == SceneKind::kTable) furniture.push_back(Table(request, options));
  }

  // The walls stand clear of the person and of the furniture.
  Vector3d low = request.person_low, high = request.person_high;
  for (const TriangleMesh& mesh : furniture) {
    for (const Eigen::Vector3f& p : mesh.positions) {
      low = low.cwiseMin(p.cast<double>());
      high = high.cwiseMax(p.cast<double>());
    }
  }
  const double back_z = low.z() - options.back_wall_gap_m;
  const double far_z = std::max(high.z(), 0.0) + kRoomAheadM;
  const double h = options.wall_height_m;

  std::vector<TriangleMesh> room;
  room.push_back(
      MakeQuad(Vector3d(-kRoomHalfWidthM, 0.0, far_z), Vector3d(2.0 * kRoomHalfWidthM, 0.0, 0.0),
               Vector3d(0.0, 0.0, back_z - far_z), SurfaceLabel::kFloor, options.floor_albedo));
  room.push_back(MakeQuad(Vector3d(-kRoomHalfWidthM, 0.0, back_z),
                          Vector3d(2.0 * kRoomHalfWidthM, 0.0, 0.0), Vector3d(0.0, h, 0.0),
                          SurfaceLabel::kWall, options.wall_albedo));
  if (options.side_wall) {
    const Vector3d centre = 0.5 * (request.person_low + request.person_high);
    const double x = options.side_wall_left ? high.x() + options.side_wall_gap_m
                                            : low.x() - options.side_wall_gap_m;
    const double end_z = centre.z() + kSideWallCotangent * std::abs(x - centre.x());
    // Wound to face the person (the renderer sees both sides; sensor models may not).
    const Vector3d along(0.0, 0.0, end_z - back_z), up(0.0, h, 0.0);
    room.push_back(options.side_wall_left ? MakeQuad(Vector3d(x, 0.0, back_z), along, up,
                                                     SurfaceLabel::kWall, options.wall_albedo)
                                          : MakeQuad(Vector3d(x, 0.0, back_z), up, along,
                                                     SurfaceLabel::kWall, options.wall_albedo));
  }
  for (TriangleMesh& mesh : furniture) room.push_back(std::move(mesh));
  return room;
}

}  // namespace vt::vision
