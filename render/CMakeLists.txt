# render: the scene description (what to draw, testable without a GL context), the offscreen GL
# renderer (EGL device/surfaceless, OSMesa loaded at run time), text and the frame sinks.
# Every .cc in this folder belongs to it.
#
# GL itself is not linked: libOSMesa exports its own gl* symbols and clashes with libglvnd's
# libGL/libGLESv2 in one process, so every GL call goes through a table loaded from
# eglGetProcAddress or OSMesaGetProcAddress (render/gl_api.h).
file(GLOB render_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(render ${render_sources})
pkg_check_modules(VT_RENDER_DEPS REQUIRED IMPORTED_TARGET egl libpng freetype2 libdrm)
target_link_libraries(render PUBLIC motion vision PRIVATE PkgConfig::VT_RENDER_DEPS ${CMAKE_DL_LIBS})
vt_warnings(render)
