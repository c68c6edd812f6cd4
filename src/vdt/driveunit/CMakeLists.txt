# vdt_driveunit: the drive-unit emulator (the unit's state machine of
# vdt::movemaster on the simulated arm in a scene), pseudo-terminals and serial
# ports for vdt drive-unit and vdt send.
set(vdt_driveunit_sources
  scene_arm.cpp
  emulator.cpp
  serial.cpp
  line_splitter.cpp
  rfc2217.cpp
)
add_library(vdt_driveunit ${vdt_driveunit_sources})
add_library(vdt::driveunit ALIAS vdt_driveunit)
target_link_libraries(vdt_driveunit PUBLIC vdt::sim vdt::movemaster)
