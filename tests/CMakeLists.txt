find_package(GTest REQUIRED)
include(GoogleTest)

# Shared test helpers (tolerance comparisons, paths to the data the tests read).
add_library(vt_test_support INTERFACE)
target_include_directories(vt_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(vt_test_support INTERFACE
  VT_SHARED_DATA_DIR="${VT_SHARED_DATA_DIR}"
  VT_CONFIG_DIR="${VT_CONFIG_DIR}"
  VT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

# One test binary per module; every *_test.cc in a module's folder belongs to it.
file(GLOB motion_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/motion/*_test.cc)
add_executable(motion_tests ${motion_test_sources})
target_link_libraries(motion_tests PRIVATE motion vt_test_support GTest::gtest_main)
vt_warnings(motion_tests)
gtest_discover_tests(motion_tests DISCOVERY_TIMEOUT 60)

foreach(module hal render)
  file(GLOB module_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cc)
  if(module_test_sources AND TARGET ${module})
    add_executable(${module}_tests ${module_test_sources})
    target_link_libraries(${module}_tests PRIVATE ${module} vt_test_support GTest::gtest_main)
    vt_warnings(${module}_tests)
    gtest_discover_tests(${module}_tests DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

add_subdirectory(cli)

if(VT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
