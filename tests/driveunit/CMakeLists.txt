vdt_add_test(driveunit vdt::driveunit)
