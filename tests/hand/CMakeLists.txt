vdt_add_test(hand vdt::hand)
