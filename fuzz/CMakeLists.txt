# libFuzzer targets, one per parser (built with -DVDT_FUZZ=ON and clang; see
# scripts/fuzz.sh). Each links only the libraries its parser needs.
function(vdt_add_fuzzer name)
  add_executable(fuzz_${name} ${name}_fuzz.cpp ${ARGN})
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endfunction()

vdt_add_fuzzer(scene)
target_link_libraries(fuzz_scene PRIVATE vdt::world)
vdt_add_fuzzer(trace_line)
target_link_libraries(fuzz_trace_line PRIVATE vdt::hand)
vdt_add_fuzzer(stream)
target_link_libraries(fuzz_stream PRIVATE vdt::hand)
vdt_add_fuzzer(landmarks)
target_link_libraries(fuzz_landmarks PRIVATE vdt::hand)
vdt_add_fuzzer(program)
target_link_libraries(fuzz_program PRIVATE vdt::program)
vdt_add_fuzzer(journal)
target_link_libraries(fuzz_journal PRIVATE vdt::program)
vdt_add_fuzzer(robot)
target_link_libraries(fuzz_robot PRIVATE vdt::robot)
vdt_add_fuzzer(movemaster)
target_link_libraries(fuzz_movemaster PRIVATE vdt::movemaster)
# The script parser is compiled on its own: the GUI library around it needs
# OpenGL, which the parser does not.
vdt_add_fuzzer(gui_script ${PROJECT_SOURCE_DIR}/apps/gui/script.cpp)
target_include_directories(fuzz_gui_script PRIVATE ${PROJECT_SOURCE_DIR}/apps/gui)
target_link_libraries(fuzz_gui_script PRIVATE vdt::core)
vdt_add_fuzzer(session)
target_link_libraries(fuzz_session PRIVATE vdt::workflow)
# The serial line reader of the drive-unit emulator (line splitter, RFC 2217
# decoding), compiled on its own: the emulator around it needs the simulation.
vdt_add_fuzzer(serial_line ${PROJECT_SOURCE_DIR}/src/vdt/driveunit/line_splitter.cpp
  ${PROJECT_SOURCE_DIR}/src/vdt/driveunit/rfc2217.cpp ${PROJECT_SOURCE_DIR}/src/vdt/driveunit/serial.cpp)
target_link_libraries(fuzz_serial_line PRIVATE vdt::core)
vdt_add_fuzzer(http_head)
target_link_libraries(fuzz_http_head PRIVATE vdt::hand)
