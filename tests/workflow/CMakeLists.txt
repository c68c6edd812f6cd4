vdt_add_test(workflow vdt::workflow vdt::experiment)
