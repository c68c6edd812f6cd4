find_package(orocos_kdl REQUIRED)
add_executable(bench_kinematics kinematics_bench.cpp)
target_link_libraries(bench_kinematics PRIVATE vdt::robot benchmark::benchmark ${orocos_kdl_LIBRARIES})
target_include_directories(bench_kinematics PRIVATE ${orocos_kdl_INCLUDE_DIRS})
