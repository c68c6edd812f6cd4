vdt_add_test(sim vdt::sim)
