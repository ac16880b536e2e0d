# solver/bench: the performance benchmark `lbde_bench` (memory bandwidth, LB kernels, scenes, DEM;
# Google Benchmark) and `lbde_bench_tests` (the sweep's store paths and thread determinism, label
# `unit`). The performance report, verification/performance/case.py, runs lbde_bench.
add_library(lbde_bench_support STATIC scenes.cpp machine.cpp stream_copy.cpp)
target_include_directories(lbde_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(lbde_bench_support PUBLIC lbde_sim nlohmann_json::nlohmann_json)
target_compile_definitions(lbde_bench_support PRIVATE LBDE_BENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
                           LBDE_BENCH_NATIVE=$<BOOL:${LBDE_NATIVE}>)

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(lbde_bench bench_main.cpp)
  target_link_libraries(lbde_bench PRIVATE lbde_bench_support benchmark::benchmark)
else()
  message(WARNING "Google Benchmark not found (Debian: libbenchmark-dev): lbde_bench is not built")
endif()

add_executable(lbde_bench_tests test_bench.cpp)
target_link_libraries(lbde_bench_tests PRIVATE lbde_bench_support GTest::gtest_main)
gtest_discover_tests(lbde_bench_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
