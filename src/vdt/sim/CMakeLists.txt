# vdt_sim: the one simulation of the robot cell (motion between waypoints, the
# gripper's close / attach / release / settle, posing the robot and its held
# part, the shared checks and goals, the task). teach, verify and viz use it;
# it uses world and program only.
add_library(vdt_sim gripper.cpp motion.cpp cell.cpp checks.cpp task.cpp)
add_library(vdt::sim ALIAS vdt_sim)
target_link_libraries(vdt_sim PUBLIC vdt::world vdt::program)
