vdt_add_test(render vdt::render)

# stb_image.h reads PNGs back; epoxy lets a test bind its own framebuffer.
pkg_check_modules(VDT_TEST_EPOXY REQUIRED IMPORTED_TARGET epoxy)
target_include_directories(test_render SYSTEM PRIVATE ${VDT_STB_INCLUDE_DIR})
target_link_libraries(test_render PRIVATE PkgConfig::VDT_TEST_EPOXY)

# The headless tests once more with Mesa told to default to the surfaceless
# platform and no display variables at all, as on a CI machine.
add_test(NAME render.surfaceless_environment
         COMMAND test_render --gtest_filter=HeadlessContext*:Renderer*)
set_tests_properties(render.surfaceless_environment PROPERTIES
  TIMEOUT 600
  ENVIRONMENT "EGL_PLATFORM=surfaceless"
  ENVIRONMENT_MODIFICATION "DISPLAY=unset:;WAYLAND_DISPLAY=unset:")

# `vdt render --program` end to end (render_cli_test.cpp): the program is built
# and saved with vdt::program, then vdt runs as a subprocess.
target_link_libraries(test_render PRIVATE vdt::program)
add_dependencies(test_render vdt)
