# SPDX-License-Identifier: BSD-3-Clause
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(scanfeat_tests
  test_scan.cpp
  test_adaptive_breakpoint.cpp
  test_adaptive_curvature.cpp
  test_line_fit.cpp
  test_circle_fit.cpp
  test_corners.cpp
  test_landmark_pipeline.cpp
  test_io.cpp
  test_simulator.cpp
  test_segmenters.cpp
  test_fitters.cpp
  test_sac_models.cpp
  test_preprocess.cpp
  test_readers.cpp
  test_repeatability.cpp
  test_scan_extractor.cpp
)
target_link_libraries(scanfeat_tests PRIVATE scanfeat GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(scanfeat_tests PRIVATE SCANFEAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(scanfeat_tests DISCOVERY_TIMEOUT 60)

# Pictures need VTK and an X display (started by the renderer when there is none).
add_executable(scanfeat_render_tests test_render.cpp)
target_link_libraries(scanfeat_render_tests PRIVATE scanfeat_visualization scanfeat_simulation ${VTK_LIBRARIES} GTest::gtest_main)
vtk_module_autoinit(TARGETS scanfeat_render_tests MODULES ${VTK_LIBRARIES})
# OpenGL drivers that Mesa loads and unloads leave allocations LeakSanitizer cannot attribute
# (no frames to suppress by): leak checks are off for the tests that render.
set(SCANFEAT_RENDER_ENV "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
gtest_discover_tests(scanfeat_render_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${SCANFEAT_RENDER_ENV}")

add_executable(png_check png_check.cpp)
target_link_libraries(png_check PRIVATE ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS png_check MODULES ${VTK_LIBRARIES})

add_executable(write_test_bag write_test_bag.cpp)
if(SCANFEAT_BUILD_APPS)
  add_test(NAME cli_end_to_end
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:scanfeat_app>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli $<TARGET_FILE:write_test_bag>)
endif()
if(SCANFEAT_BUILD_APPS)
  add_test(NAME malformed_files
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_files_test.sh $<TARGET_FILE:scanfeat_app>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/bad)
  add_test(NAME pictures_and_report
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_test.sh $<TARGET_FILE:scanfeat_app>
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
# Module include order (no cycles) and licence identifiers.
add_test(NAME source_layout COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-layout.sh)
