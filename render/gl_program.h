// Compiling and linking the renderer's GLSL programs through the loaded GL table, with the
// compile or link log in the error.
#pragma once

#include <string_view>

#include "base/result.h"
#include "render/gl_api.h"

namespace vt::render {

// The program of `vertex` and `fragment` (bodies without a version line: ShaderSource adds the
// one for `gles`). `what` names it in errors ("glCompileShader(text) failed: ...").
Result<GLuint> LinkProgram(const GlApi& gl, bool gles, std::string_view vertex,
                           std::string_view fragment, const char* what);

}  // namespace vt::render
