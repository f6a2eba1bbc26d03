// The rooms: every kind has its floor, wall and furniture; seats sit a few centimetres under the
// hips and under the thighs; nothing enters the person's upper-body box; wheels and legs stand on
// the floor; the wheelchair and the table have their typical sizes; a seed names one room; and a
// room renders around a person from where the sensor would stand.
#include "vision/room_scene.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "vision/mesh_primitives.h"
#include "vision/scene_render.h"

namespace vt::vision {
namespace {

using Eigen::Vector3d;

constexpr SceneKind kKinds[] = {SceneKind::kStanding, SceneKind::kChair, SceneKind::kWheelchair,
                                SceneKind::kTable, SceneKind::kArmsInFront};

// Skin bounds over a recording of arm exercises (hands reach ahead, sideways and up), seated as
// SeatLegs seats the bodies (thighs level: knees at hip height), for a short, an average and a
// tall body; and one standing.
std::vector<RoomRequest> SeatedPeople() {
  std::vector<RoomRequest> out;
  const struct {
    double hip, reach, top;
  } people[] = {{0.43, 0.70, 1.45}, {0.51, 0.80, 1.62}, {0.57, 0.90, 1.80}};
  for (const auto& person : people) {
    RoomRequest r;
    r.hip_centre = Vector3d(0.02, person.hip, 0.01);
    r.knee_height_m = person.hip - 0.005;
    r.person_low = Vector3d(-person.reach, 0.0, -0.24);
    r.person_high = Vector3d(person.reach, person.top, person.reach);
    out.push_back(r);
  }
  return out;
}
RoomRequest StandingPerson() {
  RoomRequest r;
  r.person_low = Vector3d(-0.8, 0.0, -0.3);
  r.person_high = Vector3d(0.8, 2.1, 0.6);
  r.hip_centre = Vector3d(0.0, 0.92, 0.0);
  return r;
}

std::vector<const TriangleMesh*> Furniture(const std::vector<TriangleMesh>& room) {
  std::vector<const TriangleMesh*> out;
  for (const TriangleMesh& mesh : room) {
    if (mesh.label == SurfaceLabel::kFurniture) out.push_back(&mesh);
  }
  return out;
}

Vector3d Vertex(const TriangleMesh& mesh, size_t t, int k) {
  return mesh.positions[mesh.triangles[3 * t + k]].cast<double>();
}

// The height of the first furniture surface straight down from `from`, if any (Moller-Trumbore).
std::optional<double> FirstBelow(const std::vector<TriangleMesh>& room, const Vector3d& from) {
  std::optional<double> best;
  const Vector3d down(0.0, -1.0, 0.0);
  for (const TriangleMesh* mesh : Furniture(room)) {
    for (size_t t = 0; t < mesh->triangle_count(); ++t) {
      const Vector3d a = Vertex(*mesh, t, 0), e1 = Vertex(*mesh, t, 1) - a,
                     e2 = Vertex(*mesh, t, 2) - a;
      const Vector3d p = down.cross(e2);
      const double det = e1.dot(p);
      if (std::abs(det) < 1e-12) continue;
      const Vector3d s = from - a;
      const double u = s.dot(p) / det;
      const Vector3d q = s.cross(e1);
      const double v = down.dot(q) / det;
      const double distance = e2.dot(q) / det;
      if (u < 0.0 || v < 0.0 || u + v > 1.0 || distance < 0.0) continue;
      const double height = from.y() - distance;
      if (!best || height > *best) best = height;
    }
  }
  return best;
}

// Whether triangle a, b, c and `box` overlap (separating axes: the box's 3, the triangle's
// normal, and the 9 edge cross products; Akenine-Moller 2001).
bool Overlaps(const Vector3d& a, const Vector3d& b, const Vector3d& c,
              const Eigen::AlignedBox3d& box) {
  const Vector3d centre = box.center(), half = 0.5 * box.sizes();
  const Vector3d v[3] = {a - centre, b - centre, c - centre};
  const Vector3d edges[3] = {v[1] - v[0], v[2] - v[1], v[0] - v[2]};
  const auto separated = [&](const Vector3d& axis) {
    if (axis.squaredNorm() < 1e-18) return false;
    const double p0 = axis.dot(v[0]), p1 = axis.dot(v[1]), p2 = axis.dot(v[2]);
    const double r = half.dot(axis.cwiseAbs());
    return std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r;
  };
  for (int i = 0; i < 3; ++i) {
    if (separated(Vector3d::Unit(i))) return false;
    for (const Vector3d& e : edges) {
      if (separated(Vector3d::Unit(i).cross(e))) return false;
    }
  }
  return !separated(edges[0].cross(edges[1]));
}

// The number of triangles of `meshes` that enter `box` by more than 1 mm.
int TrianglesInside(const std::vector<const TriangleMesh*>& meshes, Eigen::AlignedBox3d box) {
  box.min() += Vector3d::Constant(1e-3);
  box.max() -= Vector3d::Constant(1e-3);
  int count = 0;
  for (const TriangleMesh* mesh : meshes) {
    for (size_t t = 0; t < mesh->triangle_count(); ++t) {
      count += Overlaps(Vertex(*mesh, t, 0), Vertex(*mesh, t, 1), Vertex(*mesh, t, 2), box) ? 1 : 0;
    }
  }
  return count;
}

Eigen::AlignedBox3d Bounds(const std::vector<const TriangleMesh*>& meshes) {
  Eigen::AlignedBox3d box;
  for (const TriangleMesh* mesh : meshes) {
    for (const Eigen::Vector3f& p : mesh->positions) box.extend(p.cast<double>());
  }
  return box;
}

TEST(RoomScene, ParsesAndNamesEveryKind) {
  for (SceneKind kind : kKinds) {
    auto parsed = ParseSceneKind(SceneKindName(kind));
    ASSERT_TRUE(parsed) << SceneKindName(kind);
    EXPECT_EQ(*parsed, kind);
  }
  EXPECT_STREQ(SceneKindName(SceneKind::kWheelchair), "wheelchair");
  auto bad = ParseSceneKind("sofa");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().reason.find("sofa"), std::string::npos);
  EXPECT_NE(bad.error().reason.find("wheelchair"), std::string::npos);
  EXPECT_FALSE(ParseSceneKind("Chair"));
}

TEST(RoomScene, EveryKindHasItsFloorBackWallAndFurniture) {
  for (SceneKind kind : kKinds) {
    const RoomRequest request = IsSeatedScene(kind) ? SeatedPeople()[1] : StandingPerson();
    for (uint32_t seed = 1; seed <= 10; ++seed) {
      const std::vector<TriangleMesh> room = BuildRoom(request, RandomRoomOptions(kind, seed));
      ASSERT_GE(room.size(), 2u);
      EXPECT_EQ(room[0].label, SurfaceLabel::kFloor);
      EXPECT_EQ(room[1].label, SurfaceLabel::kWall);
      const size_t expected_furniture = !IsSeatedScene(kind)        ? 0
                                        : kind == SceneKind::kTable ? 2
                                                                    : 1;
      EXPECT_EQ(Furniture(room).size(), expected_furniture) << SceneKindName(kind);
      for (const TriangleMesh& mesh : room) {
        EXPECT_GT(mesh.triangle_count(), 0u);
        for (uint32_t index : mesh.triangles) ASSERT_LT(index, mesh.positions.size());
        if (!mesh.vertex_albedo.empty()) {
          EXPECT_EQ(mesh.vertex_albedo.size(), mesh.positions.size());
        }
      }
      // The floor is y = 0 under the whole person; the back wall behind person and furniture.
      const Eigen::AlignedBox3d floor = Bounds({&room[0]});
      EXPECT_NEAR(floor.min().y(), 0.0, 1e-6);
      EXPECT_NEAR(floor.max().y(), 0.0, 1e-6);
      EXPECT_LT(floor.min().x(), request.person_low.x() - 2.0);
      EXPECT_GT(floor.max().x(), request.person_high.x() + 2.0);
      EXPECT_GT(floor.max().z(), request.person_high.z() + 4.0);  // Under the sensor too.
      const Eigen::AlignedBox3d wall = Bounds({&room[1]});
      EXPECT_LT(wall.sizes().z(), 1e-6);
      EXPECT_GT(wall.sizes().y(), 2.3);
      double rear = request.person_low.z();
      if (!Furniture(room).empty()) rear = std::min(rear, Bounds(Furniture(room)).min().z());
      EXPECT_LT(wall.max().z(), rear - 0.3 + 1e-6);
      EXPECT_GT(wall.max().z(), rear - 2.0 - 1e-6);
    }
  }
}

TEST(RoomScene, SeatIsAFewCentimetresBelowTheHipsUnderTheThighs) {
  for (SceneKind kind : {SceneKind::kChair, SceneKind::kWheelchair, SceneKind::kTable}) {
    for (const RoomRequest& request : SeatedPeople()) {
      for (uint32_t seed = 1; seed <= 10; ++seed) {
        const RoomOptions options = RandomRoomOptions(kind, seed);
        const std::vector<TriangleMesh> room = BuildRoom(request, options);
        const double hip = request.hip_centre.y();
        // Under the buttocks, the hip centre and the thighs up to 0.25 m ahead (the knees are
        // 0.35-0.45 m ahead), the first thing below is the seat.
        for (double ahead : {-0.08, 0.0, 0.12, 0.25}) {
          const Vector3d from = request.hip_centre + Vector3d(0.0, 0.0, ahead);
          const auto seat = FirstBelow(room, from);
          ASSERT_TRUE(seat) << SceneKindName(kind) << " seed " << seed << " ahead " << ahead;
          EXPECT_LT(*seat, hip - 0.03) << SceneKindName(kind) << " seed " << seed;
          EXPECT_GT(*seat, hip - 0.08) << SceneKindName(kind) << " seed " << seed;
        }
        EXPECT_NEAR(SeatTopHeight(request, options), hip - 0.005 - options.seat_below_hip_m, 1e-9);
      }
    }
  }
}

TEST(RoomScene, FurnitureAndWallsStayOutOfTheUpperBody) {
  int boxes = 0;
  for (SceneKind kind : kKinds) {
    std::vector<RoomRequest> people = SeatedPeople();
    if (!IsSeatedScene(kind)) people = {StandingPerson()};
    for (const RoomRequest& request : people) {
      for (uint32_t seed = 1; seed <= 25; ++seed) {
        const RoomOptions options = RandomRoomOptions(kind, seed);
        const std::vector<TriangleMesh> room = BuildRoom(request, options);
        const Eigen::AlignedBox3d box = UpperBodyBox(request, options);
        // The box is the real upper body: from at most 0.3 m above the hips (or a table top of
        // at most 0.76 m) to the head, over the whole reach.
        if (IsSeatedScene(kind)) {
          EXPECT_LE(box.min().y(), std::max(request.hip_centre.y() + 0.3, 0.76 + 1e-9));
          EXPECT_GE(box.min().y(), request.hip_centre.y() + kUpperBodyAboveHipM - 1e-9);
        } else {
          EXPECT_EQ(box.min().y(), request.person_low.y());
        }
        EXPECT_EQ(box.max(), request.person_high);
        ++boxes;
        std::vector<const TriangleMesh*> walls;
        for (const TriangleMesh& mesh : room) {
          if (mesh.label == SurfaceLabel::kWall) walls.push_back(&mesh);
        }
        EXPECT_EQ(TrianglesInside(Furniture(room), box), 0)
            << SceneKindName(kind) << " seed " << seed;
        // The walls stay out of the whole person.
        EXPECT_EQ(
            TrianglesInside(walls, Eigen::AlignedBox3d(request.person_low, request.person_high)),
            0);
        // The check can fail: the seat is inside the person's whole bounds (under the thighs).
        if (IsSeatedScene(kind)) {
          EXPECT_GT(TrianglesInside(Furniture(room),
                                    Eigen::AlignedBox3d(request.person_low, request.person_high)),
                    0);
        }
      }
    }
  }
  EXPECT_EQ(boxes, 25 * (2 + 3 * 3));  // two standing kinds, three seated ones with 3 people
}

TEST(RoomScene, FurnitureStandsOnTheFloor) {
  for (SceneKind kind : {SceneKind::kChair, SceneKind::kWheelchair, SceneKind::kTable}) {
    for (uint32_t seed = 1; seed <= 10; ++seed) {
      const std::vector<TriangleMesh> room =
          BuildRoom(SeatedPeople()[0], RandomRoomOptions(kind, seed));
      for (const TriangleMesh* piece : Furniture(room)) {
        const Eigen::AlignedBox3d bounds = Bounds({piece});
        EXPECT_GT(bounds.min().y(), -1e-4) << SceneKindName(kind);
        EXPECT_LT(bounds.min().y(), 2e-3) << SceneKindName(kind);
      }
    }
  }
}

TEST(RoomScene, WheelchairAndTableHaveTheirTypicalSizes) {
  for (uint32_t seed = 1; seed <= 20; ++seed) {
    for (const RoomRequest& request : SeatedPeople()) {
      const RoomOptions options = RandomRoomOptions(SceneKind::kWheelchair, seed);
      const Eigen::AlignedBox3d chair = Bounds(Furniture(BuildRoom(request, options)));
      // Adult manual wheelchairs: 0.6-0.7 m wide over the push rims, about 1 m long with the
      // footrests, 0.9-1.0 m to the push handles.
      EXPECT_GT(chair.sizes().x(), 0.58);
      EXPECT_LT(chair.sizes().x(), 0.72);
      EXPECT_GT(chair.sizes().z(), 0.8);
      EXPECT_LT(chair.sizes().z(), 1.2);
      EXPECT_GT(chair.max().y(), 0.75);
      EXPECT_LT(chair.max().y(), 1.15);

      const RoomOptions table_options = RandomRoomOptions(SceneKind::kTable, seed);
      const std::vector<TriangleMesh> room = BuildRoom(request, table_options);
      const Eigen::AlignedBox3d table = Bounds({Furniture(room).back()});
      EXPECT_GE(table.max().y(), 0.72 - 1e-9);
      EXPECT_LE(table.max().y(), std::max(0.76, TableTopHeight(request, table_options)) + 1e-9);
      // Its front edge ahead of the belly (0.13-0.21 m ahead of the hips on the bodies).
      EXPECT_GT(table.min().z(), request.hip_centre.z() + 0.24);
      EXPECT_LT(table.min().z(), request.hip_centre.z() + 0.40);
      // Straight down from the table's front part, the table top is the first thing hit.
      const auto top =
          FirstBelow(room, Vector3d(request.hip_centre.x(), 1.5, table.min().z() + 0.05));
      ASSERT_TRUE(top);
      EXPECT_NEAR(*top, table.max().y(), 1e-6);
    }
  }
}

TEST(RoomScene, ASeedNamesOneRoom) {
  const RoomRequest request = SeatedPeople()[1];
  for (SceneKind kind : kKinds) {
    const std::vector<TriangleMesh> one = BuildRoom(request, RandomRoomOptions(kind, 7u));
    const std::vector<TriangleMesh> again = BuildRoom(request, RandomRoomOptions(kind, 7u));
    std::mt19937 rng(7);
    const std::vector<TriangleMesh> from_rng = BuildRoom(request, RandomRoomOptions(kind, &rng));
    const std::vector<TriangleMesh> other = BuildRoom(request, RandomRoomOptions(kind, 8u));
    ASSERT_EQ(one.size(), again.size());
    ASSERT_EQ(one.size(), from_rng.size());
    for (size_t m = 0; m < one.size(); ++m) {
      EXPECT_EQ(one[m].positions, again[m].positions);
      EXPECT_EQ(one[m].positions, from_rng[m].positions);
      EXPECT_EQ(one[m].triangles, again[m].triangles);
      EXPECT_EQ(one[m].albedo, again[m].albedo);
    }
    // Another seed moves the back wall (its gap is drawn over 1.7 m) or changes an albedo.
    const bool differs = one.size() != other.size() ||
                         std::abs(one[1].positions[0].z() - other[1].positions[0].z()) > 0.01 ||
                         one[0].albedo != other[0].albedo;
    EXPECT_TRUE(differs) << SceneKindName(kind);
  }
}

TEST(RoomScene, DrawnOptionsStayInTheirRanges) {
  int side_walls = 0, left = 0;
  std::mt19937 rng(11);
  for (int i = 0; i < 300; ++i) {
    const RoomOptions o = RandomRoomOptions(SceneKind::kTable, &rng);
    EXPECT_EQ(o.kind, SceneKind::kTable);
    EXPECT_GE(o.back_wall_gap_m, 0.3);
    EXPECT_LE(o.back_wall_gap_m, 2.0);
    EXPECT_GE(o.wall_height_m, 2.4);
    EXPECT_LE(o.wall_height_m, 3.0);
    EXPECT_GE(o.side_wall_gap_m, 0.3);
    EXPECT_LE(o.side_wall_gap_m, 1.5);
    for (float albedo :
         {o.floor_albedo, o.wall_albedo, o.furniture_albedo, o.fabric_albedo, o.tyre_albedo}) {
      EXPECT_GE(albedo, 0.03f);
      EXPECT_LE(albedo, 0.9f);
    }
    EXPECT_GE(o.seat_below_hip_m, 0.04);
    EXPECT_LE(o.seat_below_hip_m, 0.07);
    EXPECT_GE(o.table_top_height_m, 0.72);
    EXPECT_LE(o.table_top_height_m, 0.76);
    EXPECT_GE(o.caster_diameter_m, 0.125);
    EXPECT_LE(o.caster_diameter_m, 0.2);
    side_walls += o.side_wall ? 1 : 0;
    left += o.side_wall_left ? 1 : 0;
  }
  EXPECT_GT(side_walls, 100);  // About half of 300.
  EXPECT_LT(side_walls, 200);
  EXPECT_GT(left, 100);
  EXPECT_LT(left, 200);
}

// The sensor in front of the person (2.5 m ahead, 1.1 m high, looking back at them, turned by up
// to 30 degrees) sees floor, walls and furniture, and no side wall hides the person's centre.
TEST(RoomScene, RoomRendersAroundThePersonFromTheSensor) {
  const RoomRequest request = SeatedPeople()[1];
  int side_walls = 0;
  for (uint32_t seed = 1; seed <= 12; ++seed) {
    RoomOptions options = RandomRoomOptions(SceneKind::kWheelchair, seed);
    side_walls += options.side_wall ? 1 : 0;
    for (double azimuth : {-0.52, 0.0, 0.52}) {
      std::vector<TriangleMesh> room = BuildRoom(request, options);
      // Sensor frame: x to the sensor's left (the person's right), y up, z toward the person.
      const Vector3d eye(2.5 * std::sin(azimuth), 1.1, 2.5 * std::cos(azimuth));
      Eigen::Matrix3d axes;
      axes.row(2) = (Vector3d(0.0, 0.8, 0.0) - eye).normalized();
      axes.row(0) = Vector3d::UnitY().cross(Vector3d(axes.row(2))).normalized();
      axes.row(1) = Vector3d(axes.row(2)).cross(Vector3d(axes.row(0)));
      Eigen::Isometry3d to_sensor = Eigen::Isometry3d::Identity();
      to_sensor.linear() = axes;
      to_sensor.translation() = -axes * eye;
      std::vector<const TriangleMesh*> meshes;
      for (TriangleMesh& mesh : room) {
        TransformMesh(to_sensor, &mesh);
        meshes.push_back(&mesh);
      }
      const IdealDepth image = RenderIdealDepth(meshes, DepthIntrinsics{});
      int counts[6] = {0, 0, 0, 0, 0, 0};
      for (SurfaceLabel label : image.label) ++counts[static_cast<int>(label)];
      EXPECT_GT(counts[static_cast<int>(SurfaceLabel::kFloor)], 1000) << seed;
      EXPECT_GT(counts[static_cast<int>(SurfaceLabel::kWall)], 1000) << seed;
      EXPECT_GT(counts[static_cast<int>(SurfaceLabel::kFurniture)], 1000) << seed;
      // The image centre looks at the person's seat or back: furniture or the wall behind it,
      // never a side wall in front of them (nearer than the person).
      const size_t centre = image.index(160, 120);
      EXPECT_GT(image.z_m[centre], 2.0f) << seed << " azimuth " << azimuth;
    }
  }
  EXPECT_GT(side_walls, 0);
}

}  // namespace
}  // namespace vt::vision
