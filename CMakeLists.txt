cmake_minimum_required(VERSION 3.25)
project(lbde VERSION 0.1.0 LANGUAGES CXX)

# lbde: a reference 2D lattice Boltzmann - discrete element solver with its V&V suite.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LBDE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LBDE_NATIVE "Tune for the build machine (-march=native)" OFF)

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(GTest REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
# Eigen and GSL: only the verification tools link them (verification/operator, dem_modes,
# rotating_walls); the solver stays free of them.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
# Debian's python3-* packages are seen only by the system interpreter.
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python with numpy/matplotlib/pytest")
find_package(Python3 REQUIRED COMPONENTS Interpreter)

add_compile_options(-Wall -Wextra -Wpedantic)
if(LBDE_NATIVE)
  add_compile_options(-march=native)
endif()
if(LBDE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

enable_testing()
add_subdirectory(solver)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/verification/CMakeLists.txt)
  add_subdirectory(verification)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/validation/CMakeLists.txt)
  add_subdirectory(validation)
endif()
