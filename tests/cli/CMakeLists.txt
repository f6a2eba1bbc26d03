# Tests of the real `vtherapist` binary: exit statuses, messages and output files.
add_executable(cli_tests cli_test.cc analysis_cli_test.cc compliance_cli_test.cc depth_cli_test.cc
                         render_cli_test.cc)
target_link_libraries(cli_tests PRIVATE motion render vt_test_support nlohmann_json::nlohmann_json
                                        GTest::gtest_main)
target_compile_definitions(cli_tests PRIVATE VT_CLI_BINARY="$<TARGET_FILE:vtherapist>")
add_dependencies(cli_tests vtherapist)
vt_warnings(cli_tests)
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60)
