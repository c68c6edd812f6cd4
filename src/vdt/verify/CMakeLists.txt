# vdt_verify: verification of taught programs by replay on sim (no teach).
add_library(vdt_verify verify.cpp)
add_library(vdt::verify ALIAS vdt_verify)
target_link_libraries(vdt_verify PUBLIC vdt::sim)
