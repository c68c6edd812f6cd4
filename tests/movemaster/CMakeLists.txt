vdt_add_test(movemaster vdt::movemaster)
