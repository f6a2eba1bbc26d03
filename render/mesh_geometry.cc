#include "render/mesh_geometry.h"

#include <cmath>
#include <numbers>

namespace vt::render {

UnitMesh UnitSquare() {
  UnitMesh mesh;
  mesh.vertices = {-1, -1, 0, 0, 1, -1, 0, 0, 1, 1, 0, 0, -1, 1, 0, 0};
  mesh.indices = {0, 1, 2, 0, 2, 3};
  return mesh;
}

UnitMesh UnitTaperedCylinder(int segments) {
  UnitMesh mesh;
  // Side: two rings, start (t = 0) and end (t = 1).
  for (int ring = 0; ring < 2; ++ring) {
    for (int j = 0; j <= segments; ++j) {
      const double a = 2.0 * std::numbers::pi * j / segments;
      mesh.vertices.insert(mesh.vertices.end(),
                           {static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)),
                            static_cast<float>(ring), 0.0f});
    }
  }
  const int stride = segments + 1;
  for (int j = 0; j < segments; ++j) {
    const auto a = static_cast<uint16_t>(j);
    const auto b = static_cast<uint16_t>(j + 1);
    const auto c = static_cast<uint16_t>(stride + j + 1);
    const auto d = static_cast<uint16_t>(stride + j);
    mesh.indices.insert(mesh.indices.end(), {a, b, c, a, c, d});
  }
  // Discs: a centre and a ring at each end, facing away from the other end.
  for (int end = 0; end < 2; ++end) {
    const float t = static_cast<float>(end);
    const float cap = end == 0 ? -1.0f : 1.0f;
    const auto centre = static_cast<uint16_t>(mesh.vertices.size() / 4);
    mesh.vertices.insert(mesh.vertices.end(), {0.0f, 0.0f, t, cap});
    for (int j = 0; j <= segments; ++j) {
      const double a = 2.0 * std::numbers::pi * j / segments;
      mesh.vertices.insert(mesh.vertices.end(), {static_cast<float>(std::cos(a)),
                                                 static_cast<float>(std::sin(a)), t, cap});
    }
    for (int j = 0; j < segments; ++j) {
      const auto p = static_cast<uint16_t>(centre + 1 + j);
      const auto q = static_cast<uint16_t>(centre + 2 + j);
      if (end == 0) {
        mesh.indices.insert(mesh.indices.end(), {centre, q, p});
      } else {
        mesh.indices.insert(mesh.indices.end(), {centre, p, q});
      }
    }
  }
  return mesh;
}

}  // namespace vt::render
