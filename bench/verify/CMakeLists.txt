add_executable(bench_verify verify_bench.cpp)
target_link_libraries(bench_verify PRIVATE vdt::verify benchmark::benchmark)
