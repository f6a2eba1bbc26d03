// The rooms of the depth world (issue #18): a floor, a back wall, an optional side wall and the
// furniture of a scene kind (a chair, a manual wheelchair, a chair at a table), built around a
// person so that none of it cuts into the space their upper body moves through.
//
// Room frame (vision/recording_world.h): metres, y up, the floor is y = 0, the person stands or
// sits near the origin facing +Z with their left at +X; the sensor is placed in front of them (at
// positive z) looking back. Every range below is drawn uniformly by RandomRoomOptions.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <random>
#include <string_view>
#include <vector>

#include "base/result.h"
#include "vision/triangle_mesh.h"

namespace vt::vision {

// kArmsInFront (issue #19) is the standing room for motions that hold the arms in front of the
// body with the hands toward the sensor; the depth world turns the person to face the sensor
// (vision/depth_world.h).
enum class SceneKind { kStanding, kChair, kWheelchair, kTable, kArmsInFront };
// "standing", "chair", "wheelchair", "table" or "arms-front"; anything else is an error listing
// them.
Result<SceneKind> ParseSceneKind(std::string_view text);
const char* SceneKindName(SceneKind kind);
// Whether the person sits (chair, wheelchair, table).
bool IsSeatedScene(SceneKind kind);

// The person the room is built around, room frame, metres.
struct RoomRequest {
  // Axis-aligned bounds of the person's skin over the whole recording (joints padded by the
  // body's girth, about 0.12 m, will do).
  Eigen::Vector3d person_low = Eigen::Vector3d(-0.3, 0.0, -0.15);
  Eigen::Vector3d person_high = Eigen::Vector3d(0.3, 1.75, 0.15);
  // Seated kinds: the hip centre (Kinect SpineBase, or the middle of the hip joints) and the
  // height of the knee joints, 0 when unknown. SeatLegs (vision/recording_world.h) puts the
  // thighs level, so the two are about equal.
  Eigen::Vector3d hip_centre = Eigen::Vector3d(0.0, 0.5, 0.0);
  double knee_height_m = 0.0;
};

// What the room looks like; RandomRoomOptions draws every field in its range. Near-infrared
// albedos (at the 830-850 nm of structured-light and ToF sensors) are rough: matte paints and
// wood reflect 0.3-0.9 there; carbon-black rubber and many black plastics only a few percent.
struct RoomOptions {
  SceneKind kind = SceneKind::kStanding;

  // Floor and walls.
  // [0.3, 2.0]: from the rearmost point of the person and the furniture to the back wall: from a
  // patient against the wall to a clinic's open floor.
  double back_wall_gap_m = 1.0;
  double wall_height_m = 2.6;    // [2.4, 3.0]: residential to clinic ceilings.
  bool side_wall = false;        // Drawn with probability 1/2.
  bool side_wall_left = true;    // At the person's left (+X) or right; 1/2 each.
  double side_wall_gap_m = 0.8;  // [0.3, 1.5]: beyond the sideways reach of person and furniture.
  float floor_albedo = 0.4f;     // [0.15, 0.6]: carpet and dark wood to light vinyl.
  float wall_albedo = 0.7f;      // [0.4, 0.9]: painted plaster.

  // Furniture.
  float furniture_albedo = 0.45f;  // [0.2, 0.7]: wood, plastic, painted or anodised metal.
  float fabric_albedo = 0.35f;     // [0.05, 0.6]: seat cushion, sling; black nylon to light cloth.
  float tyre_albedo = 0.05f;       // [0.03, 0.1]: carbon-black rubber.
  // [0.04, 0.07]: the seat top below the hip centre. MakeHuman thighs reach 5-6 cm below the
  // hip-knee line (measured on male_average, male_heavy, female_elderly_short, male_tall_muscular
  // hires), so the seat sits just under the skin or a little pressed into it, as a cushion is.
  double seat_below_hip_m = 0.055;
  double seat_width_m = 0.46;  // [0.42, 0.50]: 16.5-20 in, chairs and adult wheelchairs.
  // [0.26, 0.32]: the seat's front edge ahead of the hip centre, behind the knee (thigh 0.35-0.45 m
  // for the bodies), so the whole seat is under the thighs.
  double seat_front_ahead_of_hip_m = 0.29;
  double backrest_gap_m = 0.02;      // [0.01, 0.05]: between the person's rearmost point and it.
  double backrest_height_m = 0.42;   // [0.35, 0.50]: above the seat (wheelchairs: 16 in = 0.41 m).
  double chair_leg_width_m = 0.035;  // [0.025, 0.045]
  double caster_diameter_m = 0.18;   // [0.125, 0.2]: 5-8 in front casters.
  double table_top_height_m = 0.74;  // [0.72, 0.76]: dining and office tables (28-30 in).
  double table_gap_m = 0.07;         // [0.03, 0.12]: table edge ahead of the belly.
  double table_width_m = 1.1;        // [0.8, 1.4]
  double table_depth_m = 0.75;       // [0.6, 0.9]
};

// Options for `kind` with every other field drawn from `rng`, always in the same order and from
// its raw 32-bit outputs (not std::uniform_real_distribution, whose algorithm differs between
// standard libraries), so a seed names one room on every machine.
RoomOptions RandomRoomOptions(SceneKind kind, std::mt19937* rng);
RoomOptions RandomRoomOptions(SceneKind kind, uint32_t seed);

// Constants of the rooms, metres, exposed for their tests.
// The upper-body box (UpperBodyBox) starts this far above the hip centre for seated kinds: above
// the armrests, which adult wheelchairs put 0.18-0.25 m above the seat (armrest height as
// ISO 7176-7 measures it); the room keeps them 2 cm below the box.
inline constexpr double kUpperBodyAboveHipM = 0.20;
// Manual wheelchair (typical adult chair, e.g. the ISO 7176-5 envelope): 24 in (0.61 m) rear
// wheels, their top being the lowest the upper-body box may start for a wheelchair.
inline constexpr double kRearWheelDiameterM = 0.61;

// The space the person's upper body moves through, which no furniture and no wall enters: the
// person's bounds, from the floor up for kStanding, and for seated kinds from the highest of
// kUpperBodyAboveHipM above the hips, the rear wheels' top (kWheelchair, plus 1 cm) and the table
// top (kTable). Beside and below it sit the seat, armrests, wheels and the table.
Eigen::AlignedBox3d UpperBodyBox(const RoomRequest& request, const RoomOptions& options);

// The seat top's height (metres) for seated kinds: the lower of the hip centre and the knee
// height (when known), minus seat_below_hip_m.
double SeatTopHeight(const RoomRequest& request, const RoomOptions& options);

// The table top's height: table_top_height_m, raised where needed so that its 3 cm top clears the
// seated thighs (which reach 0.12 m above the hip centre) by 4 cm.
double TableTopHeight(const RoomRequest& request, const RoomOptions& options);

// The room's meshes, room frame: [0] the floor (kFloor), [1] the back wall (kWall), then the side
// wall (kWall) when options.side_wall, then the furniture of options.kind (kFurniture; none for
// kStanding): kChair a chair; kWheelchair a manual wheelchair; kTable a chair and a table.
std::vector<TriangleMesh> BuildRoom(const RoomRequest& request, const RoomOptions& options);

}  // namespace vt::vision
