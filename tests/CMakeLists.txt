find_package(GTest REQUIRED)
include(GoogleTest)

# Shared test helpers (tolerance comparisons, paths to the data the tests read).
add_library(vt_test_support INTERFACE)
target_include_directories(vt_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(vt_test_support INTERFACE
  VT_SHARED_DATA_DIR="${VT_SHARED_DATA_DIR}"
  VT_CONFIG_DIR="${VT_CONFIG_DIR}"
  VT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

# In the sanitizer build every test, and every process a test starts, reads the one list of
# leaks that are not ours (sanitizers/lsan_suppressions.txt, each entry with its reason). Only the
# sanitizer runtime reads LSAN_OPTIONS, so the other builds carry it unused.
set(VT_TEST_ENVIRONMENT
    "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/sanitizers/lsan_suppressions.txt:print_suppressions=0")

# One test binary per module; every *_test.cc in a module's folder belongs to it.
file(GLOB motion_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/motion/*_test.cc)
add_executable(motion_tests ${motion_test_sources})
target_link_libraries(motion_tests PRIVATE motion vt_test_support GTest::gtest_main)
vt_warnings(motion_tests)
gtest_discover_tests(motion_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${VT_TEST_ENVIRONMENT}")

# tests/<folder> tests the library target of the same name (daemon/core is `daemon_core`,
# daemon/report is `daemon_report`).
foreach(folder config hal render daemon report)
  set(library ${folder})
  if(folder STREQUAL "daemon")
    set(library daemon_core)
  elseif(folder STREQUAL "report")
    set(library daemon_report)
  endif()
  file(GLOB module_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cc)
  if(module_test_sources AND TARGET ${library})
    set(module ${folder})
    add_executable(${module}_tests ${module_test_sources})
    target_link_libraries(${module}_tests PRIVATE ${library} vt_test_support GTest::gtest_main)
    vt_warnings(${module}_tests)
    gtest_discover_tests(${module}_tests DISCOVERY_TIMEOUT 60
                         PROPERTIES ENVIRONMENT "${VT_TEST_ENVIRONMENT}")
  endif()
endforeach()

# The systemd unit's test checks the shipped unit in systemd/.
if(TARGET daemon_tests)
  target_compile_definitions(daemon_tests PRIVATE VT_SYSTEMD_DIR="${CMAKE_SOURCE_DIR}/systemd")
endif()

# The service's end-to-end tests run the real vtherapistd.
if(TARGET daemon_tests AND TARGET vtherapistd)
  target_compile_definitions(daemon_tests PRIVATE VT_DAEMON_BINARY="$<TARGET_FILE:vtherapistd>")
  target_link_libraries(daemon_tests PRIVATE nlohmann_json::nlohmann_json)
  add_dependencies(daemon_tests vtherapistd)
endif()

add_subdirectory(cli)
add_subdirectory(fuzz)

if(VT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
