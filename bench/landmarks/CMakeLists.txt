# BM_LandmarksToSample: one browser landmark frame mapped to a hand sample
# (goal under 5 us a frame), and the whole path of a message (parse, map,
# trace line, stream gate) beside it.
add_executable(bench_landmarks landmarks_bench.cpp)
target_include_directories(bench_landmarks PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bench_landmarks PRIVATE vdt::hand benchmark::benchmark)
