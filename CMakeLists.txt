cmake_minimum_required(VERSION 3.25)
project(vdt VERSION 0.1.0 LANGUAGES C CXX)

# One library target per module under src/vdt/<module>; the linker enforces the
# dependency order written down in docs/architecture.md.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VDT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(VDT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
set(VDT_SKIP_MODULES "" CACHE STRING "Modules to leave out (a development aid while a module is being written)")
option(VDT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VDT_LONG_TESTS "Also register the long tests (label long): the 300-seed differential test" OFF)
option(VDT_FUZZ "Build only the parsers' libraries and their libFuzzer targets (fuzz/; clang)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
if(VDT_SANITIZE)
  # -O1 -g1 (after, so over, the build type's -O and -g): the optimisation
  # AddressSanitizer recommends, and line tables for its stack traces without
  # full debug info; half the compile time of -O2 -g.
  add_compile_options(-O1 -g1 -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(VDT_FUZZ)
  # Every library instrumented for libFuzzer, ASan and UBSan; fuzz/ links the
  # fuzzer's main. Only the libraries the parsers need are configured.
  add_compile_options(-O1 -g1 -fsanitize=fuzzer-no-link,address,undefined
                      -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fcl REQUIRED)
find_package(PkgConfig REQUIRED)

# Where the shipped data (robot descriptions, scenes) lives; the library looks
# here unless VDT_DATA_DIR is set in the environment.
set(VDT_SOURCE_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")

add_subdirectory(src/vdt/core)
add_subdirectory(src/vdt/robot)
if(VDT_FUZZ)
  # The session reader (workflow) needs teaching, verification and physics
  # (workflow::verify_task).
  foreach(module IN ITEMS hand world program movemaster sim teach verify physics workflow)
    add_subdirectory(src/vdt/${module})
  endforeach()
  add_subdirectory(fuzz)
  return()
endif()
foreach(module IN ITEMS hand world render program movemaster sim teach viz verify physics workflow experiment driveunit)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/src/vdt/${module}/CMakeLists.txt" AND NOT module IN_LIST VDT_SKIP_MODULES)
    add_subdirectory(src/vdt/${module})
  endif()
endforeach()
add_subdirectory(apps/gui)
add_subdirectory(apps/vdt)

if(VDT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(VDT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
