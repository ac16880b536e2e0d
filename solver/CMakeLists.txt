# lbde solver: one library per concern, composed by the `lbde` executable.
#   lb/     lattice Boltzmann (velocity set, collisions, collide-stream sweep, boundaries, fluid)
#   units/  the SI <-> lattice unit converter
#   scene/  TOML scene files: key registry, checked reader, loader
#   io/     writers (VTK, CSV, atomic files)
#   sim/    assembly of a model from a scene, the run loop, reporters
#   dem/    discrete elements (its own CMakeLists)
#   coupling/ LB-DE coupling: disks on the lattice, moving bounce-back, forces, sub-cycling
#   app/    the command-line front end

add_library(lbde_lb STATIC
  lb/collide_stream.cpp lb/boundary_periodic.cpp lb/boundary_wall.cpp lb/boundary_zou_he.cpp lb/fluid.cpp)
target_include_directories(lbde_lb PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lbde_lb PUBLIC OpenMP::OpenMP_CXX)

add_library(lbde_scene STATIC scene/key_registry.cpp scene/toml_reader.cpp scene/scene_loader.cpp
  scene/dem_scene_loader.cpp scene/particle_csv.cpp scene/container_loader.cpp)
target_include_directories(lbde_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lbde_scene PUBLIC PkgConfig::TOMLPP nlohmann_json::nlohmann_json)

add_library(lbde_io STATIC io/atomic_file.cpp io/vtk_writer.cpp io/csv_writer.cpp io/particle_writer.cpp
  io/checkpoint_file.cpp)
target_include_directories(lbde_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(dem)

add_library(lbde_coupling STATIC coupling/solid_map.cpp coupling/particle_boundary.cpp coupling/coupler.cpp
  coupling/coupler_state_io.cpp coupling/container_boundary.cpp)
target_link_libraries(lbde_coupling PUBLIC lbde_lb lbde_dem)

add_library(lbde_sim STATIC sim/fluid_setup.cpp sim/model.cpp sim/snapshot.cpp sim/reporters.cpp sim/pressure_columns.cpp
  sim/run_loop.cpp sim/steady_monitor.cpp sim/reporter_state.cpp sim/model_state_io.cpp sim/checkpoint.cpp
  sim/memory_estimate.cpp sim/threads.cpp sim/step_control.cpp)
target_link_libraries(lbde_sim PUBLIC lbde_lb lbde_scene lbde_io lbde_dem lbde_coupling)

add_executable(lbde app/main.cpp app/cli_args.cpp app/cmd_run.cpp app/cmd_info.cpp app/summary.cpp)
target_link_libraries(lbde PRIVATE lbde_sim)

# Unit tests (GoogleTest, label `unit`).
include(GoogleTest)
file(GLOB LBDE_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp)
add_executable(lbde_unit_tests ${LBDE_UNIT_TEST_SOURCES})
target_link_libraries(lbde_unit_tests PRIVATE lbde_sim GTest::gtest_main)
target_compile_definitions(lbde_unit_tests PRIVATE LBDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(lbde_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
add_subdirectory(bench)
