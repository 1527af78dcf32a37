cmake_minimum_required(VERSION 3.18)
project(dgpc VERSION 0.1.0 LANGUAGES CXX)

# Options default ON only when this is the top-level project.
set(_dgpc_top OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(_dgpc_top ON)
endif()
option(DGPC_BUILD_TESTS "Build the GoogleTest suite" ${_dgpc_top})
option(DGPC_BUILD_BENCH "Build the benchmark" ${_dgpc_top})
option(DGPC_BUILD_CLI "Build the dgpc command-line tool" ${_dgpc_top})
option(DGPC_BUILD_PYTHON "Build the pybind11 module for CPython 3.11 and, where found, 3.13 (Blender's Pythons)" ${_dgpc_top})

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

add_subdirectory(native)

if(DGPC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DGPC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
