# vdt_robot: the robot description (nine-component hierarchy), its kinematics
# and its URDF.
add_library(vdt_robot robot_model.cpp kinematics.cpp urdf.cpp)
add_library(vdt::robot ALIAS vdt_robot)
target_link_libraries(vdt_robot PUBLIC vdt::core)
