# Tests of the real `vtherapist` binary: exit statuses, messages and output files.
add_executable(cli_tests cli_test.cc analysis_cli_test.cc compliance_cli_test.cc depth_cli_test.cc
                         render_cli_test.cc)
target_link_libraries(cli_tests PRIVATE motion render vt_test_support nlohmann_json::nlohmann_json
                                        GTest::gtest_main)
target_compile_definitions(cli_tests PRIVATE VT_CLI_BINARY="$<TARGET_FILE:vtherapist>")
add_dependencies(cli_tests vtherapist)
vt_warnings(cli_tests)
if(VT_SANITIZE)
  # The render and depth commands load Mesa and OpenNI2, whose drivers leak by design (never shut
  # down, see render/gl_context.h and hal/openni_depth_reader.h); in the child `vtherapist` process
  # LeakSanitizer cannot tell their frames apart, so leak checking is off for these process tests
  # only. Address and undefined-behaviour checks stay on, and the in-process tests keep LSan.
  gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
else()
  gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60)
endif()
