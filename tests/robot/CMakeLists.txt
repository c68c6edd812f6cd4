vdt_add_test(robot vdt::robot)
