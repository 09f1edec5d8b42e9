# SPDX-License-Identifier: BSD-3-Clause
# A project that wants the extractor only: scanfeat::core, on a machine without VTK or X11
# (the test disables both lookups), declared with LANGUAGES CXX.
cmake_minimum_required(VERSION 3.16)
project(scanfeat_core_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(scanfeat REQUIRED COMPONENTS core)
if(TARGET scanfeat::visualization OR TARGET scanfeat::io)
  message(FATAL_ERROR "COMPONENTS core brought in other layers")
endif()
add_executable(consumer_core main.cpp)
target_link_libraries(consumer_core PRIVATE scanfeat::core)
