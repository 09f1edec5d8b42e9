# SPDX-License-Identifier: BSD-3-Clause
find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per library target, named after it; the sources mirror the modules
# (test/<module>/). The simulator is the tests' source of scans with known geometry.
function(scanfeat_add_tests name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;ENV" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SCANFEAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(T_ENV)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${T_ENV}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

scanfeat_add_tests(scanfeat_core_tests
  SOURCES
    core/test_scan.cpp
    core/test_number_list.cpp
    preprocessing/test_preprocess.cpp
    segmentation/test_adaptive_breakpoint.cpp
    segmentation/test_segmenters.cpp
    features/test_adaptive_curvature.cpp
    fitting/test_line_fit.cpp
    fitting/test_circle_fit.cpp
    fitting/test_fitters.cpp
    fitting/test_sac_models.cpp
    landmarks/test_corners.cpp
    landmarks/test_landmark_pipeline.cpp
    landmarks/test_scan_extractor.cpp
    landmarks/test_line_quality.cpp
  LIBS scanfeat_core scanfeat_simulation)
scanfeat_add_tests(scanfeat_io_tests
  SOURCES io/test_io.cpp io/test_readers.cpp
  LIBS scanfeat_io scanfeat_simulation nlohmann_json::nlohmann_json)
scanfeat_add_tests(scanfeat_simulation_tests
  SOURCES simulation/test_simulator.cpp evaluation/test_repeatability.cpp
          evaluation/test_evaluator.cpp
  LIBS scanfeat_simulation)

scanfeat_add_tests(scanfeat_slam_tests
  SOURCES slam/test_slam.cpp slam/test_scan_matched_odometry.cpp slam/test_trajectory_smoother.cpp
  LIBS scanfeat_slam scanfeat_simulation)

# Pictures need VTK and an X display (started by the renderer when there is none).
# OpenGL drivers that Mesa loads and unloads leave allocations LeakSanitizer cannot attribute
# (no frames to suppress by): leak checks are off for the tests that render.
set(SCANFEAT_RENDER_ENV "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
scanfeat_add_tests(scanfeat_visualization_tests
  SOURCES visualization/test_render.cpp
  LIBS scanfeat_visualization scanfeat_simulation ${VTK_LIBRARIES}
  ENV "${SCANFEAT_RENDER_ENV}")
vtk_module_autoinit(TARGETS scanfeat_visualization_tests MODULES ${VTK_LIBRARIES})

add_executable(png_check support/png_check.cpp)
target_link_libraries(png_check PRIVATE ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS png_check MODULES ${VTK_LIBRARIES})

add_executable(write_test_bag support/write_test_bag.cpp)
add_executable(pcd_compress support/pcd_compress.cpp)
target_include_directories(pcd_compress SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(pcd_compress PRIVATE ${PCL_IO_LIBRARIES} ${PCL_COMMON_LIBRARIES})
if(SCANFEAT_BUILD_APPS)
  add_test(NAME cli_end_to_end
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/cli_test.sh $<TARGET_FILE:scanfeat_app>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli $<TARGET_FILE:write_test_bag>
                   $<TARGET_FILE:pcd_compress>)
endif()
if(SCANFEAT_BUILD_APPS)
  add_test(NAME malformed_files
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/bad_files_test.sh $<TARGET_FILE:scanfeat_app>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/bad)
  add_test(NAME json_schema
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/schema_test.sh $<TARGET_FILE:scanfeat_app>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/schema)
  set(SCANFEAT_SOAK_MAX_MB 200)
  if(CMAKE_CXX_FLAGS MATCHES "sanitize=address")
    set(SCANFEAT_SOAK_MAX_MB 1024)  # AddressSanitizer's shadow memory and quarantine
  endif()
  add_test(NAME soak
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/soak_test.sh $<TARGET_FILE:scanfeat_app>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/soak ${SCANFEAT_SOAK_MAX_MB})
  add_test(NAME pictures_and_report
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/report_test.sh $<TARGET_FILE:scanfeat_app>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/report $<TARGET_FILE:png_check>)
  set_tests_properties(pictures_and_report PROPERTIES ENVIRONMENT "${SCANFEAT_RENDER_ENV}")
endif()
add_test(NAME install_and_find_package
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${CMAKE_CURRENT_BINARY_DIR}/consumer
                 "-DCMAKE_CXX_FLAGS=${CMAKE_CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}")
if(SCANFEAT_BUILD_APPS)
  # The output of `scanfeat extract` on data/ and the shared logs against recorded digests.
  add_test(NAME extract_output_digest
           COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/output-digest.sh $<TARGET_FILE:scanfeat_app>)
endif()
add_test(NAME find_package_core_without_vtk
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer_core_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_SOURCE_DIR}/consumer_core ${CMAKE_CURRENT_BINARY_DIR}/consumer_core
                 "-DCMAKE_CXX_FLAGS=${CMAKE_CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}")
# The Python module (python/) with pytest, by the interpreter it was built for.
if(TARGET _scanfeat AND SCANFEAT_BUILD_APPS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy, matplotlib, distributed"
                  RESULT_VARIABLE scanfeat_no_pytest OUTPUT_QUIET ERROR_QUIET)
  if(scanfeat_no_pytest)
    message(WARNING "scanfeat: the Python tests need python3-pytest, python3-numpy, "
                    "python3-matplotlib and python3-distributed (scripts/deps.sh installs them)")
  else()
    add_test(NAME python
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python PROPERTIES ENVIRONMENT
      "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${PROJECT_BINARY_DIR}/python;SCANFEAT_BIN=$<TARGET_FILE:scanfeat_app>;SCANFEAT_WRITE_BAG=$<TARGET_FILE:write_test_bag>;SCANFEAT_SOURCE_DIR=${PROJECT_SOURCE_DIR};${SCANFEAT_RENDER_ENV}")
  endif()
endif()
# Module include order (no cycles) and licence identifiers.
add_test(NAME source_layout COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-layout.sh)
