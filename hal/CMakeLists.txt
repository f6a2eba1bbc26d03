# hal: hardware behind small interfaces that speak motion/ types (DESIGN.md). Every .cc in this
# folder belongs to it; no vendor header leaks out of a backend.
file(GLOB hal_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(hal ${hal_sources})
target_link_libraries(hal PUBLIC motion)
vt_warnings(hal)
