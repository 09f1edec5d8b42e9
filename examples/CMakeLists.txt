# SPDX-License-Identifier: BSD-3-Clause
find_package(PCL 1.10 REQUIRED COMPONENTS common io filters)
add_executable(example_passthrough_extract passthrough_extract.cpp)
target_link_libraries(example_passthrough_extract PRIVATE scanfeat scanfeat_visualization ${PCL_FILTERS_LIBRARIES}
  ${PCL_IO_LIBRARIES})
if(SCANFEAT_BUILD_TESTS)
  add_test(NAME example_passthrough_extract
           COMMAND example_passthrough_extract ${PROJECT_SOURCE_DIR}/data/real/intel_0100.pcd 5
                   ${CMAKE_CURRENT_BINARY_DIR}/near.png)
  set_tests_properties(example_passthrough_extract PROPERTIES PASS_REGULAR_EXPRESSION "[1-9][0-9]* lines.*picture in"
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()
