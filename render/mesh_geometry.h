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

// The square [-1, 1]^2 as two triangles: vertex = (x, y, 0, 0). Each joint's sphere is one of
// these facing the eye, ray cast per fragment (render/shaders.h).
UnitMesh UnitSquare();

// A capped tapered cylinder along its own axis: vertex = (cos a, sin a, t, cap), t in {0, 1} the
// end the vertex belongs to, cap 0 on the side, -1 on the start disc, +1 on the end disc (disc
// centres have cos = sin = 0). The vertex shader places it between two points with two radii.
// `segments` >= 3 around.
UnitMesh UnitTaperedCylinder(int segments);

}  // namespace vt::render
