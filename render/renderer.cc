#include "render/renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

#include "render/body_pass.h"
#include "render/gl_program.h"
#include "render/letterbox.h"
#include "render/mesh_geometry.h"
#include "render/shaders.h"

namespace vt::render {
namespace {

// Bone mesh resolution: smooth outlines of 0.1 m wide limbs on a 720-line screen.
constexpr int kCylinderSegments = 14;
// The joint spheres are exact (ray cast) while the bones are prisms whose flat sides lie inside
// their radius by this factor; a sphere of the full radius bulges out of every side where a bone
// meets it, as a ring of beads, so it is drawn this much smaller.
const float kJointSphereScale = static_cast<float>(std::cos(std::numbers::pi / kCylinderSegments));
// The distances (from under the figures) over which the floor fades into the background,
// metres: a calm horizon rather than a hard edge. The floor is one square reaching the end of
// the fade; past it the clear colour is the same background.
constexpr float kFloorFadeStartM = 2.5f;
constexpr float kFloorFadeEndM = 7.0f;
// Arrow proportions, as fractions of its length (and a floor in metres so short ones still read).
constexpr double kArrowShaftRadiusM = 0.018;
constexpr double kArrowHeadRadiusM = 0.045;
constexpr double kArrowHeadFraction = 0.35;
// How much a highlight glows in its own colour (0 lit like a figure, 1 flat).
constexpr float kHighlightEmissive = 0.45f;
constexpr int kMaxShadows = 4;

// One text atlas uploaded as a texture; `uploaded` is the atlas generation the texture holds.
struct AtlasTexture {
  bool bold = false;
  int line_px = 0;
  GlyphAtlas atlas;
  GLuint texture = 0;
  int64_t uploaded = -1;
};

struct Program {
  GLuint id = 0;
  GLint view_projection = -1;
  GLint to_eye = -1;
  GLint emissive = -1;
  // The sphere impostors' only.
  GLint eye = -1;
  GLint soft_edge = -1;
};

std::string GlErrorName(GLenum error) {
  switch (error) {
    case GL_INVALID_ENUM:
      return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
      return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
      return "GL_INVALID_OPERATION";
    case GL_OUT_OF_MEMORY:
      return "GL_OUT_OF_MEMORY";
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      return "GL_INVALID_FRAMEBUFFER_OPERATION";
    default:
      return "GL error " + std::to_string(error);
  }
}

void Push(std::vector<float>* out, const Eigen::Vector3d& v, double w) {
  out->push_back(static_cast<float>(v.x()));
  out->push_back(static_cast<float>(v.y()));
  out->push_back(static_cast<float>(v.z()));
  out->push_back(static_cast<float>(w));
}
void Push(std::vector<float>* out, const Rgba& c) { out->insert(out->end(), {c.r, c.g, c.b, c.a}); }

}  // namespace

struct Renderer::State {
  GlContext context;
  int width = 0;
  int height = 0;
  int samples = 0;
  bool has_depth_in_resolve = false;
  std::string font_path;
  std::string bold_font_path;
  // The first font that could not be opened; its texts are left out of the frames.
  std::optional<Error> font_failure;

  Program sphere, cylinder;
  GLuint floor_program = 0, text_program = 0;
  GLint floor_view_projection = -1, floor_centre = -1, floor_half_size = -1, floor_colour = -1,
        floor_background = -1, floor_fade_start = -1, floor_fade_end = -1;
  GLuint shadow_program = 0;
  GLint shadow_view_projection = -1, shadow_rect = -1, shadow_floor_y = -1;
  GLint text_viewport = -1, text_atlas = -1, text_colour = -1, text_solid = -1, text_y_sign = -1;

  GLuint sphere_vao = 0, sphere_vertices = 0, sphere_indices = 0, sphere_instances = 0;
  GLuint cylinder_vao = 0, cylinder_vertices = 0, cylinder_indices = 0, cylinder_instances = 0;
  GLuint quad_vao = 0, quad_vertices = 0;
  GLuint text_vao = 0, text_vertices = 0;
  GLsizei sphere_index_count = 0, cylinder_index_count = 0;
  size_t sphere_capacity = 0, cylinder_capacity = 0, text_capacity = 0;  // bytes

  GLuint draw_fbo = 0, resolve_fbo = 0;
  GLuint draw_colour = 0, draw_depth = 0, resolve_colour = 0;

  std::vector<AtlasTexture> atlases;
  std::vector<float> sphere_data, highlight_data, cylinder_data, text_data;
  // Figures with colour alpha < 1 (the patient over the therapist, superimposed).
  std::vector<float> clear_sphere_data, clear_cylinder_data;
  std::vector<GlyphQuad> quads;
  BodyPass bodies;

  explicit State(GlContext made) : context(std::move(made)) {}

  ~State() {
    if (!context.valid() || !context.MakeCurrent().ok()) return;
    const GlApi& gl = context.gl();
    bodies.Release();
    for (GLuint program : {sphere.id, cylinder.id, floor_program, shadow_program, text_program}) {
      if (program != 0) gl.DeleteProgram(program);
    }
    const std::array<GLuint, 4> vaos = {sphere_vao, cylinder_vao, quad_vao, text_vao};
    gl.DeleteVertexArrays(static_cast<GLsizei>(vaos.size()), vaos.data());
    const std::array<GLuint, 8> buffers = {sphere_vertices,   sphere_indices,   sphere_instances,
                                           cylinder_vertices, cylinder_indices, cylinder_instances,
                                           quad_vertices,     text_vertices};
    gl.DeleteBuffers(static_cast<GLsizei>(buffers.size()), buffers.data());
    const std::array<GLuint, 2> fbos = {draw_fbo, resolve_fbo};
    gl.DeleteFramebuffers(static_cast<GLsizei>(fbos.size()), fbos.data());
    const std::array<GLuint, 3> rbs = {draw_colour, draw_depth, resolve_colour};
    gl.DeleteRenderbuffers(static_cast<GLsizei>(rbs.size()), rbs.data());
    for (const AtlasTexture& atlas : atlases) gl.DeleteTextures(1, &atlas.texture);
  }

  const GlApi& gl() const { return context.gl(); }

  Result<GLuint> Link(std::string_view vertex, std::string_view fragment, const char* what) {
    return LinkProgram(gl(), context.is_gles(), vertex, fragment, what);
  }

  Result<Program> LitProgram(std::string_view vertex, std::string_view fragment_main,
                             const char* what) {
    const std::string fragment = std::string(kLitShading) + std::string(fragment_main);
    auto id = Link(vertex, fragment, what);
    if (!id.ok()) return id.error();
    Program program;
    program.id = *id;
    program.view_projection = gl().GetUniformLocation(program.id, "u_view_projection");
    program.to_eye = gl().GetUniformLocation(program.id, "u_to_eye");
    program.emissive = gl().GetUniformLocation(program.id, "u_emissive");
    program.eye = gl().GetUniformLocation(program.id, "u_eye");
    program.soft_edge = gl().GetUniformLocation(program.id, "u_soft_edge");
    return program;
  }

  // A VAO with a static mesh (attribute 0, vec4) and an instance buffer of `instance_vec4s`
  // vec4 attributes from location 1.
  void MakeInstancedVao(const UnitMesh& mesh, int instance_vec4s, GLuint* vao, GLuint* vertices,
                        GLuint* indices, GLuint* instances) {
    const GlApi& g = gl();
    g.GenVertexArrays(1, vao);
    g.BindVertexArray(*vao);
    g.GenBuffers(1, vertices);
    g.BindBuffer(GL_ARRAY_BUFFER, *vertices);
    g.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(float)),
                 mesh.vertices.data(), GL_STATIC_DRAW);
    g.VertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
    g.EnableVertexAttribArray(0);
    g.GenBuffers(1, indices);
    g.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, *indices);
    g.BufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(uint16_t)),
                 mesh.indices.data(), GL_STATIC_DRAW);
    g.GenBuffers(1, instances);
    g.BindBuffer(GL_ARRAY_BUFFER, *instances);
    const auto stride = static_cast<GLsizei>(instance_vec4s * 4 * sizeof(float));
    for (int k = 0; k < instance_vec4s; ++k) {
      const auto location = static_cast<GLuint>(1 + k);
      g.VertexAttribPointer(location, 4, GL_FLOAT, GL_FALSE, stride,
                            reinterpret_cast<const void*>(k * 4 * sizeof(float)));
      g.EnableVertexAttribArray(location);
      g.VertexAttribDivisor(location, 1);
    }
    g.BindVertexArray(0);
  }

  Status MakeFramebuffers() {
    const GlApi& g = gl();
    GLint max_samples = 0;
    g.GetIntegerv(GL_MAX_SAMPLES, &max_samples);
    samples = samples <= 1 ? 0 : std::min(samples, static_cast<int>(max_samples));
    if (samples <= 1) samples = 0;

    g.GenFramebuffers(1, &resolve_fbo);
    g.BindFramebuffer(GL_FRAMEBUFFER, resolve_fbo);
    g.GenRenderbuffers(1, &resolve_colour);
    g.BindRenderbuffer(GL_RENDERBUFFER, resolve_colour);
    g.RenderbufferStorageMultisample(GL_RENDERBUFFER, 0, GL_RGBA8, width, height);
    g.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                              resolve_colour);
    if (samples > 0) {
      g.GenFramebuffers(1, &draw_fbo);
      g.BindFramebuffer(GL_FRAMEBUFFER, draw_fbo);
      g.GenRenderbuffers(1, &draw_colour);
      g.BindRenderbuffer(GL_RENDERBUFFER, draw_colour);
      g.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
      g.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, draw_colour);
    } else {
      draw_fbo = resolve_fbo;
    }
    g.GenRenderbuffers(1, &draw_depth);
    g.BindRenderbuffer(GL_RENDERBUFFER, draw_depth);
    g.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width, height);
    g.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, draw_depth);
    for (GLuint fbo : {resolve_fbo, draw_fbo}) {
      g.BindFramebuffer(GL_FRAMEBUFFER, fbo);
      const GLenum status = g.CheckFramebufferStatus(GL_FRAMEBUFFER);
      if (status != GL_FRAMEBUFFER_COMPLETE) {
        return Error{"", 0, "glCheckFramebufferStatus: framebuffer incomplete (status 0x" + [&] {
                       char hex[16];
                       std::snprintf(hex, sizeof(hex), "%x", status);
                       return std::string(hex);
                     }() + ")"};
      }
    }
    if (draw_fbo == resolve_fbo) draw_fbo = 0;  // marks "no MSAA" for the destructor and Draw
    return {};
  }

  Status Init() {
    const GlApi& g = gl();
    auto sphere_program =
        LitProgram(kSphereImpostorVertexShader, kSphereImpostorFragmentShader, "sphere impostor");
    if (!sphere_program.ok()) return sphere_program.error();
    sphere = *sphere_program;
    auto cylinder_program =
        LitProgram(kTaperedCylinderVertexShader, kMeshFragmentShader, "tapered cylinder");
    if (!cylinder_program.ok()) return cylinder_program.error();
    cylinder = *cylinder_program;
    if (auto body_pass = bodies.Init(&g, context.is_gles()); !body_pass.ok()) return body_pass;
    auto floor = Link(kFloorVertexShader, kFloorFragmentShader, "floor");
    if (!floor.ok()) return floor.error();
    floor_program = *floor;
    floor_view_projection = g.GetUniformLocation(floor_program, "u_view_projection");
    floor_centre = g.GetUniformLocation(floor_program, "u_centre");
    floor_half_size = g.GetUniformLocation(floor_program, "u_half_size");
    floor_colour = g.GetUniformLocation(floor_program, "u_floor_colour");
    floor_background = g.GetUniformLocation(floor_program, "u_background");
    floor_fade_start = g.GetUniformLocation(floor_program, "u_fade_start");
    floor_fade_end = g.GetUniformLocation(floor_program, "u_fade_end");
    auto shadow = Link(kShadowVertexShader, kShadowFragmentShader, "shadow");
    if (!shadow.ok()) return shadow.error();
    shadow_program = *shadow;
    shadow_view_projection = g.GetUniformLocation(shadow_program, "u_view_projection");
    shadow_rect = g.GetUniformLocation(shadow_program, "u_shadow");
    shadow_floor_y = g.GetUniformLocation(shadow_program, "u_floor_y");
    auto text = Link(kTextVertexShader, kTextFragmentShader, "text");
    if (!text.ok()) return text.error();
    text_program = *text;
    text_viewport = g.GetUniformLocation(text_program, "u_viewport");
    text_atlas = g.GetUniformLocation(text_program, "u_atlas");
    text_colour = g.GetUniformLocation(text_program, "u_colour");
    text_solid = g.GetUniformLocation(text_program, "u_solid");
    text_y_sign = g.GetUniformLocation(text_program, "u_y_sign");

    const UnitMesh sphere_mesh = UnitSquare();
    sphere_index_count = static_cast<GLsizei>(sphere_mesh.indices.size());
    MakeInstancedVao(sphere_mesh, 2, &sphere_vao, &sphere_vertices, &sphere_indices,
                     &sphere_instances);
    const UnitMesh cylinder_mesh = UnitTaperedCylinder(kCylinderSegments);
    cylinder_index_count = static_cast<GLsizei>(cylinder_mesh.indices.size());
    MakeInstancedVao(cylinder_mesh, 3, &cylinder_vao, &cylinder_vertices, &cylinder_indices,
                     &cylinder_instances);

    g.GenVertexArrays(1, &quad_vao);
    g.BindVertexArray(quad_vao);
    g.GenBuffers(1, &quad_vertices);
    g.BindBuffer(GL_ARRAY_BUFFER, quad_vertices);
    const std::array<float, 12> corners = {-1, -1, -1, 1, 1, 1, -1, -1, 1, 1, 1, -1};
    g.BufferData(GL_ARRAY_BUFFER, sizeof(corners), corners.data(), GL_STATIC_DRAW);
    g.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
    g.EnableVertexAttribArray(0);

    g.GenVertexArrays(1, &text_vao);
    g.BindVertexArray(text_vao);
    g.GenBuffers(1, &text_vertices);
    g.BindBuffer(GL_ARRAY_BUFFER, text_vertices);
    g.VertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
    g.EnableVertexAttribArray(0);
    g.BindVertexArray(0);

    auto framebuffers = MakeFramebuffers();
    if (!framebuffers.ok()) return framebuffers;
    sphere_data.reserve(1024);
    highlight_data.reserve(256);
    clear_sphere_data.reserve(512);
    clear_cylinder_data.reserve(768);
    cylinder_data.reserve(1536);
    text_data.reserve(4096);
    quads.reserve(512);
    return CheckGl("renderer set-up");
  }

  Status CheckGl(const char* where) const {
    const GLenum error = gl().GetError();
    if (error == GL_NO_ERROR) return {};
    while (gl().GetError() != GL_NO_ERROR) {
    }
    return Error{"", 0, std::string(where) + ": " + GlErrorName(error)};
  }

  // Uploads `data` into `buffer`, growing it when it is too small (the only allocation, in GL).
  void Upload(GLuint buffer, const std::vector<float>& data, size_t* capacity) {
    const GlApi& g = gl();
    const size_t bytes = data.size() * sizeof(float);
    g.BindBuffer(GL_ARRAY_BUFFER, buffer);
    if (bytes > *capacity) {
      *capacity = std::max(bytes, *capacity * 2);
      g.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(*capacity), nullptr, GL_DYNAMIC_DRAW);
    }
    if (bytes > 0) g.BufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bytes), data.data());
  }

  // The atlas of one font and size (null when its font cannot be opened: said once on stderr,
  // and its texts are left out so the frame still shows).
  AtlasTexture* Atlas(bool bold, int line_px) {
    for (AtlasTexture& atlas : atlases) {
      if (atlas.bold == bold && atlas.line_px == line_px) return &atlas;
    }
    const std::string& path = bold ? bold_font_path : font_path;
    if (font_failure && font_failure->file == path) return nullptr;
    auto built = BuildGlyphAtlas(path, line_px);
    if (!built.ok()) {
      if (!font_failure) {
        std::fprintf(stderr, "vtherapist: render: text left out of the frames: %s\n",
                     built.error().Message().c_str());
      }
      font_failure = built.error();
      return nullptr;
    }
    AtlasTexture entry{bold, line_px, std::move(built.value())};
    const GlApi& g = gl();
    g.GenTextures(1, &entry.texture);
    g.BindTexture(GL_TEXTURE_2D, entry.texture);
    // The glyphs sit on whole pixels at their atlas size (LayoutText), so each fragment lands on
    // a texel's centre: nearest gives what linear would, for less work in a software sampler.
    g.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    g.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    g.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    g.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    atlases.push_back(std::move(entry));
    return &atlases.back();
  }

  // Uploads `atlas` again when glyphs were added since (the atlas grows as texts need them).
  void UploadAtlas(AtlasTexture* atlas) {
    if (atlas->uploaded == atlas->atlas.generation()) return;
    const GlApi& g = gl();
    g.BindTexture(GL_TEXTURE_2D, atlas->texture);
    g.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    g.TexImage2D(GL_TEXTURE_2D, 0, GL_R8, atlas->atlas.width(), atlas->atlas.height(), 0, GL_RED,
                 GL_UNSIGNED_BYTE, atlas->atlas.coverage().data());
    atlas->uploaded = atlas->atlas.generation();
  }

  // The floor and the shadows on it, drawn first. The floor lies under everything (at the
  // figures' lowest point), so it needs no depth: without the test and the write the software
  // rasteriser skips a depth read and write for half the screen. Leaves the depth test off.
  void DrawFloor(const Scene& scene, const float* view_projection) {
    const GlApi& g = gl();
    g.Disable(GL_DEPTH_TEST);
    const Eigen::AlignedBox3d bounds = FiguresBounds(scene.figures);
    const Eigen::Vector3d centre = bounds.isEmpty() ? scene.camera.target : bounds.center();
    g.UseProgram(floor_program);
    g.UniformMatrix4fv(floor_view_projection, 1, GL_FALSE, view_projection);
    g.Uniform3f(floor_centre, static_cast<float>(centre.x()),
                static_cast<float>(scene.floor_height_m), static_cast<float>(centre.z()));
    g.Uniform1f(floor_half_size, kFloorFadeEndM);
    g.Uniform4f(floor_colour, kFloorGrey.r, kFloorGrey.g, kFloorGrey.b, 1.0f);
    g.Uniform4f(floor_background, scene.background.r, scene.background.g, scene.background.b, 1.0f);
    g.Uniform1f(floor_fade_start, kFloorFadeStartM);
    g.Uniform1f(floor_fade_end, kFloorFadeEndM);
    // One square, the fade per fragment: llvmpipe's cost per triangle (clipping, set-up,
    // binning to tiles) made a finer grid carrying the fade in its vertices cost more.
    g.BindVertexArray(quad_vao);
    g.DrawArrays(GL_TRIANGLES, 0, 6);

    // Soft shadows under the figures ground them on the floor.
    g.Enable(GL_BLEND);
    g.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
    g.UseProgram(shadow_program);
    g.UniformMatrix4fv(shadow_view_projection, 1, GL_FALSE, view_projection);
    g.Uniform1f(shadow_floor_y, static_cast<float>(scene.floor_height_m));
    int shadows = 0;
    for (const FigureDrawable& figure : scene.figures) {
      const Eigen::AlignedBox3d box = FigureBounds(figure);
      if (box.isEmpty() || shadows++ == kMaxShadows) continue;
      const Eigen::Vector3d c = box.center();
      const Eigen::Vector3d half = box.sizes() / 2.0;
      g.Uniform4f(shadow_rect, static_cast<float>(c.x()), static_cast<float>(c.z()),
                  static_cast<float>(std::max(0.25, half.x() + 0.1)),
                  static_cast<float>(std::max(0.2, half.z() + 0.1)));
      g.DrawArrays(GL_TRIANGLES, 0, 6);
    }
    g.Disable(GL_BLEND);
  }

  void CollectInstances(const Scene& scene) {
    sphere_data.clear();
    cylinder_data.clear();
    highlight_data.clear();
    clear_sphere_data.clear();
    clear_cylinder_data.clear();
    for (const FigureDrawable& figure : scene.figures) {
      if (figure.body) continue;  // drawn by DrawBodies
      const bool translucent = figure.colour.a < 1.0f;
      std::vector<float>* spheres = translucent ? &clear_sphere_data : &sphere_data;
      std::vector<float>* bones = translucent ? &clear_cylinder_data : &cylinder_data;
      for (size_t i = 0; i < figure.joints.size(); ++i) {
        Push(spheres, figure.joints[i], figure.joint_radius_m[i] * kJointSphereScale);
        Push(spheres, figure.colour);
      }
      for (const auto& [parent, child] : figure.bones) {
        Push(bones, figure.joints[parent], figure.joint_radius_m[parent]);
        Push(bones, figure.joints[child], figure.joint_radius_m[child]);
        Push(bones, figure.colour);
      }
    }
    for (const ArrowDrawable& arrow : scene.arrows) {
      const Eigen::Vector3d direction = arrow.direction.normalized();
      const double length = std::max(arrow.length_m, 0.05);
      const double head = kArrowHeadFraction * length;
      const Eigen::Vector3d neck = arrow.from + direction * (length - head);
      Push(&cylinder_data, arrow.from, kArrowShaftRadiusM);
      Push(&cylinder_data, neck, kArrowShaftRadiusM);
      Push(&cylinder_data, arrow.colour);
      Push(&cylinder_data, neck, kArrowHeadRadiusM);
      Push(&cylinder_data, arrow.from + direction * length, 0.0);
      Push(&cylinder_data, arrow.colour);
    }
    for (const HighlightDrawable& highlight : scene.highlights) {
      Push(&highlight_data, highlight.centre, highlight.radius_m);
      Push(&highlight_data, highlight.colour);
    }
  }

  // What every lit draw of a frame shares.
  struct LitView {
    const float* view_projection;
    Eigen::Vector3d eye;
    Eigen::Vector3d to_eye;
  };

  // The figures drawn as human bodies, the opaque or the translucent ones.
  void DrawBodies(const Scene& scene, const LitView& view, bool translucent) {
    for (const FigureDrawable& figure : scene.figures) {
      if (figure.body && (figure.colour.a < 1.0f) == translucent) {
        bodies.Draw(*figure.body, figure.colour.a, view.view_projection, view.to_eye);
      }
    }
  }

  static bool HasTranslucentBody(const Scene& scene) {
    return std::any_of(scene.figures.begin(), scene.figures.end(),
                       [](const FigureDrawable& f) { return f.body && f.colour.a < 1.0f; });
  }

  void DrawLit(const Program& program, GLuint vao, GLsizei index_count, GLsizei instances,
               const LitView& view, float emissive) {
    if (instances == 0) return;
    const GlApi& g = gl();
    g.UseProgram(program.id);
    g.UniformMatrix4fv(program.view_projection, 1, GL_FALSE, view.view_projection);
    g.Uniform3f(program.to_eye, static_cast<float>(view.to_eye.x()),
                static_cast<float>(view.to_eye.y()), static_cast<float>(view.to_eye.z()));
    g.Uniform1f(program.emissive, emissive);
    g.BindVertexArray(vao);
    g.DrawElementsInstanced(GL_TRIANGLES, index_count, GL_UNSIGNED_SHORT, nullptr, instances);
  }

  // Sphere impostors. `soft_edge`: the outline fades into alpha over a pixel, for blended draws
  // and for alpha to coverage; otherwise it is cut. The squares face the eye, so they are never
  // culled.
  void DrawSpheres(GLsizei instances, const LitView& view, float emissive, bool soft_edge) {
    if (instances == 0) return;
    const GlApi& g = gl();
    g.UseProgram(sphere.id);
    g.Uniform3f(sphere.eye, static_cast<float>(view.eye.x()), static_cast<float>(view.eye.y()),
                static_cast<float>(view.eye.z()));
    g.Uniform1i(sphere.soft_edge, soft_edge ? 1 : 0);
    g.Disable(GL_CULL_FACE);
    DrawLit(sphere, sphere_vao, sphere_index_count, instances, view, emissive);
    g.Enable(GL_CULL_FACE);
  }

  // The opaque spheres: with multisampling their outline becomes coverage (alpha to coverage),
  // with the alpha channel itself left opaque.
  void DrawOpaqueSpheres(GLsizei instances, const LitView& view) {
    const GlApi& g = gl();
    const bool multisampled = samples > 0;
    if (multisampled) {
      g.Enable(GL_SAMPLE_ALPHA_TO_COVERAGE);
      g.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_FALSE);
    }
    DrawSpheres(instances, view, 0.0f, multisampled);
    if (multisampled) {
      g.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
      g.Disable(GL_SAMPLE_ALPHA_TO_COVERAGE);
    }
  }

  // Appends a screen rectangle (pixels) as two triangles of text vertices.
  void PushRect(float x0, float y0, float x1, float y1, float u0, float v0, float u1, float v1) {
    text_data.insert(text_data.end(), {x0, y0, u0, v0, x0, y1, u0, v1, x1, y1, u1, v1,
                                       x0, y0, u0, v0, x1, y1, u1, v1, x1, y0, u1, v0});
  }

  Status DrawTexts(const Scene& scene, bool upside_down) {
    if (scene.texts.empty()) return {};
    const GlApi& g = gl();
    g.UseProgram(text_program);
    g.Uniform2f(text_viewport, static_cast<float>(width), static_cast<float>(height));
    g.Uniform1f(text_y_sign, upside_down ? 1.0f : -1.0f);
    g.Uniform1i(text_atlas, 0);
    g.ActiveTexture(GL_TEXTURE0);
    g.BindVertexArray(text_vao);
    for (const TextDrawable& text : scene.texts) {
      if (text.text.empty()) continue;
      const int line_px =
          std::clamp(static_cast<int>(std::lround(text.height * height)), 4, height);
      AtlasTexture* atlas = Atlas(text.bold, line_px);
      if (atlas == nullptr) continue;
      GlyphAtlas& glyphs = atlas->atlas;
      quads.clear();
      const double x = text.x * width;
      const double y = text.y * height;
      const TextExtent extent =
          LayoutText(glyphs, text.text, x, y, text.align, &quads, text.max_width * width);
      UploadAtlas(atlas);
      text_data.clear();
      const bool panel = text.panel.a > 0.0f;
      if (panel) {
        const float pad = 0.25f * static_cast<float>(line_px);
        const auto top = static_cast<float>(extent.top);
        PushRect(static_cast<float>(extent.left) - pad, top - 0.1f * pad,
                 static_cast<float>(extent.right) + pad,
                 top + static_cast<float>(extent.lines * line_px) + 0.1f * pad, 0, 0, 0, 0);
      }
      for (const GlyphQuad& q : quads) PushRect(q.x0, q.y0, q.x1, q.y1, q.u0, q.v0, q.u1, q.v1);
      Upload(text_vertices, text_data, &text_capacity);
      g.BindTexture(GL_TEXTURE_2D, atlas->texture);
      GLint first = 0;
      if (panel) {
        g.Uniform1i(text_solid, 1);
        g.Uniform4f(text_colour, text.panel.r, text.panel.g, text.panel.b, text.panel.a);
        g.DrawArrays(GL_TRIANGLES, 0, 6);
        first = 6;
      }
      g.Uniform1i(text_solid, 0);
      g.Uniform4f(text_colour, text.colour.r, text.colour.g, text.colour.b, text.colour.a);
      g.DrawArrays(GL_TRIANGLES, first, static_cast<GLsizei>(text_data.size() / 4) - first);
    }
    return {};
  }

  // Where a frame is drawn: into resolve_fbo (through draw_fbo with MSAA), upside down, for a
  // read-back or a blit; or straight into the window's own framebuffer, the right way up.
  enum class Target { kOffscreen, kWindow };

  // Draws `scene` into `target`.
  Status DrawFrame(const Scene& scene, Target target = Target::kOffscreen) {
    const GlApi& g = gl();
    const bool upside_down = target == Target::kOffscreen;
    g.BindFramebuffer(GL_FRAMEBUFFER, !upside_down ? 0 : draw_fbo != 0 ? draw_fbo : resolve_fbo);
    g.Viewport(0, 0, width, height);
    g.ClearColor(scene.background.r, scene.background.g, scene.background.b, 1.0f);
    g.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

    // Offscreen, drawn upside down (clip-space y negated) so that GL's bottom row is the image's
    // top row and the read-back needs no flip; the winding of front faces flips with it.
    Eigen::Matrix4d flip = Eigen::Matrix4d::Identity();
    if (upside_down) flip(1, 1) = -1.0;
    const Eigen::Matrix4f view_projection =
        (flip * scene.camera.Projection() * scene.camera.View()).cast<float>();
    // One direction to the viewer for every fragment: the camera stands metres away from
    // figures half a metre wide, and the per-fragment vector cost llvmpipe a normalize and an
    // interpolated position.
    const LitView view{view_projection.data(), scene.camera.eye,
                       (scene.camera.eye - scene.camera.target).normalized()};
    g.Disable(GL_BLEND);
    g.Disable(GL_CULL_FACE);
    DrawFloor(scene, view_projection.data());
    g.Enable(GL_DEPTH_TEST);
    g.DepthFunc(GL_LESS);
    g.DepthMask(GL_TRUE);

    // Closed meshes: the back faces are hidden, so skip rasterising them.
    g.Enable(GL_CULL_FACE);
    g.CullFace(GL_BACK);
    g.FrontFace(upside_down ? GL_CW : GL_CCW);
    CollectInstances(scene);
    Upload(sphere_instances, sphere_data, &sphere_capacity);
    Upload(cylinder_instances, cylinder_data, &cylinder_capacity);
    DrawOpaqueSpheres(static_cast<GLsizei>(sphere_data.size() / 8), view);
    DrawLit(cylinder, cylinder_vao, cylinder_index_count,
            static_cast<GLsizei>(cylinder_data.size() / 12), view, 0.0f);
    DrawBodies(scene, view, false);

    // Translucent figures: depth first with colour writes off, then colour only where the
    // nearest surface is, so the figure reads as one see-through body, not overlapping layers.
    g.Enable(GL_BLEND);
    g.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    if (!clear_sphere_data.empty() || !clear_cylinder_data.empty() || HasTranslucentBody(scene)) {
      Upload(sphere_instances, clear_sphere_data, &sphere_capacity);
      Upload(cylinder_instances, clear_cylinder_data, &cylinder_capacity);
      const auto spheres = static_cast<GLsizei>(clear_sphere_data.size() / 8);
      const auto bones = static_cast<GLsizei>(clear_cylinder_data.size() / 12);
      for (const bool colour_pass : {false, true}) {
        g.ColorMask(colour_pass, colour_pass, colour_pass, colour_pass);
        g.DepthMask(colour_pass ? GL_FALSE : GL_TRUE);
        g.DepthFunc(colour_pass ? GL_LEQUAL : GL_LESS);
        DrawSpheres(spheres, view, 0.0f, true);
        DrawLit(cylinder, cylinder_vao, cylinder_index_count, bones, view, 0.0f);
        DrawBodies(scene, view, true);
      }
      g.DepthMask(GL_TRUE);
      g.DepthFunc(GL_LESS);
    }

    // Translucent highlights over the joints they mark: blended, tested but not written to
    // depth, so the joint inside still shows.
    if (!highlight_data.empty()) {
      g.DepthMask(GL_FALSE);
      // The sphere instance buffer is reused: the opaque spheres are drawn already.
      Upload(sphere_instances, highlight_data, &sphere_capacity);
      DrawSpheres(static_cast<GLsizei>(highlight_data.size() / 8), view, kHighlightEmissive, true);
      g.DepthMask(GL_TRUE);
    }

    g.Disable(GL_DEPTH_TEST);
    g.Disable(GL_CULL_FACE);
    auto texts = DrawTexts(scene, upside_down);
    if (!texts.ok()) return texts;

    if (draw_fbo != 0 && upside_down) {
      g.BindFramebuffer(GL_READ_FRAMEBUFFER, draw_fbo);
      g.BindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo);
      g.BlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    }
    g.BindVertexArray(0);
    return {};
  }

  Status Draw(const Scene& scene, Image* image) {
    auto drawn = DrawFrame(scene);
    if (!drawn.ok()) return drawn;
    const GlApi& g = gl();
    g.BindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo);
    image->Resize(width, height);
    g.PixelStorei(GL_PACK_ALIGNMENT, 4);
    g.ReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, image->rgba.data());
    return CheckGl("Renderer::Draw");
  }

  Status DrawToWindow(const Scene& scene, int window_width, int window_height) {
    const GlApi& g = gl();
    const PixelRect fit = FitCentred(width, height, window_width, window_height);
    // A window of the frame's size, without multisampling: drawn into directly. The copy from
    // the framebuffer is a full-screen textured pass: on llvmpipe 2.7 ms of a 12.6 ms frame
    // (scripts/appliance-real-clock). Some interpolated colours round a level differently.
    if (fit.width == window_width && fit.height == window_height && fit.width == width &&
        fit.height == height && samples == 0) {
      auto drawn = DrawFrame(scene, Target::kWindow);
      if (!drawn.ok()) return drawn;
      auto checked = CheckGl("Renderer::DrawToWindow");
      if (!checked.ok()) return checked;
      return context.SwapBuffers();
    }
    auto drawn = DrawFrame(scene);
    if (!drawn.ok()) return drawn;
    g.BindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo);
    g.BindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    if (fit.width != window_width || fit.height != window_height) {
      g.Viewport(0, 0, window_width, window_height);
      g.ClearColor(0.0f, 0.0f, 0.0f, 1.0f);
      g.Clear(GL_COLOR_BUFFER_BIT);
    }
    // The frame lies upside down in its framebuffer (row 0 its top, DrawFrame) and the window's
    // row 0 is its bottom: the blit flips it back. Same size: a plain copy, pixel for pixel.
    const bool scaled = fit.width != width || fit.height != height;
    g.BlitFramebuffer(0, 0, width, height, fit.x, window_height - fit.y, fit.x + fit.width,
                      window_height - fit.y - fit.height, GL_COLOR_BUFFER_BIT,
                      scaled ? GL_LINEAR : GL_NEAREST);
    auto checked = CheckGl("Renderer::DrawToWindow");
    if (!checked.ok()) return checked;
    return context.SwapBuffers();
  }
};

Renderer::Renderer(std::unique_ptr<State> state) : state_(std::move(state)) {}
Renderer::Renderer(Renderer&& other) noexcept = default;
Renderer& Renderer::operator=(Renderer&& other) noexcept = default;
Renderer::~Renderer() = default;

Result<Renderer> Renderer::TryCreate(const RendererOptions& options) {
  constexpr int kMinSide = 16;
  constexpr int kMaxSide = 8192;
  if (options.width < kMinSide || options.width > kMaxSide || options.height < kMinSide ||
      options.height > kMaxSide) {
    return Error{"", 0,
                 "renderer size " + std::to_string(options.width) + "x" +
                     std::to_string(options.height) + " is outside [16, 8192]"};
  }
  auto context = GlContext::TryCreate(options.context);
  if (!context.ok()) return context.error();
  auto state = std::make_unique<State>(std::move(context.value()));
  state->width = options.width;
  state->height = options.height;
  state->samples = options.samples;
  state->font_path = options.font_path;
  state->bold_font_path = options.bold_font_path;
  auto ready = state->Init();
  if (!ready.ok()) {
    return Error{
        "", 0, std::string(GlBackendName(state->context.backend())) + ": " + ready.error().reason};
  }
  return Renderer(std::move(state));
}

Renderer Renderer::Create(const RendererOptions& options) {
  auto renderer = TryCreate(options);
  if (!renderer.ok()) throw std::runtime_error("renderer: " + renderer.error().reason);
  return std::move(renderer.value());
}

Status Renderer::Draw(const Scene& scene, Image* image) { return state_->Draw(scene, image); }

Status Renderer::DrawToWindow(const Scene& scene, int window_width, int window_height) {
  if (window_width < 1 || window_height < 1) {
    return Error{"", 0,
                 "Renderer::DrawToWindow: window size " + std::to_string(window_width) + "x" +
                     std::to_string(window_height)};
  }
  return state_->DrawToWindow(scene, window_width, window_height);
}

int Renderer::width() const { return state_->width; }
int Renderer::height() const { return state_->height; }
int Renderer::samples() const { return state_->samples; }
const GlContext& Renderer::context() const { return state_->context; }
const std::optional<Error>& Renderer::font_failure() const { return state_->font_failure; }

}  // namespace vt::render
