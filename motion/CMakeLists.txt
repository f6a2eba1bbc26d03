# motion: pure C++ on the standard library and Eigen (DESIGN.md). No clocks, threads or I/O other
# than the file formats' readers and writers. Every .cc in this folder belongs to it.
file(GLOB motion_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(motion ${motion_sources})
target_include_directories(motion PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(motion PUBLIC base Eigen3::Eigen)
vt_warnings(motion)
