# Tests of the real `vtherapist` binary: exit statuses, messages and output files.
file(GLOB cli_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
add_executable(cli_tests ${cli_test_sources})
target_link_libraries(cli_tests PRIVATE motion vision render vt_test_support nlohmann_json::nlohmann_json
                                        GTest::gtest_main)
add_dependencies(cli_tests vtherapist)
# The report's tests report on the session the daemon's main job stores.
add_dependencies(cli_tests vtherapistd)
# The report's browser test needs headless Chromium (scripts/install-deps installs it).
find_program(VT_CHROMIUM NAMES chromium chromium-browser)
if(VT_CHROMIUM)
  target_compile_definitions(cli_tests PRIVATE VT_CHROMIUM="${VT_CHROMIUM}")
else()
  message(STATUS "chromium not found: the report's browser test (CliReport.Chromium*) is not built")
endif()
vt_warnings(cli_tests)
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${VT_TEST_ENVIRONMENT}")
