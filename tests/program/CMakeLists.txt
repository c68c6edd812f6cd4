vdt_add_test(program vdt::program)
