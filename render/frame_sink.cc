#include "render/frame_sink.h"

namespace vt::render {

motion::Result<bool> NullSink::Show(const Image&, int64_t) {
  ++frames_;
  return true;
}

}  // namespace vt::render
