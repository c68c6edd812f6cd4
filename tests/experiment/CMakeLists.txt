vdt_add_test(experiment vdt::experiment)
