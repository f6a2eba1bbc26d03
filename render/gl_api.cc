#include "render/gl_api.h"

namespace vt::render {

Status LoadGlApi(GlProcLoader loader, GlApi* api) {
#define VT_GL_LOAD(type, name)                                            \
  api->name = reinterpret_cast<type>(loader("gl" #name));                 \
  if (api->name == nullptr) {                                             \
    return Error{"", 0, "GL function gl" #name " could not be resolved"}; \
  }
  VT_GL_FUNCTIONS(VT_GL_LOAD)
#undef VT_GL_LOAD
  return {};
}

}  // namespace vt::render
