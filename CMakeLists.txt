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
# AddressSanitizer + UndefinedBehaviorSanitizer on everything (scripts/sanitize.sh, with clang).
# UB aborts instead of printing and going on, so a finding fails its test. The runtime is
# the shared one, so the Python module (loaded with LD_PRELOAD) and the executables it
# starts share one copy.
option(DGPC_SANITIZE "Build with ASan + UBSan (clang), failing on the first finding" OFF)
if(DGPC_SANITIZE)
  set(_dgpc_san -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    list(APPEND _dgpc_san -shared-libasan)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libclang_rt.asan-x86_64.so
                    OUTPUT_VARIABLE _dgpc_asan_rt OUTPUT_STRIP_TRAILING_WHITESPACE)
    get_filename_component(_dgpc_asan_dir "${_dgpc_asan_rt}" DIRECTORY)
    add_link_options(-Wl,-rpath,${_dgpc_asan_dir})
  endif()
  add_compile_options(${_dgpc_san})
  add_link_options(${_dgpc_san})
endif()
# libFuzzer targets in fuzz/ (clang; with DGPC_SANITIZE, also coverage-guided
# through the library).
option(DGPC_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang)" OFF)
if(DGPC_BUILD_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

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
if(DGPC_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
