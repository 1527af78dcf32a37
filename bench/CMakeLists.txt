add_executable(dgpc_bench bench_main.cpp)
target_link_libraries(dgpc_bench PRIVATE dgpc dgpc_io)
set_target_properties(dgpc_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_compile_options(dgpc_bench PRIVATE -Wall -Wextra)

add_subdirectory(exact)

# The "Magic Wand" dab (issue 11): one brush dab's core cost at growing mesh sizes.
add_executable(dgpc_bench_relax bench_relax.cpp)
target_link_libraries(dgpc_bench_relax PRIVATE dgpc)
set_target_properties(dgpc_bench_relax PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_compile_options(dgpc_bench_relax PRIVATE -Wall -Wextra)

# Live placement (issue 10): one mouse move's solver query and preview pass.
add_executable(dgpc_bench_place bench_place.cpp)
target_link_libraries(dgpc_bench_place PRIVATE dgpc)
set_target_properties(dgpc_bench_place PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_compile_options(dgpc_bench_place PRIVATE -Wall -Wextra)

# A radius query at places the solver has not visited versus the same places
# again (issue 8 item 5): the cost of building the fan records.
add_executable(dgpc_bench_fresh bench_fresh.cpp)
target_link_libraries(dgpc_bench_fresh PRIVATE dgpc)
set_target_properties(dgpc_bench_fresh PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_compile_options(dgpc_bench_fresh PRIVATE -Wall -Wextra)
