add_executable(bench_program refine_bench.cpp)
target_link_libraries(bench_program PRIVATE vdt::program benchmark::benchmark)
