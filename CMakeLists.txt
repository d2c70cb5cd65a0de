cmake_minimum_required(VERSION 3.18)
# C is enabled because Debian 12's VTK (pulled in by PCL's config) needs MPI's C targets.
project(kitchenmap VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

option(KITCHENMAP_BUILD_TESTS "Build the GoogleTest suites" ON)
option(KITCHENMAP_BUILD_BENCH "Build the side-by-side benchmark programs" ON)

find_package(MPI COMPONENTS C)
find_package(PCL 1.13 REQUIRED COMPONENTS common io kdtree search features filters surface segmentation sample_consensus registration)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Ceres REQUIRED)
find_package(CGAL REQUIRED)
# FLANN (the nD correspondence search) is header-only here, but its headers use LZ4.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)

# Where tests and benchmarks find the shared third-party data (never copied in).
set(KITCHENMAP_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Shared real data")
set(KITCHENMAP_DATA "${CMAKE_SOURCE_DIR}/data")

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
add_compile_definitions(KITCHENMAP_VERSION="${PROJECT_VERSION}")

add_subdirectory(core)
add_subdirectory(registration)
add_subdirectory(resampling)
add_subdirectory(segmentation)
add_subdirectory(simulation)
add_subdirectory(classification)
add_subdirectory(semantic_map)
add_subdirectory(apps)

if(KITCHENMAP_BUILD_TESTS OR KITCHENMAP_BUILD_BENCH)
  # Registration ground truth (pose files, error measures, crops), for tests and benchmarks.
  add_library(kitchenmap_ground_truth STATIC tests/support/ground_truth.cpp)
  target_link_libraries(kitchenmap_ground_truth PUBLIC kitchenmap_core)
endif()
if(KITCHENMAP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(KITCHENMAP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
