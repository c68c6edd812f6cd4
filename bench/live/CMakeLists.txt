# BM_LiveLatency and BM_LiveThroughput: live hand samples over UDP on loopback
# into the teaching session (and, for the screen latency, into `vdt gui` run as
# a subprocess under xvfb-run -a when there is no DISPLAY).
add_executable(bench_live live_bench.cpp)
target_link_libraries(bench_live PRIVATE vdt::teach benchmark::benchmark)
target_compile_definitions(bench_live PRIVATE VDT_CLI_PATH="$<TARGET_FILE:vdt>" VDT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(bench_live vdt)
