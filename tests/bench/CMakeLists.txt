# Benchmarks (Google Benchmark). They measure the real code paths on the real recordings; run
# them with scripts/bench, which records the machine and date for BENCHMARKS.md.
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
add_executable(motion_bench ${bench_sources})
target_link_libraries(motion_bench PRIVATE motion vt_test_support benchmark::benchmark_main)
vt_warnings(motion_bench)
# The benchmarks also run as a smoke test (a handful of iterations), so they cannot rot.
add_test(NAME motion_bench_smoke COMMAND motion_bench --benchmark_min_time=0.001)
