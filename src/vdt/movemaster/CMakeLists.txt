# vdt_movemaster: the RV-M1's drive-unit language (MOVEMASTER) -- the command
# parser, the unit's state machine, the export with its metadata file and the
# import (an arm's post processor). Any arm's clock stays in vdt::program
# (program/timing.hpp); nothing below this module links it.
set(vdt_movemaster_sources
  movemaster.cpp
  drive_unit.cpp
  export.cpp
  import.cpp
)
add_library(vdt_movemaster ${vdt_movemaster_sources})
add_library(vdt::movemaster ALIAS vdt_movemaster)
target_link_libraries(vdt_movemaster PUBLIC vdt::program)
