add_executable(bench_physics physics_bench.cpp)
target_link_libraries(bench_physics PRIVATE vdt::physics benchmark::benchmark)
target_compile_definitions(bench_physics PRIVATE
  VDT_PHYSICS_PROGRAMS_DIR="${PROJECT_SOURCE_DIR}/tests/data/physics")
