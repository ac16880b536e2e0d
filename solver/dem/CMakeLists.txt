# lbde_dem: the 2D discrete element engine (namespace lbde::dem). Users include "dem/engine.hpp".
add_library(lbde_dem STATIC
  cell_list.cpp
  contact_forces.cpp
  contact_store.cpp
  critical_step.cpp
  engine.cpp
  engine_divergence.cpp
  engine_output.cpp
  integrator.cpp
  material.cpp
  parallel.cpp
  particles.cpp
  state_io.cpp
)
target_include_directories(lbde_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_features(lbde_dem PUBLIC cxx_std_20)
target_link_libraries(lbde_dem PUBLIC OpenMP::OpenMP_CXX)

if(TARGET GTest::gtest_main)
  file(GLOB LBDE_DEM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp)
  add_executable(lbde_dem_tests ${LBDE_DEM_TEST_SOURCES})
  target_link_libraries(lbde_dem_tests PRIVATE lbde_dem GTest::gtest_main)
  include(GoogleTest)
  # passive OpenMP waiting: spinning workers make the 2-thread tests crawl on a busy machine
  gtest_discover_tests(lbde_dem_tests DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS unit ENVIRONMENT "OMP_WAIT_POLICY=passive")
endif()

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(lbde_dem_bench bench/dem_bench.cpp)
  target_link_libraries(lbde_dem_bench PRIVATE lbde_dem benchmark::benchmark)
endif()
