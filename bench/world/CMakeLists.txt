# The cost of the UR5's self-collision pairs in RobotCollisionRules::first_collision,
# against the same UR5 without them and the RV-M1 (which has none), in the same run.
add_executable(bench_self_collision self_collision_bench.cpp)
target_link_libraries(bench_self_collision PRIVATE vdt::world benchmark::benchmark)
target_compile_definitions(bench_self_collision PRIVATE VDT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
