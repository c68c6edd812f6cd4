vdt_add_test(verify vdt::verify vdt::teach vdt::movemaster)
target_include_directories(test_verify PRIVATE ${PROJECT_SOURCE_DIR}/tests)
