vdt_add_test(core vdt::core)
