// The unit meshes every figure is drawn from, as plain vertex and index arrays (no GL): the
// renderer uploads them once and draws each joint and bone as an instance of them.
#pragma once

#include <cstdint>
#include <vector>

namespace vt::render {

struct UnitMesh {
  // Four floats per vertex (see the functions below for their meaning).
  std::vector<float> vertices;
  // Triangles, three indices each, counter-clockwise seen from outside.
  std::vector<uint16_t> indices;
};

// A unit sphere: vertex = (x, y, z, 0), on the sphere of radius 1 (so also its normal).
// `rings` >= 2 latitude bands, `segments` >= 3 longitude bands.
UnitMesh UnitSphere(int rings, int segments);

// A capped tapered cylinder along its own axis: vertex = (cos a, sin a, t, cap), t in {0, 1} the
// end the vertex belongs to, cap 0 on the side, -1 on the start disc, +1 on the end disc (disc
// centres have cos = sin = 0). The vertex shader places it between two points with two radii.
// `segments` >= 3 around.
UnitMesh UnitTaperedCylinder(int segments);

}  // namespace vt::render
