# libFuzzer targets (clang only; the top-level option DGPC_BUILD_FUZZ, which
# scripts/sanitize.sh turns on together with DGPC_SANITIZE). Each is an
# executable that takes a corpus folder: `fuzz_read_obj fuzz/corpus/read_obj`.
foreach(target read_obj read_off mesh_query)
  add_executable(fuzz_${target} ${target}_fuzzer.cpp)
  target_link_libraries(fuzz_${target} PRIVATE dgpc_io)
  target_compile_options(fuzz_${target} PRIVATE -Wall -Wextra -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endforeach()
