# vdt_world: the scene file, its objects and collision queries on FCL.
add_library(vdt_world scene.cpp collision.cpp)
add_library(vdt::world ALIAS vdt_world)
target_link_libraries(vdt_world PUBLIC vdt::robot PRIVATE fcl)
