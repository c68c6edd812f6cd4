# vdt_robot: the robot descriptions (the RV-M1's nine-component hierarchy; any
# arm from its URDF), their kinematics and the RV-M1's URDF.
find_package(urdfdom REQUIRED)
add_library(vdt_robot robot_model.cpp kinematics.cpp urdf.cpp urdf_reader.cpp arm_kinematics.cpp arm_model.cpp)
add_library(vdt::robot ALIAS vdt_robot)
target_link_libraries(vdt_robot PUBLIC vdt::core PRIVATE urdfdom::urdfdom_model)
