vdt_add_test(hand vdt::hand)

# vdt_add_test globs ${CMAKE_CURRENT_SOURCE_DIR}/<module>/*_test.cpp, which seen
# from this directory is tests/hand/hand/; add this directory's tests when it
# found none (harmless once the glob looks in the right place).
get_target_property(hand_test_sources test_hand SOURCES)
if(NOT hand_test_sources)
  file(GLOB hand_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  target_sources(test_hand PRIVATE ${hand_test_sources})
endif()
