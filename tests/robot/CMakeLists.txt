find_package(urdfdom REQUIRED)
vdt_add_test(robot vdt::robot urdfdom::urdfdom_model vdt::test_allocation_counter)
