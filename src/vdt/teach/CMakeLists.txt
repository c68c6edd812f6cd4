# vdt_teach: the direct-teaching session (binding, IK per sample, contacts,
# gripper, auxiliary lines, recording).
add_library(vdt_teach session.cpp aux_lines.cpp live.cpp)
add_library(vdt::teach ALIAS vdt_teach)
target_link_libraries(vdt_teach PUBLIC vdt::sim vdt::hand)
