# SPDX-License-Identifier: BSD-3-Clause
cmake_minimum_required(VERSION 3.16)
# C is required: PCL's VTK lookup asks for MPI::MPI_C.
project(scanfeat VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(SCANFEAT_BUILD_APPS "Build the scanfeat command" ON)
option(SCANFEAT_BUILD_TESTS "Build the tests" ON)
option(SCANFEAT_BUILD_BENCH "Build the benchmarks" ON)

find_package(PCL 1.10 REQUIRED COMPONENTS common io sample_consensus)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

include(GNUInstallDirs)

add_library(scanfeat
  src/scan.cpp
  src/math.cpp
  src/adaptive_breakpoint.cpp
  src/adaptive_curvature.cpp
  src/segmenters.cpp
  src/line_fit.cpp
  src/line_fitters.cpp
  src/circle_fit.cpp
  src/circle_fitters.cpp
  src/fit_by_method.cpp
  src/ellipse_fit.cpp
  src/inscribed_angle.cpp
  src/corners.cpp
  src/landmark_params.cpp
  src/landmark_pipeline.cpp
  src/instantiations.cpp
  src/io_pcd.cpp
  src/io_carmen.cpp
  src/io_rosbag.cpp
  src/io_json.cpp
  src/io_config.cpp
  src/io_csv.cpp
  src/io_scan_reader.cpp
  src/preprocess.cpp
  src/scan_view.cpp
  src/scene.cpp
  src/simulator.cpp
  src/scenes.cpp
  src/evaluator.cpp
  src/repeatability.cpp
  src/segmentation_evaluator.cpp
)
add_library(scanfeat::scanfeat ALIAS scanfeat)
target_include_directories(scanfeat PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(scanfeat SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_link_libraries(scanfeat
  PUBLIC Eigen3::Eigen ${PCL_COMMON_LIBRARIES} ${PCL_SAMPLE_CONSENSUS_LIBRARIES}
  PRIVATE ${PCL_IO_LIBRARIES} yaml-cpp nlohmann_json::nlohmann_json)
target_compile_options(scanfeat PRIVATE -Wall -Wextra)

# Off-screen rendering and charts (VTK through an X display; Xvfb is started when needed).
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel RenderingCore RenderingOpenGL2
  RenderingFreeType RenderingAnnotation RenderingContext2D RenderingContextOpenGL2 ChartsCore
  ViewsContext2D IOImage InteractionStyle)
find_package(X11 REQUIRED)
add_library(scanfeat_visualization src/landmark_renderer.cpp src/charts.cpp src/display.cpp)
add_library(scanfeat::visualization ALIAS scanfeat_visualization)
set_target_properties(scanfeat_visualization PROPERTIES EXPORT_NAME visualization)
target_link_libraries(scanfeat_visualization PUBLIC scanfeat PRIVATE ${VTK_LIBRARIES} X11::X11)
target_compile_options(scanfeat_visualization PRIVATE -Wall -Wextra)
vtk_module_autoinit(TARGETS scanfeat_visualization MODULES ${VTK_LIBRARIES})

if(SCANFEAT_BUILD_APPS)
  find_package(CLI11 REQUIRED)
  add_executable(scanfeat_app
    apps/main.cpp apps/common.cpp apps/batch.cpp apps/output.cpp apps/cmd_extract.cpp apps/cmd_simulate.cpp apps/cmd_evaluate.cpp
    apps/cmd_segment.cpp apps/cmd_render.cpp apps/cmd_report.cpp apps/cmd_repeatability.cpp)
  set_target_properties(scanfeat_app PROPERTIES OUTPUT_NAME scanfeat)
  find_package(Threads REQUIRED)
  target_link_libraries(scanfeat_app PRIVATE scanfeat scanfeat_visualization CLI11::CLI11 nlohmann_json::nlohmann_json
    Threads::Threads)
  target_compile_options(scanfeat_app PRIVATE -Wall -Wextra)
  install(TARGETS scanfeat_app RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

option(SCANFEAT_BUILD_EXAMPLES "Build the examples" ON)
option(SCANFEAT_BUILD_FUZZERS "Build the fuzz targets (replay drivers, or libFuzzer with SCANFEAT_FUZZ_ENGINE)" ON)
option(SCANFEAT_FUZZ_ENGINE "Link the fuzz targets with libFuzzer (clang, -fsanitize=fuzzer-no-link in the flags)" OFF)
if(SCANFEAT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
if(SCANFEAT_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(SCANFEAT_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
if(SCANFEAT_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()

# Package config so that find_package(scanfeat) works after cmake --install.
include(CMakePackageConfigHelpers)
install(TARGETS scanfeat scanfeat_visualization EXPORT scanfeatTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT scanfeatTargets NAMESPACE scanfeat::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/scanfeat)
configure_package_config_file(cmake/scanfeatConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/scanfeatConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/scanfeat)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/scanfeatConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/scanfeatConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/scanfeatConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/scanfeat)
