// The renderer's GLSL, written once for both OpenGL 3.3 core and OpenGL ES 3.0: the bodies are
// shared and only the version line (and ES's precision line) differ, see ShaderSource.
#pragma once

#include <string>
#include <string_view>

namespace vt::render {

// `body` with the version header of the context's flavour prepended.
std::string ShaderSource(std::string_view body, bool gles);

// Joint spheres as impostors: one square per sphere facing the eye (instanced: centre and
// radius, colour), the sphere itself ray cast per fragment. A sphere mesh smooth enough for a
// head cost llvmpipe hundreds of triangles a joint, most of a frame's set-up and rasterising.
extern const std::string_view kSphereImpostorVertexShader;
extern const std::string_view kSphereImpostorFragmentShader;
// Bones and arrows (instanced tapered cylinder: two ends with radii, colour per instance).
extern const std::string_view kTaperedCylinderVertexShader;
// The lighting both share, a GLSL function Shade(normal, colour) to put before either
// fragment shader: soft key light, sky/ground ambient, highlight, rim.
extern const std::string_view kLitShading;
// Lit meshes (the bones and arrows).
extern const std::string_view kMeshFragmentShader;
// Skinned human bodies (render/avatar_mesh.h): linear blend skinning of position and normal by
// up to four joints (bones as rows of 3x4 matrices, kMaxAvatarJoints of them), each vertex's
// colour from its region's palette entry.
extern const std::string_view kSkinnedVertexShader;
// Lit like the meshes; a back face (seen through the eye sockets or the mouth) is dark.
extern const std::string_view kSkinnedFragmentShader;
// The floor: a large grid, fading into the background far away (colour per vertex).
extern const std::string_view kFloorVertexShader;
extern const std::string_view kFloorFragmentShader;
// A soft round shadow under a figure: a blended quad just above the floor.
extern const std::string_view kShadowVertexShader;
extern const std::string_view kShadowFragmentShader;
// Screen-space textured quads of text (coverage atlas) and flat panels.
extern const std::string_view kTextVertexShader;
extern const std::string_view kTextFragmentShader;

}  // namespace vt::render
