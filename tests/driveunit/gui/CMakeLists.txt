# vdt drive-unit --gui: the emulator's window (apps/gui/emulator_view.hpp), run
# as a subprocess. The test executable runs under `xvfb-run -a`, so `ctest`
# alone works on a machine without a display.
find_path(VDT_DRIVEUNIT_TEST_STB_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
find_program(VDT_DRIVEUNIT_XVFB_RUN xvfb-run REQUIRED)
add_executable(test_driveunit_gui emulator_view_test.cpp)
target_link_libraries(test_driveunit_gui PRIVATE vdt::core vdt::test_support GTest::gtest GTest::gtest_main)
target_include_directories(test_driveunit_gui SYSTEM PRIVATE ${VDT_DRIVEUNIT_TEST_STB_DIR})
target_compile_definitions(test_driveunit_gui PRIVATE VDT_CLI_PATH="$<TARGET_FILE:vdt>")
add_dependencies(test_driveunit_gui vdt)
set_target_properties(test_driveunit_gui PROPERTIES
  CROSSCOMPILING_EMULATOR "${VDT_DRIVEUNIT_XVFB_RUN};-a;-s;-screen 0 1600x1000x24")
gtest_discover_tests(test_driveunit_gui TEST_PREFIX "driveunit_gui." DISCOVERY_TIMEOUT 120
  PROPERTIES TIMEOUT 300 RESOURCE_LOCK xvfb)
