find_package(GTest REQUIRED)

add_executable(dgpc_tests
  native/shapes.cpp
  native/test_support.cpp
  native/mesh_test.cpp
  native/geodesic_polar_test.cpp
  native/mesh_io_test.cpp
  native/real_mesh_test.cpp
  native/uv_test.cpp
  native/exp_map_test.cpp
  native/atan2_pair_test.cpp
  native/robustness_test.cpp
)
# Real meshes fetched by scripts/fetch_meshes.sh; tests skip when they are absent.
set(DGPC_MESH_DIR "${PROJECT_SOURCE_DIR}/.cache/meshes" CACHE PATH "Folder of real test meshes")
target_compile_definitions(dgpc_tests PRIVATE DGPC_MESH_DIR="${DGPC_MESH_DIR}")
target_link_libraries(dgpc_tests PRIVATE dgpc dgpc_io GTest::gtest GTest::gtest_main)
target_compile_options(dgpc_tests PRIVATE -Wall -Wextra)
include(GoogleTest)
gtest_discover_tests(dgpc_tests DISCOVERY_TIMEOUT 60)

if(DGPC_BUILD_CLI)
  add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:dgpc_cli>)
  add_test(NAME cli_robustness COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/robustness_test.sh $<TARGET_FILE:dgpc_cli>)
endif()

if(DGPC_BUILD_PYTHON)
  # pytest on the module and the add-on's pure logic, with Blender's Python (3.11).
  add_test(NAME pytest
    COMMAND ${DGPC_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(pytest PROPERTIES ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python:${CMAKE_BINARY_DIR}/addon;DGPC_CLI=$<TARGET_FILE:dgpc_cli>")
endif()

if(DGPC_BUILD_PYTHON)
  # The add-on in background Blender: Debian's Blender 3.4 and PyPI's bpy 4.x
  # (the project's .venv, made by scripts/setup.sh). Both exit with pytest's code.
  set(DGPC_BLENDER "/usr/bin/blender" CACHE FILEPATH "Debian's Blender 3.x")
  set(DGPC_BPY_PYTHON "${PROJECT_SOURCE_DIR}/.venv/bin/python" CACHE FILEPATH "Python with the bpy 4.x module")
  add_test(NAME blender_3x
    COMMAND ${DGPC_BLENDER} -b --factory-startup --python-exit-code 1 --python ${CMAKE_CURRENT_SOURCE_DIR}/blender/run.py)
  add_test(NAME blender_bpy4x COMMAND ${DGPC_BPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/blender/run.py)
  set_tests_properties(blender_3x blender_bpy4x PROPERTIES ENVIRONMENT "DGPC_ADDON_PATH=${CMAKE_BINARY_DIR}/addon"
    TIMEOUT 600)
  # The 4.2+ extension package (made by scripts/build_extension.sh) installs and works.
  add_test(NAME extension_bpy4x COMMAND ${DGPC_BPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/blender/extension_check.py
    ${CMAKE_BINARY_DIR}/dgpc_decal_extension.zip ${CMAKE_BINARY_DIR}/extension_user)
endif()

if(DGPC_BUILD_BENCH)
  # The exact reference (bench/exact, CGAL) against known answers; it exists only
  # with the benchmark, which is what needs CGAL.
  add_executable(dgpc_exact_tests
    native/shapes.cpp
    native/test_support.cpp
    exact/exact_reference_test.cpp
  )
  target_include_directories(dgpc_exact_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/native)
  target_link_libraries(dgpc_exact_tests PRIVATE dgpc_exact dgpc_io GTest::gtest GTest::gtest_main)
  target_compile_options(dgpc_exact_tests PRIVATE -Wall -Wextra)
  gtest_discover_tests(dgpc_exact_tests DISCOVERY_TIMEOUT 60)
endif()
