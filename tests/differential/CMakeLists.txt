# The differential test (issue 24, item 8): seeded random cells replayed
# geometrically, on MuJoCo and on the drive-unit emulator. The default suite
# runs a few seeds (differential.*); with VDT_LONG_TESTS also all 300 as
# differential.long, label "long", which CI runs (scripts/test.sh --sanitize).
vdt_add_test(differential vdt::physics vdt::driveunit)
add_dependencies(test_differential vdt)
if(VDT_LONG_TESTS AND TARGET test_differential)
  add_test(NAME differential.long COMMAND test_differential)
  set_tests_properties(differential.long PROPERTIES
    ENVIRONMENT "VDT_DIFFERENTIAL_SEEDS=300" LABELS long TIMEOUT 3000)
endif()
