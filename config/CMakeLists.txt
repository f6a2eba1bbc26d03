# config: the shipped configuration and exercise library (data in this folder's subfolders) and
# the code that reads them: TOML parsing and schema validation. Every .cc here belongs to it.
find_package(tomlplusplus 3 REQUIRED)
file(GLOB config_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(config ${config_sources})
target_link_libraries(config PUBLIC motion vision)
if(VT_FUZZ)
  # The fuzz build compiles toml++ from its headers into this library: Debian's
  # libtomlplusplus3 carries no coverage counters or sanitizer checks, so linking it would leave
  # the parser itself blind to the fuzzer and unchecked (RELIABILITY.md).
  get_target_property(toml_include tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
  target_include_directories(config SYSTEM PRIVATE ${toml_include})
  target_compile_definitions(config PRIVATE TOML_HEADER_ONLY=1)
else()
  target_link_libraries(config PRIVATE tomlplusplus::tomlplusplus)
endif()
vt_warnings(config)
