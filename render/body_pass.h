// The renderer's pass for skinned human bodies (scene.h's BodyDrawable, issue #20): each mesh is
// uploaded once (by its id) and skinned in the vertex shader from the drawable's bone rows, so a
// frame sends the GPU only 53 matrices a body. Lit by the same light as the capsule figures.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "base/result.h"
#include "render/gl_api.h"
#include "render/scene.h"

namespace vt::render {

class BodyPass {
 public:
  BodyPass() = default;
  BodyPass(const BodyPass&) = delete;
  BodyPass& operator=(const BodyPass&) = delete;

  // Compiles the program. `gl` must stay valid while the pass is used.
  Status Init(const GlApi* gl, bool gles);
  // Deletes every GL object; the context must be current. The destructor does not (the renderer
  // calls this while its context is current).
  void Release();

  // Draws `body` at `alpha` (the figure's) into the bound framebuffer, depth state as set by the
  // caller. The inside of the head is drawn dark behind the skin: seen through the eye sockets
  // and the mouth it fills them, where culling alone would show the background through the head.
  void Draw(const BodyDrawable& body, float alpha, const float* view_projection,
            const Eigen::Vector3d& to_eye);

 private:
  struct Uploaded {
    uint64_t id = 0;
    GLuint vao = 0;
    GLuint buffers[4] = {0, 0, 0, 0};  // vertices, joints, weights, triangles
    GLsizei index_count = 0;
    GLsizei head_index_count = 0;
    uint64_t last_used = 0;
  };
  const Uploaded& Upload(const AvatarMesh& mesh);
  void Delete(Uploaded* uploaded);

  const GlApi* gl_ = nullptr;
  GLuint program_ = 0;
  GLint view_projection_ = -1, to_eye_ = -1, emissive_ = -1, bones_ = -1, palette_ = -1,
        alpha_ = -1, inside_ = -1;
  std::vector<Uploaded> meshes_;
  uint64_t draws_ = 0;
  std::vector<float> bone_rows_;
};

}  // namespace vt::render
