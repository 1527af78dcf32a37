find_package(glm REQUIRED)

add_library(dgpc STATIC
  src/mesh.cpp
  src/local_map.cpp
  src/geodesic_polar.cpp
  src/graph_distance.cpp
  src/sources.cpp
  src/uv.cpp
  src/nearest.cpp
)
target_include_directories(dgpc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(dgpc PUBLIC cxx_std_17)
target_link_libraries(dgpc PUBLIC glm::glm)
set_target_properties(dgpc PROPERTIES POSITION_INDEPENDENT_CODE ON)
# No errno from sqrt: lets the compiler emit a bare sqrtsd in the inner loop.
target_compile_options(dgpc PRIVATE -Wall -Wextra -Wpedantic -fno-math-errno)

# Mesh file reading stays out of the core library: only the CLI, tests and
# benchmarks read files.
find_path(TINYOBJLOADER_INCLUDE_DIR tiny_obj_loader.h REQUIRED)
add_library(dgpc_io STATIC src/mesh_io.cpp)
target_include_directories(dgpc_io SYSTEM PRIVATE ${TINYOBJLOADER_INCLUDE_DIR})
target_link_libraries(dgpc_io PUBLIC dgpc)

if(DGPC_BUILD_CLI)
  add_executable(dgpc_cli cli/main.cpp)
  set_target_properties(dgpc_cli PROPERTIES OUTPUT_NAME dgpc RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  target_link_libraries(dgpc_cli PRIVATE dgpc_io)
  target_compile_options(dgpc_cli PRIVATE -Wall -Wextra -Wpedantic)
endif()
