# SPDX-License-Identifier: BSD-3-Clause
# A project outside scanfeat's tree that uses the installed package.
cmake_minimum_required(VERSION 3.16)
project(scanfeat_consumer LANGUAGES CXX)  # C is not needed, even with VTK behind visualization
set(CMAKE_CXX_STANDARD 17)
find_package(scanfeat REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE scanfeat::scanfeat scanfeat::visualization)
# Another point type through the impl headers.
add_executable(other_point_type other_point_type.cpp)
target_link_libraries(other_point_type PRIVATE scanfeat::core)
