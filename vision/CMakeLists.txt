# vision: the depth stack (DESIGN.md): depth images, person segmentation, synthetic depth, the
# .oni reader check and writer, the upper-body tracker, its fit and its joint filter, and the
# skinned human bodies (glTF, read with tinygltf). Pure C++ on the standard library, Eigen and
# motion/ (skeletons, joints); no device SDK, so the fuzzers and benchmarks link it without
# OpenNI2. Every .cc in this folder belongs to it.
find_package(TinyGLTF REQUIRED)
file(GLOB vision_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(vision ${vision_sources})
target_include_directories(vision PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vision PUBLIC motion PRIVATE TinyGLTF::TinyGLTF)
vt_warnings(vision)
