# vdt_world: the scene file, its objects (meshes read with assimp) and
# collision queries on FCL.
find_package(assimp REQUIRED)
add_library(vdt_world scene.cpp mesh.cpp collision.cpp collision_depth.cpp
            self_collision.cpp)
add_library(vdt::world ALIAS vdt_world)
target_link_libraries(vdt_world PUBLIC vdt::robot PRIVATE fcl assimp::assimp)
