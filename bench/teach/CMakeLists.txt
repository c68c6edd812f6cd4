add_executable(bench_teach teach_bench.cpp)
target_link_libraries(bench_teach PRIVATE vdt::teach benchmark::benchmark)
