#include "render/gl_program.h"

#include <array>
#include <string>

#include "render/shaders.h"

namespace vt::render {
namespace {

Result<GLuint> Compile(const GlApi& gl, bool gles, GLenum type, std::string_view body,
                       const char* what) {
  const std::string source = ShaderSource(body, gles);
  const char* text = source.c_str();
  GLuint shader = gl.CreateShader(type);
  gl.ShaderSource(shader, 1, &text, nullptr);
  gl.CompileShader(shader);
  GLint ok = 0;
  gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok == 0) {
    std::array<char, 2048> log{};
    gl.GetShaderInfoLog(shader, static_cast<GLsizei>(log.size()), nullptr, log.data());
    gl.DeleteShader(shader);
    return Error{"", 0, std::string("glCompileShader(") + what + ") failed: " + log.data()};
  }
  return shader;
}

}  // namespace

Result<GLuint> LinkProgram(const GlApi& gl, bool gles, std::string_view vertex,
                           std::string_view fragment, const char* what) {
  auto vs = Compile(gl, gles, GL_VERTEX_SHADER, vertex, what);
  if (!vs.ok()) return vs.error();
  auto fs = Compile(gl, gles, GL_FRAGMENT_SHADER, fragment, what);
  if (!fs.ok()) {
    gl.DeleteShader(*vs);
    return fs.error();
  }
  GLuint program = gl.CreateProgram();
  gl.AttachShader(program, *vs);
  gl.AttachShader(program, *fs);
  gl.LinkProgram(program);
  gl.DeleteShader(*vs);
  gl.DeleteShader(*fs);
  GLint ok = 0;
  gl.GetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok == 0) {
    std::array<char, 2048> log{};
    gl.GetProgramInfoLog(program, static_cast<GLsizei>(log.size()), nullptr, log.data());
    gl.DeleteProgram(program);
    return Error{"", 0, std::string("glLinkProgram(") + what + ") failed: " + log.data()};
  }
  return program;
}

}  // namespace vt::render
