vdt_add_test(hand vdt::hand)
# The SpaceMouse tests build libspnav events and act as a fake spacenavd.
if(TARGET test_hand)
  target_include_directories(test_hand PRIVATE ${SPNAV_INCLUDE_DIR})
endif()
