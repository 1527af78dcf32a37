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
  src/mesh_update.cpp
  src/resample.cpp
  src/polygon.cpp
)
target_include_directories(dgpc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(dgpc PUBLIC cxx_std_17)
find_package(Threads REQUIRED)  # Mesh builds large meshes on two threads (std::thread)
target_link_libraries(dgpc PUBLIC glm::glm Threads::Threads)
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
  # One module per CPython that the supported Blenders run: 3.11 (Debian's Blender
  # 3.4, bpy 4.5) and 3.13 (bpy 5.x). Each is built for exactly that interpreter and
  # its headers, whatever python3 is first on PATH; their ABI suffixes
  # (_dgpc.cpython-311-..., _dgpc.cpython-313-...) let them sit side by side.
  set(DGPC_PYTHON "/usr/bin/python3.11" CACHE FILEPATH "CPython 3.11 to build the module for")
  set(DGPC_PYTHON313 "" CACHE FILEPATH
    "CPython 3.13 to build the module for too (Blender 5.x); empty: .venv313/bin/python where scripts/setup.sh made it")
  set(_py313 "${DGPC_PYTHON313}")
  if(NOT _py313 AND EXISTS "${PROJECT_SOURCE_DIR}/.venv313/bin/python")
    set(_py313 "${PROJECT_SOURCE_DIR}/.venv313/bin/python")
  endif()
  # For tests/: the 3.13 interpreter in use, or empty (then the Blender 5.x tests are skipped).
  set(DGPC_PYTHON313_USED "${_py313}" CACHE INTERNAL "")
  if(NOT SKBUILD)  # scikit-build-core names the interpreter itself
    set(Python_EXECUTABLE "${DGPC_PYTHON}")
  endif()
  find_package(Python 3.11 EXACT REQUIRED COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  # pybind11 2.13+ (PyPI's, in .venv) declares CPython 3.13 support; Debian 12's 2.10 does not.
  set(_pybind11_hints)
  foreach(_venv_python "${PROJECT_SOURCE_DIR}/.venv/bin/python" "${_py313}")
    if(_venv_python AND EXISTS "${_venv_python}")
      execute_process(COMMAND "${_venv_python}" -m pybind11 --cmakedir OUTPUT_VARIABLE _dir
        OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _rc)
      if(_rc EQUAL 0)
        list(APPEND _pybind11_hints "${_dir}")
      endif()
    endif()
  endforeach()
  find_package(pybind11 2.13 CONFIG REQUIRED HINTS ${_pybind11_hints})
  pybind11_add_module(dgpc_python python/module.cpp)
  set_target_properties(dgpc_python PROPERTIES OUTPUT_NAME _dgpc LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
  target_link_libraries(dgpc_python PRIVATE dgpc)
  set(DGPC_PYTHON_MODULES dgpc_python)

  if(_py313)
    # FindPython holds one interpreter per project, so the 3.13 module is set up
    # by hand from that interpreter's own sysconfig: headers and ABI suffix.
    execute_process(COMMAND "${_py313}" -c
      "import sys, sysconfig as s; assert sys.version_info[:2] == (3, 13); print(s.get_paths()['include'] + ';' + s.get_config_var('EXT_SUFFIX'))"
      OUTPUT_VARIABLE _py313_config OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc)
    if(NOT _rc EQUAL 0)
      message(FATAL_ERROR "${_py313} is not a working CPython 3.13 (set DGPC_PYTHON313 to one)")
    endif()
    list(GET _py313_config 0 _py313_include)
    list(GET _py313_config 1 _py313_suffix)
    add_library(dgpc_python313 MODULE python/module.cpp)
    target_include_directories(dgpc_python313 SYSTEM PRIVATE "${_py313_include}")
    target_link_libraries(dgpc_python313 PRIVATE dgpc pybind11::headers)
    if(NOT DEFINED CMAKE_INTERPROCEDURAL_OPTIMIZATION)  # as pybind11_add_module does
      target_link_libraries(dgpc_python313 PRIVATE pybind11::lto)
    endif()
    set_target_properties(dgpc_python313 PROPERTIES PREFIX "" SUFFIX "${_py313_suffix}" OUTPUT_NAME _dgpc
      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
    if(CMAKE_BUILD_TYPE MATCHES "Release|MinSizeRel")
      pybind11_strip(dgpc_python313)
    endif()
    list(APPEND DGPC_PYTHON_MODULES dgpc_python313)
    message(STATUS "dgpc: the Python module is built for CPython 3.11 and 3.13 (${_py313})")
  else()
    message(STATUS "dgpc: no CPython 3.13 (no .venv313, DGPC_PYTHON313 empty): the module is built for 3.11 only")
  endif()
  if(SKBUILD)  # building the wheel: the modules install at the top level as `_dgpc`
    install(TARGETS ${DGPC_PYTHON_MODULES} LIBRARY DESTINATION .)
  endif()
endif()

if(DGPC_BUILD_PYTHON AND NOT SKBUILD)
  # The add-on as Blender installs it: its Python files plus the compiled core,
  # assembled in build/addon/dgpc_decal; `addon_zip` packs the installable zip.
  set(DGPC_ADDON_SOURCES __init__.py native.py core.py bl_compat.py bl_mesh.py stamping.py material.py render.py props.py ops.py ui.py
    decal_logic.py decal_compute.py decal_material.py stack.py stack_props.py stack_ops.py place.py preview.py
    relax.py relax_ops.py channels.py bake.py bake_logic.py)
  set(DGPC_ADDON_DIR ${CMAKE_BINARY_DIR}/addon/dgpc_decal)
  set(_addon_outputs)
  foreach(f ${DGPC_ADDON_SOURCES})
    add_custom_command(OUTPUT ${DGPC_ADDON_DIR}/${f}
      COMMAND ${CMAKE_COMMAND} -E copy ${PROJECT_SOURCE_DIR}/addon/dgpc_decal/${f} ${DGPC_ADDON_DIR}/${f}
      DEPENDS ${PROJECT_SOURCE_DIR}/addon/dgpc_decal/${f})
    list(APPEND _addon_outputs ${DGPC_ADDON_DIR}/${f})
  endforeach()
  set(_module_files)
  foreach(t ${DGPC_PYTHON_MODULES})
    list(APPEND _module_files $<TARGET_FILE:${t}>)
  endforeach()
  add_custom_target(addon ALL
    COMMAND ${CMAKE_COMMAND} -E copy ${_module_files} ${DGPC_ADDON_DIR}/
    DEPENDS ${DGPC_PYTHON_MODULES} ${_addon_outputs}
    COMMENT "Assembling the Blender add-on in ${DGPC_ADDON_DIR}")
  add_custom_target(addon_zip
    COMMAND ${CMAKE_COMMAND} -E tar cf ${CMAKE_BINARY_DIR}/dgpc_decal.zip --format=zip dgpc_decal
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/addon
    DEPENDS addon
    COMMENT "Packing ${CMAKE_BINARY_DIR}/dgpc_decal.zip")
endif()
