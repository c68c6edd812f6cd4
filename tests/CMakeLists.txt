# One test executable per module; each test file is named after the header it tests.
# vdt_add_test(<module> <libs...>) builds tests/<module>/*_test.cpp into test_<module>.
function(vdt_add_test module)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  if(NOT sources)
    message(STATUS "tests/${module}: no test files yet")
    return()
  endif()
  add_executable(test_${module} ${sources})
  target_link_libraries(test_${module} PRIVATE ${ARGN} vdt::test_support GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_${module} PRIVATE
    VDT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    VDT_SOURCE_DATA_DIR="${VDT_SOURCE_DATA_DIR}"
    VDT_CLI_PATH="$<TARGET_FILE:vdt>")
  gtest_discover_tests(test_${module} TEST_PREFIX "${module}." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(support)
foreach(module IN ITEMS core robot hand world render program movemaster sim teach viz verify physics workflow experiment driveunit differential cli gui)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt" AND NOT module IN_LIST VDT_SKIP_MODULES)
    add_subdirectory(${module})
  endif()
endforeach()
