# config: the shipped configuration and exercise library (data in this folder's subfolders) and
# the code that reads them: TOML parsing and schema validation. Every .cc here belongs to it.
find_package(tomlplusplus 3 REQUIRED)
file(GLOB config_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(config ${config_sources})
target_link_libraries(config PUBLIC motion PRIVATE tomlplusplus::tomlplusplus)
vt_warnings(config)
