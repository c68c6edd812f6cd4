vdt_add_test(hand vdt::hand)
# The SpaceMouse tests build libspnav events and act as a fake spacenavd; the
# browser source's tests use civetweb's HTTP and WebSocket client.
if(TARGET test_hand)
  target_include_directories(test_hand PRIVATE ${SPNAV_INCLUDE_DIR} ${CIVETWEB_INCLUDE_DIR})
  target_link_libraries(test_hand PRIVATE ${CIVETWEB_LIBRARY})
endif()
