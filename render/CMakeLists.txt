# render: scene description (what to draw, testable without a GL context) and, with the render
# issue, the offscreen GL back ends. Every .cc in this folder belongs to it.
file(GLOB render_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(render ${render_sources})
target_link_libraries(render PUBLIC motion)
vt_warnings(render)
