#include "render/frame_sink.h"

namespace vt::render {

Status NullSink::Show(const Image&, int64_t) {
  ++frames_;
  return {};
}

}  // namespace vt::render
