# vdt_hand: the operator's hand — sensor trace files, One Euro filtering,
# grasp gesture recognition and the 19-part hand model. Depends on core only.
add_library(vdt_hand trace.cpp one_euro.cpp gesture.cpp hand_model.cpp)
add_library(vdt::hand ALIAS vdt_hand)
target_include_directories(vdt_hand PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(vdt_hand PUBLIC vdt::core)
