# Benchmarks compare against a peer or a physical budget in the same run and
# report the ratio; they are not tests.
foreach(module IN ITEMS robot world teach verify physics program render gui live memory landmarks driveunit parsers browser)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt" AND NOT module IN_LIST VDT_SKIP_MODULES)
    add_subdirectory(${module})
  endif()
endforeach()
