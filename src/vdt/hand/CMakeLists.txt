# vdt_hand: the operator's hand — sensor trace files, the live hand-sample
# stream and its sources (UDP, paced traces, SpaceMouse via libspnav), One Euro
# filtering, grasp gesture recognition and the 19-part hand model. Depends on
# core only (and libspnav for the SpaceMouse).
find_library(SPNAV_LIBRARY spnav REQUIRED)
find_path(SPNAV_INCLUDE_DIR spnav.h REQUIRED)
add_library(vdt_hand trace.cpp one_euro.cpp gesture.cpp hand_model.cpp stream.cpp
                     sample_source.cpp stream_sender.cpp spacemouse.cpp)
add_library(vdt::hand ALIAS vdt_hand)
target_include_directories(vdt_hand PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_include_directories(vdt_hand PRIVATE ${SPNAV_INCLUDE_DIR})
target_link_libraries(vdt_hand PUBLIC vdt::core PRIVATE ${SPNAV_LIBRARY})
