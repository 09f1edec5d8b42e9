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

find_package(PCL 1.10 REQUIRED COMPONENTS common io sample_consensus search registration)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

include(GNUInstallDirs)

# One library per layer; dependencies run one way (docs/architecture.md):
#   core (scan model, segmentation, features, fitting, landmarks, preprocessing)
#     <- io (readers, writers, configuration), simulation (simulator, evaluators),
#        visualization (VTK pictures and charts, optional)
# and the umbrella scanfeat::scanfeat with every layer that was built.
function(scanfeat_add_layer name export_name)
  add_library(${name} ${ARGN})
  add_library(scanfeat::${export_name} ALIAS ${name})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${export_name} OUTPUT_NAME ${name})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
endfunction()

scanfeat_add_layer(scanfeat_core core
  src/core/scan.cpp
  src/core/math.cpp
  src/core/number_list.cpp
  src/core/kinds.cpp
  src/core/laser_scan.cpp
  src/core/instantiations.cpp
  src/segmentation/adaptive_breakpoint.cpp
  src/segmentation/segmenters.cpp
  src/segmentation/instantiations.cpp
  src/features/adaptive_curvature.cpp
  src/features/instantiations.cpp
  src/fitting/line_fit.cpp
  src/fitting/line_fitters.cpp
  src/fitting/two_line_split.cpp
  src/fitting/circle_fit.cpp
  src/fitting/circle_fitters.cpp
  src/fitting/fit_by_method.cpp
  src/fitting/ellipse_fit.cpp
  src/fitting/inscribed_angle.cpp
  src/fitting/instantiations.cpp
  src/preprocessing/preprocess.cpp
  src/preprocessing/motion.cpp
  src/landmarks/corners.cpp
  src/landmarks/landmark_params.cpp
  src/landmarks/landmark_pipeline.cpp
  src/landmarks/line_quality.cpp
  src/landmarks/scan_extractor.cpp
  src/landmarks/instantiations.cpp
)
target_include_directories(scanfeat_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(scanfeat_core SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_link_libraries(scanfeat_core PUBLIC Eigen3::Eigen ${PCL_COMMON_LIBRARIES} ${PCL_SAMPLE_CONSENSUS_LIBRARIES})

scanfeat_add_layer(scanfeat_io io
  src/io/pcd.cpp
  src/io/carmen.cpp
  src/io/rosbag.cpp
  src/io/ros2bag.cpp
  src/io/decompress.cpp
  src/io/json.cpp
  src/io/config.cpp
  src/io/csv.cpp
  src/io/scan_reader.cpp
)
# Bags: ROS 1 chunks (bz2, lz4), MCAP chunks (lz4, zstd; CRC-32 by zlib), rosbag2 SQLite files. Linked by
# path, so that a static scanfeat_io carries them in its link interface without find modules.
foreach(lib bz2 lz4 zstd sqlite3 z)
  find_library(SCANFEAT_LIB_${lib} NAMES ${lib})
  if(NOT SCANFEAT_LIB_${lib})
    message(FATAL_ERROR "lib${lib} not found (scripts/deps.sh installs libbz2-dev liblz4-dev libzstd-dev libsqlite3-dev zlib1g-dev)")
  endif()
endforeach()
target_link_libraries(scanfeat_io PUBLIC scanfeat_core PRIVATE ${PCL_IO_LIBRARIES} yaml-cpp nlohmann_json::nlohmann_json
  ${SCANFEAT_LIB_bz2} ${SCANFEAT_LIB_lz4} ${SCANFEAT_LIB_zstd} ${SCANFEAT_LIB_sqlite3} ${SCANFEAT_LIB_z})

scanfeat_add_layer(scanfeat_simulation simulation
  src/simulation/scene.cpp
  src/simulation/simulator.cpp
  src/simulation/scenes.cpp
  src/evaluation/evaluator.cpp
  src/evaluation/repeatability.cpp
  src/evaluation/segmentation_evaluator.cpp
)
target_link_libraries(scanfeat_simulation PUBLIC scanfeat_core PRIVATE nlohmann_json::nlohmann_json)

# Landmark SLAM: association (FLANN k-d tree), EKF and graph (Ceres) back ends, trajectory
# errors, and the ICP baseline (PCL registration).
find_package(Ceres 2 REQUIRED)
scanfeat_add_layer(scanfeat_slam slam
  src/slam/odometry.cpp
  src/slam/observation.cpp
  src/slam/association.cpp
  src/slam/ekf_slam.cpp
  src/slam/graph_slam.cpp
  src/slam/landmark_slam.cpp
  src/slam/trajectory_error.cpp
  src/slam/icp_odometry.cpp
  src/slam/map_quality.cpp
  src/slam/scan_matched_odometry.cpp
  src/slam/trajectory_smoother.cpp
)
# FLANN is used from its headers only, found through PCL's search component (FLANN::FLANN).
# PCL's registration templates trip GCC 12's -Warray-bounds inside Eigen (a false positive).
set_source_files_properties(src/slam/icp_odometry.cpp PROPERTIES COMPILE_OPTIONS -Wno-array-bounds)
target_link_libraries(scanfeat_slam PUBLIC scanfeat_core PRIVATE Ceres::ceres FLANN::FLANN
  ${PCL_REGISTRATION_LIBRARIES} ${PCL_SEARCH_LIBRARIES} ${PCL_KDTREE_LIBRARIES})

# Off-screen rendering and charts (VTK through an X display; Xvfb is started when needed).
# Without VTK the rest of the library still builds; pictures, the commands and their tests
# need it.
find_package(VTK QUIET COMPONENTS CommonCore CommonDataModel RenderingCore RenderingOpenGL2
  RenderingFreeType RenderingAnnotation RenderingContext2D RenderingContextOpenGL2 ChartsCore
  ViewsContext2D IOImage InteractionStyle)
find_package(X11 QUIET)
if(VTK_FOUND AND X11_FOUND)
  set(SCANFEAT_HAVE_VISUALIZATION ON)
  scanfeat_add_layer(scanfeat_visualization visualization
    src/visualization/scan_view.cpp
    src/visualization/landmark_renderer.cpp
    src/visualization/charts.cpp
    src/visualization/display.cpp)
  target_link_libraries(scanfeat_visualization PUBLIC scanfeat_core PRIVATE ${VTK_LIBRARIES} X11::X11)
  vtk_module_autoinit(TARGETS scanfeat_visualization MODULES ${VTK_LIBRARIES})
else()
  set(SCANFEAT_HAVE_VISUALIZATION OFF)
  message(STATUS "scanfeat: VTK or X11 not found: scanfeat::visualization, the scanfeat command, the "
                 "examples and the tests are not built (install libvtk9-dev and libx11-dev for them)")
  set(SCANFEAT_BUILD_APPS OFF)
  set(SCANFEAT_BUILD_TESTS OFF)
  set(SCANFEAT_BUILD_EXAMPLES OFF)
  set(SCANFEAT_BUILD_BENCH OFF)
endif()

add_library(scanfeat INTERFACE)
add_library(scanfeat::scanfeat ALIAS scanfeat)
target_link_libraries(scanfeat INTERFACE scanfeat_core scanfeat_io scanfeat_simulation scanfeat_slam)
if(SCANFEAT_HAVE_VISUALIZATION)
  target_link_libraries(scanfeat INTERFACE scanfeat_visualization)
endif()

if(SCANFEAT_BUILD_APPS)
  find_package(CLI11 REQUIRED)
  add_executable(scanfeat_app
    apps/main.cpp apps/common.cpp apps/batch.cpp apps/output.cpp apps/cmd_extract.cpp apps/cmd_simulate.cpp apps/cmd_evaluate.cpp
    apps/cmd_segment.cpp apps/cmd_render.cpp apps/cmd_report.cpp apps/cmd_repeatability.cpp
    apps/cmd_slam.cpp)
  set_target_properties(scanfeat_app PROPERTIES OUTPUT_NAME scanfeat)
  find_package(Threads REQUIRED)
  target_link_libraries(scanfeat_app PRIVATE scanfeat scanfeat_slam scanfeat_visualization CLI11::CLI11 nlohmann_json::nlohmann_json
    Threads::Threads)
  target_compile_options(scanfeat_app PRIVATE -Wall -Wextra)
  install(TARGETS scanfeat_app RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

option(SCANFEAT_BUILD_EXAMPLES "Build the examples" ON)
option(SCANFEAT_BUILD_FUZZERS "Build the fuzz targets (replay drivers, or libFuzzer with SCANFEAT_FUZZ_ENGINE)" ON)
option(SCANFEAT_FUZZ_ENGINE "Link the fuzz targets with libFuzzer (clang, -fsanitize=fuzzer-no-link in the flags)" OFF)
# Python bindings (python/): built when pybind11 and the interpreter's headers are found. The
# interpreter is Debian's (/usr/bin/python3) unless Python3_EXECUTABLE says otherwise: its
# numpy, pytest and matplotlib are the ones the tests and examples use.
option(SCANFEAT_BUILD_PYTHON "Build the Python module (pybind11)" ON)
if(SCANFEAT_BUILD_PYTHON AND CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  # The interpreter does not load the sanitizers' runtime first, so an instrumented module
  # cannot be imported.
  message(STATUS "scanfeat: Python module skipped in a sanitizer build")
elseif(SCANFEAT_BUILD_PYTHON)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG QUIET)
  if(Python3_FOUND AND pybind11_FOUND)
    add_subdirectory(python)
  else()
    message(STATUS "scanfeat: Python module skipped (pybind11-dev or python3-dev not found)")
  endif()
endif()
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

# Package config so that find_package(scanfeat [COMPONENTS core io simulation slam visualization])
# works after cmake --install; each component has its own targets file, so a user of core
# needs none of the others' dependencies.
include(CMakePackageConfigHelpers)
set(SCANFEAT_COMPONENTS core io simulation slam)
if(SCANFEAT_HAVE_VISUALIZATION)
  list(APPEND SCANFEAT_COMPONENTS visualization)
endif()
foreach(c ${SCANFEAT_COMPONENTS})
  install(TARGETS scanfeat_${c} EXPORT scanfeat_${c}_targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(EXPORT scanfeat_${c}_targets NAMESPACE scanfeat:: FILE scanfeat-${c}-targets.cmake
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/scanfeat)
endforeach()
install(TARGETS scanfeat EXPORT scanfeat_umbrella_targets)
install(EXPORT scanfeat_umbrella_targets NAMESPACE scanfeat:: FILE scanfeat-umbrella-targets.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/scanfeat)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
configure_package_config_file(cmake/scanfeatConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/scanfeatConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/scanfeat)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/scanfeatConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/scanfeatConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/scanfeatConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/scanfeat)
