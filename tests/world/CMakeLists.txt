vdt_add_test(world vdt::world)
