# SPDX-License-Identifier: BSD-3-Clause
add_executable(scanfeat_bench bench_pipeline.cpp)
target_link_libraries(scanfeat_bench PRIVATE scanfeat benchmark::benchmark)
target_compile_definitions(scanfeat_bench PRIVATE SCANFEAT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# The fitters' accuracy study (docs/fitting.md; scripts/fitting-study.sh).
add_executable(scanfeat_fitting_study fitting_study.cpp)
target_link_libraries(scanfeat_fitting_study PRIVATE scanfeat scanfeat_visualization)

# Association cost against map size (docs/slam.md).
add_executable(scanfeat_slam_bench bench_slam.cpp)
target_link_libraries(scanfeat_slam_bench PRIVATE scanfeat_slam benchmark::benchmark)
