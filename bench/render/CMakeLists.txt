# BM_RenderFrame: a 1280 x 720 frame of ~60 primitives, headless (llvmpipe on a
# machine without GPU), reported as frames per second and as a ratio to a
# 60 fps budget.
add_executable(bench_render render_bench.cpp)
target_link_libraries(bench_render PRIVATE vdt::render benchmark::benchmark benchmark::benchmark_main)
