vdt_add_test(driveunit vdt::driveunit)
# The emulator's window end to end, under `xvfb-run -a` (one at a time with
# the other window tests: RESOURCE_LOCK xvfb).
add_subdirectory(gui)
