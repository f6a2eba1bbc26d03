#include "render/body_pass.h"

#include <algorithm>
#include <string>

#include "render/gl_program.h"
#include "render/shaders.h"

namespace vt::render {
namespace {

// Meshes kept uploaded at once: the therapist's, the patient's, and a few more for a program
// that changes the patient; the least recently drawn beyond this is deleted.
constexpr size_t kMaxUploadedMeshes = 6;
// Back faces (the inside of the head, seen through the eyes and the mouth): nearly black brown.
constexpr Rgba kInside{0.10f, 0.07f, 0.06f, 1.0f};

}  // namespace

Status BodyPass::Init(const GlApi* gl, bool gles) {
  gl_ = gl;
  const std::string fragment = std::string(kLitShading) + std::string(kSkinnedFragmentShader);
  auto program = LinkProgram(*gl_, gles, kSkinnedVertexShader, fragment, "skinned body");
  if (!program.ok()) return program.error();
  program_ = *program;
  view_projection_ = gl_->GetUniformLocation(program_, "u_view_projection");
  to_eye_ = gl_->GetUniformLocation(program_, "u_to_eye");
  emissive_ = gl_->GetUniformLocation(program_, "u_emissive");
  bones_ = gl_->GetUniformLocation(program_, "u_bones");
  palette_ = gl_->GetUniformLocation(program_, "u_palette");
  alpha_ = gl_->GetUniformLocation(program_, "u_alpha");
  inside_ = gl_->GetUniformLocation(program_, "u_inside");
  bone_rows_.reserve(static_cast<size_t>(kMaxAvatarJoints) * 12);
  return {};
}

void BodyPass::Delete(Uploaded* uploaded) {
  gl_->DeleteVertexArrays(1, &uploaded->vao);
  gl_->DeleteBuffers(4, uploaded->buffers);
  *uploaded = Uploaded{};
}

void BodyPass::Release() {
  if (gl_ == nullptr) return;
  for (Uploaded& uploaded : meshes_) Delete(&uploaded);
  meshes_.clear();
  if (program_ != 0) gl_->DeleteProgram(program_);
  program_ = 0;
}

const BodyPass::Uploaded& BodyPass::Upload(const AvatarMesh& mesh) {
  for (Uploaded& uploaded : meshes_) {
    if (uploaded.id == mesh.id) {
      uploaded.last_used = draws_;
      return uploaded;
    }
  }
  if (meshes_.size() >= kMaxUploadedMeshes) {
    auto oldest =
        std::min_element(meshes_.begin(), meshes_.end(),
                         [](const auto& a, const auto& b) { return a.last_used < b.last_used; });
    Delete(&*oldest);
    meshes_.erase(oldest);
  }
  const GlApi& g = *gl_;
  Uploaded uploaded;
  uploaded.id = mesh.id;
  uploaded.last_used = draws_;
  uploaded.index_count = static_cast<GLsizei>(mesh.triangles.size());
  uploaded.head_index_count = static_cast<GLsizei>(3 * mesh.head_triangle_count);
  g.GenVertexArrays(1, &uploaded.vao);
  g.BindVertexArray(uploaded.vao);
  g.GenBuffers(4, uploaded.buffers);
  const auto stride = static_cast<GLsizei>(AvatarMesh::kFloatsPerVertex * sizeof(float));
  g.BindBuffer(GL_ARRAY_BUFFER, uploaded.buffers[0]);
  g.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(float)),
               mesh.vertices.data(), GL_STATIC_DRAW);
  g.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
  g.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<const void*>(3 * sizeof(float)));
  g.VertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<const void*>(6 * sizeof(float)));
  g.BindBuffer(GL_ARRAY_BUFFER, uploaded.buffers[1]);
  g.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.joints.size()), mesh.joints.data(),
               GL_STATIC_DRAW);
  // Unnormalised bytes arrive in the shader as the floats 0..255: the joint indices.
  g.VertexAttribPointer(3, 4, GL_UNSIGNED_BYTE, GL_FALSE, 0, nullptr);
  g.BindBuffer(GL_ARRAY_BUFFER, uploaded.buffers[2]);
  g.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.weights.size() * sizeof(float)),
               mesh.weights.data(), GL_STATIC_DRAW);
  g.VertexAttribPointer(4, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
  for (GLuint location = 0; location < 5; ++location) g.EnableVertexAttribArray(location);
  g.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, uploaded.buffers[3]);
  g.BufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(mesh.triangles.size() * sizeof(uint32_t)),
               mesh.triangles.data(), GL_STATIC_DRAW);
  g.BindVertexArray(0);
  meshes_.push_back(uploaded);
  return meshes_.back();
}

void BodyPass::Draw(const BodyDrawable& body, float alpha, const float* view_projection,
                    const Eigen::Vector3d& to_eye) {
  if (!body.mesh || body.mesh->triangles.empty()) return;
  ++draws_;
  const GlApi& g = *gl_;
  const Uploaded& mesh = Upload(*body.mesh);
  const size_t joints = std::min(body.bones.size(), static_cast<size_t>(kMaxAvatarJoints));
  bone_rows_.clear();
  for (size_t j = 0; j < joints; ++j) {
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 4; ++col) bone_rows_.push_back(body.bones[j](row, col));
    }
  }
  // Joints the drawable lacks (a mesh whose rig outgrew its bones) stay in the bind pose.
  for (size_t j = joints; j < static_cast<size_t>(body.mesh->joint_count); ++j) {
    bone_rows_.insert(bone_rows_.end(), {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0});
  }
  float palette[kAvatarRegionCount * 4];
  for (int r = 0; r < kAvatarRegionCount; ++r) {
    const Rgba& c = body.palette[static_cast<size_t>(r)];
    palette[4 * r] = c.r;
    palette[4 * r + 1] = c.g;
    palette[4 * r + 2] = c.b;
    palette[4 * r + 3] = c.a;
  }
  g.UseProgram(program_);
  g.UniformMatrix4fv(view_projection_, 1, GL_FALSE, view_projection);
  g.Uniform3f(to_eye_, static_cast<float>(to_eye.x()), static_cast<float>(to_eye.y()),
              static_cast<float>(to_eye.z()));
  g.Uniform1f(emissive_, 0.0f);
  g.Uniform4fv(bones_, static_cast<GLsizei>(bone_rows_.size() / 4), bone_rows_.data());
  g.Uniform4fv(palette_, kAvatarRegionCount, palette);
  g.Uniform1f(alpha_, alpha);
  g.Uniform4f(inside_, kInside.r, kInside.g, kInside.b, 1.0f);
  g.BindVertexArray(mesh.vao);
  // The skin is closed but for the eye sockets and the mouth: its outside, then the inside of the
  // head alone (the triangles that come first), which shows only through those openings.
  g.Enable(GL_CULL_FACE);
  g.CullFace(GL_BACK);
  g.DrawElementsInstanced(GL_TRIANGLES, mesh.index_count, GL_UNSIGNED_INT, nullptr, 1);
  g.CullFace(GL_FRONT);
  g.DrawElementsInstanced(GL_TRIANGLES, mesh.head_index_count, GL_UNSIGNED_INT, nullptr, 1);
  g.CullFace(GL_BACK);
}

}  // namespace vt::render
