# The vdt command-line tool: a thin client of the libraries.
add_executable(vdt main.cpp cli_util.cpp cmd_kinematics.cpp)
target_link_libraries(vdt PRIVATE vdt::robot CLI11::CLI11)
# Programs: vdt export, import, refine.
target_sources(vdt PRIVATE cmd_program.cpp)
target_link_libraries(vdt PRIVATE vdt::program vdt::movemaster vdt::workflow)
# The paper's experiments: vdt experiment.
target_sources(vdt PRIVATE cmd_experiment.cpp)
# Verification: vdt verify.
target_sources(vdt PRIVATE cmd_verify.cpp)
target_link_libraries(vdt PRIVATE vdt::verify vdt::physics)
# Teaching: vdt teach.
target_sources(vdt PRIVATE cmd_teach.cpp)
target_link_libraries(vdt PRIVATE vdt::workflow)
# The virtual operator: vdt operator.
target_sources(vdt PRIVATE cmd_operator.cpp)
target_link_libraries(vdt PRIVATE vdt::experiment)
# Pictures: vdt render.
target_sources(vdt PRIVATE cmd_render.cpp)
target_link_libraries(vdt PRIVATE vdt::viz)
# The teaching window: vdt gui.
target_sources(vdt PRIVATE cmd_gui.cpp)
target_link_libraries(vdt PRIVATE vdt::gui)
# Live input: vdt stream.
target_sources(vdt PRIVATE cmd_stream.cpp)
# The drive unit: vdt drive-unit, vdt send.
target_sources(vdt PRIVATE cmd_driveunit.cpp)
target_link_libraries(vdt PRIVATE vdt::driveunit)
target_compile_definitions(vdt PRIVATE VDT_VERSION="${PROJECT_VERSION}")
