add_executable(scanfeat_bench bench_pipeline.cpp)
target_link_libraries(scanfeat_bench PRIVATE scanfeat benchmark::benchmark)
