# vdt_verify: verification of taught programs by replay with the teaching rules.
add_library(vdt_verify verify.cpp)
add_library(vdt::verify ALIAS vdt_verify)
target_link_libraries(vdt_verify PUBLIC vdt::teach)
