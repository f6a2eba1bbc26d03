#include "render/frame_sink.h"

namespace vt::render {

Status FrameSink::Present(Renderer& renderer, const Scene& scene, Image* image, int64_t index) {
  auto drawn = renderer.Draw(scene, image);
  if (!drawn.ok()) return drawn;
  return Show(*image, index);
}

Status NullSink::Show(const Image&, int64_t) {
  ++frames_;
  return {};
}

}  // namespace vt::render
