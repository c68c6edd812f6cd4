# vdt::gui: the window's input, camera, script, controller and replay, and
# `vdt gui` end to end (run as a subprocess). The window needs an X display:
# every test runs under `xvfb-run -a` (the test executable is the emulator's
# argument, so `ctest` alone works on a machine without a display), one at a
# time (RESOURCE_LOCK), since parallel xvfb-run -a can race for a display.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
find_path(VDT_GUI_TEST_STB_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
find_program(VDT_XVFB_RUN xvfb-run REQUIRED)
add_executable(test_gui ${sources})
target_link_libraries(test_gui PRIVATE vdt::gui vdt::test_support GTest::gtest GTest::gtest_main)
target_include_directories(test_gui SYSTEM PRIVATE ${VDT_GUI_TEST_STB_DIR})
target_compile_definitions(test_gui PRIVATE
  VDT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  VDT_SOURCE_DATA_DIR="${VDT_SOURCE_DATA_DIR}"
  VDT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  VDT_CLI_PATH="$<TARGET_FILE:vdt>")
add_dependencies(test_gui vdt)
set_target_properties(test_gui PROPERTIES CROSSCOMPILING_EMULATOR "${VDT_XVFB_RUN};-a;-s;-screen 0 1600x1000x24")
# Under the sanitizers (scripts/test.sh --sanitize), LeakSanitizer does not
# read threads' TLS here: Mesa's GL driver, loaded and unloaded with the
# window, leaves a stale dynamic-TLS entry that LSan's at-exit scan follows
# and crashes on ("Tracer caught signal 11", "DTLS 14 at 0x1ee2-...": about
# one run in two of gui.ProgramEdit.AWaypointLetGoRightAfterTheMoveEndsWhereTheHandWas
# under ctest). Without TLS as roots LSan is stricter, not looser: what it
# then reports (glibc's dlopen scope array, add_to_global_resize) is in
# scripts/lsan.supp.
gtest_discover_tests(test_gui TEST_PREFIX "gui." DISCOVERY_TIMEOUT 120
  PROPERTIES TIMEOUT 900 RESOURCE_LOCK xvfb
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/scripts/lsan.supp:use_tls=0")
