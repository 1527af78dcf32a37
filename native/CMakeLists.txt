find_package(glm REQUIRED)

add_library(dgpc STATIC
  src/mesh.cpp
  src/local_map.cpp
  src/geodesic_polar.cpp
  src/graph_distance.cpp
  src/fan_cache.cpp
  src/exp_map.cpp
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
# Our own strict OBJ/OFF readers (no third-party parser).
add_library(dgpc_io STATIC src/mesh_io.cpp)
target_compile_options(dgpc_io PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(dgpc_io PUBLIC dgpc)

if(DGPC_BUILD_CLI)
  add_executable(dgpc_cli cli/main.cpp)
  set_target_properties(dgpc_cli PROPERTIES OUTPUT_NAME dgpc RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  target_link_libraries(dgpc_cli PRIVATE dgpc_io)
  target_compile_options(dgpc_cli PRIVATE -Wall -Wextra -Wpedantic)
endif()

if(DGPC_BUILD_PYTHON)
  # Blender 3.4 (Debian) and the bpy 4.x module both run CPython 3.11: build for
  # exactly that interpreter and its headers, whatever python3 is first on PATH.
  set(DGPC_PYTHON "/usr/bin/python3.11" CACHE FILEPATH "CPython 3.11 to build the module for")
  if(NOT SKBUILD)  # scikit-build-core names the interpreter itself
    set(Python_EXECUTABLE "${DGPC_PYTHON}")
  endif()
  find_package(Python 3.11 EXACT REQUIRED COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(dgpc_python python/module.cpp)
  set_target_properties(dgpc_python PROPERTIES OUTPUT_NAME _dgpc LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
  target_link_libraries(dgpc_python PRIVATE dgpc)
  if(SKBUILD)  # building the wheel: the module installs at the top level as `_dgpc`
    install(TARGETS dgpc_python LIBRARY DESTINATION .)
  endif()
endif()

if(DGPC_BUILD_PYTHON AND NOT SKBUILD)
  # The add-on as Blender installs it: its Python files plus the compiled core,
  # assembled in build/addon/dgpc_decal; `addon_zip` packs the installable zip.
  set(DGPC_ADDON_SOURCES __init__.py native.py core.py bl_mesh.py stamping.py material.py render.py props.py ops.py ui.py)
  set(DGPC_ADDON_DIR ${CMAKE_BINARY_DIR}/addon/dgpc_decal)
  set(_addon_outputs)
  foreach(f ${DGPC_ADDON_SOURCES})
    add_custom_command(OUTPUT ${DGPC_ADDON_DIR}/${f}
      COMMAND ${CMAKE_COMMAND} -E copy ${PROJECT_SOURCE_DIR}/addon/dgpc_decal/${f} ${DGPC_ADDON_DIR}/${f}
      DEPENDS ${PROJECT_SOURCE_DIR}/addon/dgpc_decal/${f})
    list(APPEND _addon_outputs ${DGPC_ADDON_DIR}/${f})
  endforeach()
  add_custom_target(addon ALL
    COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:dgpc_python> ${DGPC_ADDON_DIR}/
    DEPENDS dgpc_python ${_addon_outputs}
    COMMENT "Assembling the Blender add-on in ${DGPC_ADDON_DIR}")
  add_custom_target(addon_zip
    COMMAND ${CMAKE_COMMAND} -E tar cf ${CMAKE_BINARY_DIR}/dgpc_decal.zip --format=zip dgpc_decal
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/addon
    DEPENDS addon
    COMMENT "Packing ${CMAKE_BINARY_DIR}/dgpc_decal.zip")
endif()
