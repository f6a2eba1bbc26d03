# hal: hardware behind small interfaces that speak motion/ types (DESIGN.md). Every .cc in this
# folder belongs to it; no vendor header leaks out of a backend.
pkg_check_modules(LIBGPIOD REQUIRED IMPORTED_TARGET libgpiod)
file(GLOB hal_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(hal ${hal_sources})
# libgpiod is private: only gpiod_buttons.cc includes <gpiod.h>.
target_link_libraries(hal PUBLIC motion PRIVATE PkgConfig::LIBGPIOD)
vt_warnings(hal)
