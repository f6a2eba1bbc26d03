# Benchmarks (Google Benchmark). They measure the real code paths on the real recordings; run
# them with scripts/bench, which records the machine and date for BENCHMARKS.md.
# - motion_bench: motion/ (every *_bench.cc except daemon_*).
# - daemon_bench: the service's loop (daemon_*_bench.cc).
# - loop_timing: a program of its own for what Google Benchmark cannot measure: tick-start
#   jitter on the real clock with the other core busy, and memory over a long session.
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
file(GLOB daemon_bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/daemon_*_bench.cc)
list(REMOVE_ITEM bench_sources ${daemon_bench_sources})
file(GLOB render_bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/render_*_bench.cc)
list(REMOVE_ITEM bench_sources ${render_bench_sources})
add_executable(motion_bench ${bench_sources})
target_link_libraries(motion_bench PRIVATE motion vision vt_test_support benchmark::benchmark_main)
vt_warnings(motion_bench)
# The benchmarks also run as a smoke test (a handful of iterations), so they cannot rot.
add_test(NAME motion_bench_smoke COMMAND motion_bench --benchmark_min_time=0.001)

if(TARGET daemon_core)
  add_executable(daemon_bench ${daemon_bench_sources})
  target_link_libraries(daemon_bench PRIVATE daemon_core vt_test_support benchmark::benchmark_main)
  vt_warnings(daemon_bench)
  add_test(NAME daemon_bench_smoke COMMAND daemon_bench --benchmark_min_time=0.001)

  add_executable(loop_timing loop_timing.cc)
  target_link_libraries(loop_timing PRIVATE daemon_core vt_test_support)
  vt_warnings(loop_timing)
  add_test(NAME loop_timing_smoke COMMAND loop_timing --seconds 1 --rss-minutes 0.1)
endif()

# render_bench: the GL renderer on each back end (render_*_bench.cc): ms per 1280x720 frame,
# start-up to the first frame, resident memory.
if(TARGET render)
  add_executable(render_bench ${render_bench_sources})
  target_link_libraries(render_bench PRIVATE render vt_test_support benchmark::benchmark_main)
  vt_warnings(render_bench)
  add_test(NAME render_bench_smoke COMMAND render_bench --benchmark_min_time=0.001)
endif()

# fleet_scale: the fleet at scale (issue #23): simulated units publishing a real unit's day over
# TLS to the real Mosquitto, one or two real vtherapist-hubs, a real PostgreSQL; ingest rate and
# memory for BENCHMARKS.md. The smoke test runs 3 units with a one-session day.
if(TARGET daemon_hub AND TARGET vtherapist-hub AND TARGET vtherapistd)
  pkg_check_modules(BENCH_LIBPQ REQUIRED IMPORTED_TARGET libpq)
  pkg_check_modules(BENCH_LIBCRYPTO REQUIRED IMPORTED_TARGET libcrypto)
  add_executable(fleet_scale fleet_scale.cc unit_certificates.cc)
  target_include_directories(fleet_scale PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fleet_scale PRIVATE daemon_uplink daemon_fleet daemon_store
                                            vt_test_support GTest::gtest PkgConfig::BENCH_LIBPQ
                                            PkgConfig::BENCH_LIBCRYPTO)
  vt_warnings(fleet_scale)
  add_dependencies(fleet_scale vtherapist-hub vtherapistd)
  add_test(NAME fleet_scale_smoke COMMAND fleet_scale --units 3 --hubs 1 --sessions 1)
  set_tests_properties(fleet_scale_smoke PROPERTIES ENVIRONMENT "${VT_TEST_ENVIRONMENT}")

  # hub_bench: the hub's checks of one message, with and without the FHIR R4 schema.
  add_executable(hub_bench hub_message_checks.cc)
  target_link_libraries(hub_bench PRIVATE daemon_hub vt_test_support benchmark::benchmark_main)
  vt_warnings(hub_bench)
  add_test(NAME hub_bench_smoke COMMAND hub_bench --benchmark_min_time=0.001)
endif()
