# vdt_program: taught programs -- file format, journal, refinement, the clock
# of a program's moves and any arm's trajectory export. No robot language:
# MOVEMASTER is vdt::movemaster. One source per line so the list is easy to
# extend.
set(vdt_program_sources
  program_json.cpp
  program_io.cpp
  journal.cpp
  refine.cpp
  timing.cpp
  segment.cpp
  trajectory_export.cpp
)
add_library(vdt_program ${vdt_program_sources})
add_library(vdt::program ALIAS vdt_program)
target_link_libraries(vdt_program PUBLIC vdt::robot)
