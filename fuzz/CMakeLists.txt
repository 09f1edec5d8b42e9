# SPDX-License-Identifier: BSD-3-Clause
# Fuzz targets. With clang and SCANFEAT_FUZZ_ENGINE=ON they link libFuzzer (scripts/fuzz.sh);
# otherwise each links a replay driver and the test suite runs it over the committed corpus.
set(SCANFEAT_FUZZ_TARGETS carmen pcd rosbag mcap csv config pipeline)
foreach(t ${SCANFEAT_FUZZ_TARGETS})
  if(SCANFEAT_FUZZ_ENGINE)
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${t} fuzz_${t}.cpp replay_main.cpp)
  endif()
  target_link_libraries(fuzz_${t} PRIVATE scanfeat)
  if(SCANFEAT_BUILD_TESTS AND NOT SCANFEAT_FUZZ_ENGINE)
    add_test(NAME fuzz_corpus_${t} COMMAND fuzz_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  endif()
endforeach()
