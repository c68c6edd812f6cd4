# vdt_workflow: the pipelines the clients share (teach from a trace with its
# journal and summary; refine -> verify -> export, the export and its
# metadata written as one pair). The CLI, the GUI's controller and the
# experiment runner call these functions.
add_library(vdt_workflow teach_run.cpp pipeline.cpp edit.cpp workspace.cpp session_file.cpp hand_edit.cpp
            verify_task.cpp)
add_library(vdt::workflow ALIAS vdt_workflow)
target_link_libraries(vdt_workflow PUBLIC vdt::teach vdt::verify vdt::physics vdt::movemaster)
