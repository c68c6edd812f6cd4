add_executable(bench_memory memory_bench.cpp)
target_link_libraries(bench_memory PRIVATE vdt::hand vdt::robot benchmark::benchmark)
target_compile_definitions(bench_memory PRIVATE VDT_CLI_PATH="$<TARGET_FILE:vdt>")
add_dependencies(bench_memory vdt)
