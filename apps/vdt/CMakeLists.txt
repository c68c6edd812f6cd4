# The vdt command-line tool: a thin client of the libraries.
add_executable(vdt main.cpp cli_util.cpp cmd_kinematics.cpp)
target_link_libraries(vdt PRIVATE vdt::robot CLI11::CLI11)
# Programs: vdt export, import, refine.
target_sources(vdt PRIVATE cmd_program.cpp)
target_link_libraries(vdt PRIVATE vdt::program)
# Teaching: vdt teach.
target_sources(vdt PRIVATE cmd_teach.cpp)
target_link_libraries(vdt PRIVATE vdt::teach)
target_compile_definitions(vdt PRIVATE VDT_VERSION="${PROJECT_VERSION}")
