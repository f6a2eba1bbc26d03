#include "render/shaders.h"

namespace vt::render {

std::string ShaderSource(std::string_view body, bool gles) {
  std::string source = gles ? "#version 300 es\nprecision highp float;\n" : "#version 330 core\n";
  source += body;
  return source;
}

const std::string_view kSphereImpostorVertexShader = R"(
layout(location = 0) in vec4 a_position;  // a corner of [-1, 1]^2
layout(location = 1) in vec4 a_centre_radius;
layout(location = 2) in vec4 a_colour;
uniform mat4 u_view_projection;
uniform vec3 u_eye;
out vec3 v_world;
out vec4 v_sphere;
out vec4 v_colour;
void main() {
  // A square facing the eye through the sphere's centre, a little larger than the sphere: seen
  // from a finite distance its outline is a circle of radius r * D / sqrt(D^2 - r^2) in that
  // plane, under 5 % more than r while the eye is 3.3 radii away or farther.
  vec3 c = a_centre_radius.xyz;
  float r = a_centre_radius.w;
  vec3 to_eye = normalize(u_eye - c);
  vec3 helper = abs(to_eye.y) < 0.9 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
  vec3 right = normalize(cross(helper, to_eye));
  vec3 up = cross(to_eye, right);
  v_world = c + 1.05 * r * (a_position.x * right + a_position.y * up);
  v_sphere = a_centre_radius;
  v_colour = a_colour;
  gl_Position = u_view_projection * vec4(v_world, 1.0);
}
)";

const std::string_view kTaperedCylinderVertexShader = R"(
layout(location = 0) in vec4 a_ring;  // cos, sin, t, cap
layout(location = 1) in vec4 a_start;  // centre, radius
layout(location = 2) in vec4 a_end;
layout(location = 3) in vec4 a_colour;
uniform mat4 u_view_projection;
out vec3 v_normal;
out vec4 v_colour;
void main() {
  vec3 axis = a_end.xyz - a_start.xyz;
  float len = max(length(axis), 1e-6);
  vec3 w = axis / len;
  vec3 helper = abs(w.y) < 0.9 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
  vec3 u = normalize(cross(helper, w));
  vec3 v = cross(w, u);
  vec3 radial = a_ring.x * u + a_ring.y * v;
  float r = mix(a_start.w, a_end.w, a_ring.z);
  vec3 world = mix(a_start.xyz, a_end.xyz, a_ring.z) + r * radial;
  // The side's normal leans toward the thin end by the taper's slope.
  v_normal = a_ring.w == 0.0 ? normalize(radial * len + w * (a_start.w - a_end.w))
                             : w * a_ring.w;
  v_colour = a_colour;
  gl_Position = u_view_projection * vec4(world, 1.0);
}
)";

const std::string_view kLitShading = R"(
uniform vec3 u_to_eye;  // unit direction toward the camera
uniform float u_emissive;
// The colour of a surface of `colour` with unit normal `n`.
vec3 Shade(vec3 n, vec4 colour) {
  // Key light from above, in front of the figures (toward the camera) and a little to the left.
  vec3 l = normalize(vec3(0.35, 0.8, -0.55));
  vec3 view = u_to_eye;
  float diffuse = max(dot(n, l), 0.0);
  vec3 ambient = mix(vec3(0.28), vec3(0.52), 0.5 + 0.5 * n.y);
  vec3 h = normalize(l + view);
  // Powers by multiplication: llvmpipe evaluates pow() as exp2(log2()) per fragment, which
  // cost more than the rest of the shader.
  float s1 = max(dot(n, h), 0.0);
  float s2 = s1 * s1;
  float s4 = s2 * s2;
  float s8 = s4 * s4;
  float s32 = s8 * s8 * s8 * s8;
  float specular = diffuse > 0.0 ? 0.30 * s32 * s8 : 0.0;
  float r1 = 1.0 - max(dot(n, view), 0.0);
  float rim = 0.12 * r1 * r1 * r1;
  vec3 c = colour.rgb * (ambient + 0.62 * diffuse) + vec3(specular + rim);
  return min(mix(c, colour.rgb, u_emissive), vec3(1.0));
}
)";

const std::string_view kMeshFragmentShader = R"(
in vec3 v_normal;
in vec4 v_colour;
layout(location = 0) out vec4 frag_colour;
void main() { frag_colour = vec4(Shade(normalize(v_normal), v_colour), v_colour.a); }
)";

const std::string_view kSkinnedVertexShader = R"(
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in float a_region;
layout(location = 3) in vec4 a_joints;  // indices, as floats
layout(location = 4) in vec4 a_weights;
uniform mat4 u_view_projection;
uniform vec4 u_bones[192];  // 3 rows per joint: render/avatar_mesh.h, kMaxAvatarJoints
out vec3 v_normal;
// The vertex's region one-hot (regions 0-3, then 4): interpolated, the largest share picks the
// fragment's colour, so an outfit's edge runs sharp through a triangle instead of smearing
// across it (the low-poly body's triangles are centimetres wide).
out vec4 v_region_0123;
out float v_region_4;
vec3 Bone(int j, vec4 p) {
  return vec3(dot(u_bones[3 * j], p), dot(u_bones[3 * j + 1], p), dot(u_bones[3 * j + 2], p));
}
void main() {
  vec4 p = vec4(a_position, 1.0);
  vec4 n = vec4(a_normal, 0.0);
  vec3 world = vec3(0.0);
  vec3 normal = vec3(0.0);
  for (int k = 0; k < 4; ++k) {
    int j = int(a_joints[k] + 0.5);
    world += a_weights[k] * Bone(j, p);
    // A bone stretched along itself (vision/body_pin.h) tilts normals a little; at the stretches
    // it allows that is invisible, so the rows serve the normals too.
    normal += a_weights[k] * Bone(j, n);
  }
  v_normal = normal;
  float r = floor(a_region + 0.5);
  v_region_0123 = vec4(equal(vec4(r), vec4(0.0, 1.0, 2.0, 3.0)));
  v_region_4 = r == 4.0 ? 1.0 : 0.0;
  gl_Position = u_view_projection * vec4(world, 1.0);
}
)";

const std::string_view kSkinnedFragmentShader = R"(
in vec3 v_normal;
in vec4 v_region_0123;
in float v_region_4;
uniform vec4 u_palette[5];
uniform float u_alpha;
uniform vec4 u_inside;
layout(location = 0) out vec4 frag_colour;
void main() {
  vec4 w = v_region_0123;
  vec4 colour = u_palette[4];
  float best = v_region_4;
  if (w.x > best) { best = w.x; colour = u_palette[0]; }
  if (w.y > best) { best = w.y; colour = u_palette[1]; }
  if (w.z > best) { best = w.z; colour = u_palette[2]; }
  if (w.w > best) { colour = u_palette[3]; }
  float alpha = colour.a * u_alpha;
  if (!gl_FrontFacing) {
    frag_colour = vec4(u_inside.rgb, alpha);
    return;
  }
  frag_colour = vec4(Shade(normalize(v_normal), colour), alpha);
}
)";

const std::string_view kSphereImpostorFragmentShader = R"(
in vec3 v_world;
in vec4 v_sphere;
in vec4 v_colour;
uniform mat4 u_view_projection;
uniform vec3 u_eye;
// 1 with multisampling: the outline fades over a pixel into alpha (alpha to coverage) instead
// of being cut by the discard, which would alias it.
uniform int u_soft_edge;
layout(location = 0) out vec4 frag_colour;
void main() {
  // The eye's ray through this fragment against the sphere (ray casting, so the outline, the
  // depth and the normal are exact under perspective).
  vec3 dir = normalize(v_world - u_eye);
  vec3 oc = u_eye - v_sphere.xyz;
  float b = dot(oc, dir);
  float h = b * b - dot(oc, oc) + v_sphere.w * v_sphere.w;  // < 0: the ray misses
  float edge = 1.0;
  if (u_soft_edge == 1) {
    edge = clamp(0.5 + h / max(fwidth(h), 1e-12), 0.0, 1.0);
    if (edge <= 0.0) discard;
  } else if (h < 0.0) {
    discard;
  }
  vec3 hit = u_eye + (-b - sqrt(max(h, 0.0))) * dir;
  vec4 clip = u_view_projection * vec4(hit, 1.0);
  gl_FragDepth = 0.5 + 0.5 * clip.z / clip.w;
  vec3 n = (hit - v_sphere.xyz) / v_sphere.w;
  frag_colour = vec4(Shade(n, v_colour), v_colour.a * edge);
}
)";

const std::string_view kFloorVertexShader = R"(
layout(location = 0) in vec2 a_corner;  // [-1, 1]^2
uniform mat4 u_view_projection;
uniform vec3 u_centre;  // floor point under the figures
uniform float u_half_size;
out vec2 v_from_centre;  // metres, on the floor
void main() {
  v_from_centre = a_corner * u_half_size;
  vec3 world = u_centre + vec3(v_from_centre.x, 0.0, v_from_centre.y);
  gl_Position = u_view_projection * vec4(world, 1.0);
}
)";

const std::string_view kFloorFragmentShader = R"(
in vec2 v_from_centre;
uniform vec4 u_floor_colour;
uniform vec4 u_background;
uniform float u_fade_start;
uniform float u_fade_end;
layout(location = 0) out vec4 frag_colour;
void main() {
  float far = smoothstep(u_fade_start, u_fade_end, length(v_from_centre));
  frag_colour = vec4(mix(u_floor_colour.rgb, u_background.rgb, far), 1.0);
}
)";

const std::string_view kShadowVertexShader = R"(
layout(location = 0) in vec2 a_corner;  // [-1, 1]^2
uniform mat4 u_view_projection;
uniform vec4 u_shadow;  // centre x, z, radius x, radius z
uniform float u_floor_y;
out vec2 v_corner;
void main() {
  v_corner = a_corner;
  vec3 world = vec3(u_shadow.x + a_corner.x * u_shadow.z, u_floor_y,
                    u_shadow.y + a_corner.y * u_shadow.w);
  gl_Position = u_view_projection * vec4(world, 1.0);
}
)";

const std::string_view kShadowFragmentShader = R"(
in vec2 v_corner;
layout(location = 0) out vec4 frag_colour;
void main() {
  frag_colour = vec4(0.0, 0.0, 0.0, 0.22 * (1.0 - smoothstep(0.2, 1.0, length(v_corner))));
}
)";

const std::string_view kTextVertexShader = R"(
layout(location = 0) in vec4 a_position_uv;  // pixels (y down), atlas uv
uniform vec2 u_viewport;
// 1: the framebuffer is drawn upside down (row 0 at the top, see Renderer), so y is not flipped;
// -1: a window's, row 0 at the bottom.
uniform float u_y_sign;
out vec2 v_uv;
void main() {
  v_uv = a_position_uv.zw;
  vec2 ndc = vec2(a_position_uv.x / u_viewport.x * 2.0 - 1.0,
                  u_y_sign * (a_position_uv.y / u_viewport.y * 2.0 - 1.0));
  gl_Position = vec4(ndc, 0.0, 1.0);
}
)";

const std::string_view kTextFragmentShader = R"(
in vec2 v_uv;
uniform sampler2D u_atlas;
uniform vec4 u_colour;
uniform int u_solid;  // 1: a flat panel, no atlas
layout(location = 0) out vec4 frag_colour;
void main() {
  float coverage = u_solid == 1 ? 1.0 : texture(u_atlas, v_uv).r;
  frag_colour = vec4(u_colour.rgb, u_colour.a * coverage);
}
)";

}  // namespace vt::render
