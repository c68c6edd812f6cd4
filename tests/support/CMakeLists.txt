# vdt_test_support: what several test files need (trace, scene and program builders, a
# CLI runner, temporary folders), instead of copies in each.
add_library(vdt_test_support STATIC support.cpp)
add_library(vdt::test_support ALIAS vdt_test_support)
target_include_directories(vdt_test_support PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(vdt_test_support PUBLIC vdt::world vdt::hand vdt::program GTest::gtest)
target_compile_definitions(vdt_test_support PRIVATE VDT_CLI_PATH="$<TARGET_FILE:vdt>")
