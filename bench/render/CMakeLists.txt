# BM_RenderFrame: a 1280 x 720 frame of ~60 primitives, headless (llvmpipe on a
# machine without GPU), reported as frames per second and as a ratio to a
# 60 fps budget. BM_RenderScene: the bundled scenes at the teaching window's
# settings and view size, against the same budget.
add_executable(bench_render render_bench.cpp scene_bench.cpp)
target_link_libraries(bench_render PRIVATE vdt::render vdt::viz vdt::teach vdt::world
                                           benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(bench_render PRIVATE VDT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
