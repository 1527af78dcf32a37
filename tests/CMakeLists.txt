find_package(GTest REQUIRED)

add_executable(dgpc_tests
  native/shapes.cpp
  native/test_support.cpp
  native/mesh_test.cpp
  native/geodesic_polar_test.cpp
  native/radius_test.cpp
  native/mesh_io_test.cpp
  native/real_mesh_test.cpp
  native/uv_test.cpp
  native/exp_map_test.cpp
  native/atan2_pair_test.cpp
  native/resample_test.cpp
  native/nonconvex_shapes.cpp
  native/nonconvex_test.cpp
  native/sanitizer_findings_test.cpp
  native/robustness_test.cpp
)
# Real meshes fetched by scripts/fetch_meshes.sh; tests skip when they are absent.
set(DGPC_MESH_DIR "${PROJECT_SOURCE_DIR}/.cache/meshes" CACHE PATH "Folder of real test meshes")
target_compile_definitions(dgpc_tests PRIVATE DGPC_MESH_DIR="${DGPC_MESH_DIR}")
target_link_libraries(dgpc_tests PRIVATE dgpc dgpc_io GTest::gtest GTest::gtest_main)
target_compile_options(dgpc_tests PRIVATE -Wall -Wextra)
include(GoogleTest)
gtest_discover_tests(dgpc_tests DISCOVERY_TIMEOUT 60)

# The sweep (issue 9): every vertex of three real meshes and 500 of a fourth as
# sources, whole-mesh and radius-limited. A benchmark's size: Release builds only.
add_executable(dgpc_sweep_tests native/shapes.cpp native/test_support.cpp native/sweep_test.cpp)
target_compile_definitions(dgpc_sweep_tests PRIVATE DGPC_MESH_DIR="${DGPC_MESH_DIR}")
target_link_libraries(dgpc_sweep_tests PRIVATE dgpc dgpc_io GTest::gtest GTest::gtest_main)
target_compile_options(dgpc_sweep_tests PRIVATE -Wall -Wextra)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  gtest_discover_tests(dgpc_sweep_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endif()

if(DGPC_BUILD_CLI)
  add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:dgpc_cli>)
  add_test(NAME cli_robustness COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/robustness_test.sh $<TARGET_FILE:dgpc_cli>)
  add_test(NAME cli_relax COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/relax_test.sh $<TARGET_FILE:dgpc_cli>)
endif()

if(DGPC_BUILD_PYTHON)
  # pytest on the module and the add-on's pure logic, with Blender's Python (3.11).
  add_test(NAME pytest
    COMMAND ${DGPC_PYTHON} -m pytest -q -rs -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(pytest PROPERTIES ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python:${CMAKE_BINARY_DIR}/addon;DGPC_CLI=$<TARGET_FILE:dgpc_cli>")
  if(DGPC_PYTHON313_USED)  # the same on Blender 5.x's Python, with its own build of the module
    add_test(NAME pytest_py313
      COMMAND ${DGPC_PYTHON313_USED} -m pytest -q -rs -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(pytest_py313 PROPERTIES ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python:${CMAKE_BINARY_DIR}/addon;DGPC_CLI=$<TARGET_FILE:dgpc_cli>")
  endif()
endif()

if(DGPC_BUILD_PYTHON)
  # The full add-on suite in background Blender, on every supported version:
  # Debian's Blender 3.4, PyPI's bpy 4.5 (.venv, CPython 3.11) and bpy 5.x
  # (.venv313, CPython 3.13), all made by scripts/setup.sh. Each exits with pytest's code.
  set(DGPC_BLENDER "/usr/bin/blender" CACHE FILEPATH "Debian's Blender 3.x")
  set(DGPC_BPY_PYTHON "${PROJECT_SOURCE_DIR}/.venv/bin/python" CACHE FILEPATH "Python with the bpy 4.x module")
  set(DGPC_BPY5_PYTHON "${PROJECT_SOURCE_DIR}/.venv313/bin/python" CACHE FILEPATH "Python with the bpy 5.x module")
  set(_run ${CMAKE_CURRENT_SOURCE_DIR}/blender/run.py)
  set(_ext_check ${CMAKE_CURRENT_SOURCE_DIR}/blender/extension_check.py)
  set(_ext_zip ${CMAKE_BINARY_DIR}/dgpc_decal_extension.zip)
  add_test(NAME blender_3x COMMAND ${DGPC_BLENDER} -b --factory-startup --python-exit-code 1 --python ${_run})
  add_test(NAME blender_bpy4x COMMAND ${DGPC_BPY_PYTHON} ${_run})
  # The 4.2+ extension package (made by scripts/build_extension.sh) installs and works;
  # each version checks that it loaded its own build of _dgpc from the one zip.
  add_test(NAME extension_bpy4x COMMAND ${DGPC_BPY_PYTHON} ${_ext_check} ${_ext_zip}
    ${CMAKE_BINARY_DIR}/extension_user_4x)
  # The legacy zip (made by scripts/build_extension.sh too) installs and works, with its own _dgpc.
  set(_legacy_check ${CMAKE_CURRENT_SOURCE_DIR}/blender/legacy_zip_check.py)
  set(_legacy_zip ${CMAKE_BINARY_DIR}/dgpc_decal.zip)
  add_test(NAME blender_legacy_zip_3x COMMAND ${DGPC_BLENDER} -b --factory-startup --python-exit-code 1 --python
    ${_legacy_check} -- ${_legacy_zip} ${CMAKE_BINARY_DIR}/legacy_user_3x)
  add_test(NAME blender_legacy_zip_bpy4x COMMAND ${DGPC_BPY_PYTHON} ${_legacy_check} ${_legacy_zip}
    ${CMAKE_BINARY_DIR}/legacy_user_4x)
  set(_blender_tests blender_3x blender_bpy4x)
  if(DGPC_PYTHON313_USED AND EXISTS "${DGPC_BPY5_PYTHON}")
    add_test(NAME blender_bpy5x COMMAND ${DGPC_BPY5_PYTHON} ${_run})
    add_test(NAME extension_bpy5x COMMAND ${DGPC_BPY5_PYTHON} ${_ext_check} ${_ext_zip}
      ${CMAKE_BINARY_DIR}/extension_user_5x)
    add_test(NAME blender_legacy_zip_bpy5x COMMAND ${DGPC_BPY5_PYTHON} ${_legacy_check} ${_legacy_zip}
      ${CMAKE_BINARY_DIR}/legacy_user_5x)
    list(APPEND _blender_tests blender_bpy5x)
  else()
    # No CPython 3.13 here: the 5.x entries still run, and report themselves skipped, with the reason.
    set(_reason "skipped: no CPython 3.13 on this machine (scripts/setup.sh found none under pyenv), so no .venv313 with bpy 5.x")
    foreach(t blender_bpy5x extension_bpy5x blender_legacy_zip_bpy5x)
      add_test(NAME ${t} COMMAND sh -c "echo '${t}: ${_reason}'; exit 77")
      set_tests_properties(${t} PROPERTIES SKIP_RETURN_CODE 77)
    endforeach()
    message(STATUS "dgpc: blender_bpy5x, extension_bpy5x and blender_legacy_zip_bpy5x will report as skipped: no CPython 3.13")
  endif()
  set_tests_properties(${_blender_tests} PROPERTIES ENVIRONMENT "DGPC_ADDON_PATH=${CMAKE_BINARY_DIR}/addon"
    TIMEOUT 600)
  # The main job (scripts/run.sh) end to end in Debian's Blender: Suzanne stamped,
  # saved and rendered with Cycles; demo.py fails when the stamp reports a failure.
  add_test(NAME blender_demo_3x COMMAND ${DGPC_BLENDER} -b --factory-startup --python-exit-code 1
    --python ${PROJECT_SOURCE_DIR}/blender_scripts/demo.py -- ${CMAKE_BINARY_DIR}/demo_out)
  set_tests_properties(blender_demo_3x PROPERTIES ENVIRONMENT "DGPC_ADDON_PATH=${CMAKE_BINARY_DIR}/addon"
    TIMEOUT 600)
  # Live placement in Blender 3.4's real GUI, under Xvfb with Mesa's software OpenGL,
  # driven by simulated events (mouse moves, wheel, clicks, Esc); exits 0 when every check passed.
  find_program(DGPC_XVFB_RUN xvfb-run)
  if(DGPC_XVFB_RUN)
    add_test(NAME blender_gui_3x COMMAND ${DGPC_XVFB_RUN} -a -s "-screen 0 1280x800x24" ${DGPC_BLENDER}
      --factory-startup --enable-event-simulate --python ${CMAKE_CURRENT_SOURCE_DIR}/blender/gui_place.py)
    set_tests_properties(blender_gui_3x PROPERTIES
      ENVIRONMENT "DGPC_ADDON_PATH=${CMAKE_BINARY_DIR}/addon;DGPC_ADDON_ZIP=${CMAKE_BINARY_DIR}/dgpc_decal.zip;BLENDER_USER_SCRIPTS=${CMAKE_BINARY_DIR}/gui_user/scripts;BLENDER_USER_CONFIG=${CMAKE_BINARY_DIR}/gui_user/config;LIBGL_ALWAYS_SOFTWARE=1"
      TIMEOUT 600)
    # Issue 10's "Done when" as one walkthrough: install, pick an image, place three decals
    # live on a subdivided Suzanne, reorder, edit one, subdivide, re-apply, render.
    add_test(NAME blender_gui_workflow_3x COMMAND ${DGPC_XVFB_RUN} -a -s "-screen 0 1280x800x24" ${DGPC_BLENDER}
      --factory-startup --enable-event-simulate --python ${CMAKE_CURRENT_SOURCE_DIR}/blender/gui_workflow.py)
    set_tests_properties(blender_gui_workflow_3x PROPERTIES
      ENVIRONMENT "DGPC_ADDON_PATH=${CMAKE_BINARY_DIR}/addon;DGPC_ADDON_ZIP=${CMAKE_BINARY_DIR}/dgpc_decal.zip;BLENDER_USER_SCRIPTS=${CMAKE_BINARY_DIR}/gui_workflow_user/scripts;BLENDER_USER_CONFIG=${CMAKE_BINARY_DIR}/gui_workflow_user/config;LIBGL_ALWAYS_SOFTWARE=1"
      TIMEOUT 600)
    # The live-placement benchmark with its GPU batch, on a small grid: it must quit
    # cleanly (exit 0; it segfaulted on quit after wm.read_factory_settings).
    add_test(NAME blender_bench_place_gui_3x COMMAND ${DGPC_XVFB_RUN} -a -s "-screen 0 1280x800x24" ${DGPC_BLENDER}
      --factory-startup --python-exit-code 1 --python ${PROJECT_SOURCE_DIR}/blender_scripts/bench_place.py -- 40)
    set_tests_properties(blender_bench_place_gui_3x PROPERTIES
      ENVIRONMENT "DGPC_ADDON_PATH=${CMAKE_BINARY_DIR}/addon;LIBGL_ALWAYS_SOFTWARE=1" TIMEOUT 300)
    # The stack's undo in the real GUI: every stack operator, as the panel runs it, is one
    # undo step (Object and Edit Mode); the panel's labels fit the default sidebar.
    add_test(NAME blender_gui_review_3x COMMAND ${DGPC_XVFB_RUN} -a -s "-screen 0 1280x800x24" ${DGPC_BLENDER}
      --factory-startup --enable-event-simulate --python ${CMAKE_CURRENT_SOURCE_DIR}/blender/gui_review.py)
    set_tests_properties(blender_gui_review_3x PROPERTIES
      ENVIRONMENT "DGPC_ADDON_PATH=${CMAKE_BINARY_DIR}/addon;LIBGL_ALWAYS_SOFTWARE=1"
      TIMEOUT 600)
  else()
    foreach(t blender_gui_3x blender_gui_workflow_3x blender_gui_review_3x blender_bench_place_gui_3x)
      add_test(NAME ${t} COMMAND sh -c "echo '${t}: skipped: no xvfb-run (scripts/setup.sh installs xvfb)'; exit 77")
      set_tests_properties(${t} PROPERTIES SKIP_RETURN_CODE 77)
    endforeach()
  endif()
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
