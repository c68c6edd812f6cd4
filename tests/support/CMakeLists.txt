# vdt_test_support: what several test files need (trace, scene and program builders, a
# CLI runner, temporary folders, an HTTP/HTTPS/WebSocket client, file bytes, bad-input
# messages, pixel colours, the PNG reader, points from JSON), instead of copies in each.
find_package(OpenSSL 3 REQUIRED)
add_library(vdt_test_support STATIC support.cpp web_client.cpp browser_page.cpp devtools.cpp)
add_library(vdt::test_support ALIAS vdt_test_support)
target_include_directories(vdt_test_support PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(vdt_test_support PUBLIC vdt::world vdt::hand vdt::program GTest::gtest
                                              PRIVATE OpenSSL::SSL)
target_compile_definitions(vdt_test_support PRIVATE VDT_CLI_PATH="$<TARGET_FILE:vdt>"
                                                   VDT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# vdt_test_allocation_counter: the malloc hook of allocation_counter.hpp, an object library
# so that a test binary linking it always carries the hook (only the binaries that ask).
add_library(vdt_test_allocation_counter OBJECT allocation_counter.cpp)
add_library(vdt::test_allocation_counter ALIAS vdt_test_allocation_counter)
target_include_directories(vdt_test_allocation_counter PUBLIC ${PROJECT_SOURCE_DIR}/tests)
