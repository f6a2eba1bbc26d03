# daemon: the executables. `vtherapist` is the offline command-line tool.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cc)
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
add_executable(vtherapist ${cli_sources})
target_link_libraries(vtherapist PRIVATE motion CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(vtherapist PRIVATE VT_VERSION="${PROJECT_VERSION}")
vt_warnings(vtherapist)
endif()
