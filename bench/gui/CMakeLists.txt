# BM_GuiFrames: frames per second of `vdt gui` at 1280 x 720 on the default
# and experiment scenes (run as a subprocess under xvfb-run -a when there is
# no DISPLAY), reported with the ratio to the 60 fps budget.
add_executable(bench_gui gui_bench.cpp)
target_link_libraries(bench_gui PRIVATE benchmark::benchmark benchmark::benchmark_main nlohmann_json::nlohmann_json)
target_compile_definitions(bench_gui PRIVATE VDT_CLI_PATH="$<TARGET_FILE:vdt>" VDT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(bench_gui vdt)
