# vdt_robot: the robot description (nine-component hierarchy) and its kinematics.
add_library(vdt_robot robot_model.cpp kinematics.cpp)
add_library(vdt::robot ALIAS vdt_robot)
target_link_libraries(vdt_robot PUBLIC vdt::core)
