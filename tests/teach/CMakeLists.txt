vdt_add_test(teach vdt::teach vdt::program vdt::movemaster)
