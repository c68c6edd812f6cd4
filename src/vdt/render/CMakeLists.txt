# vdt_render: OpenGL 3.3 core renderer of generic draw lists (boxes, cylinders,
# spheres, lines, a table), headless EGL context, PNG output. Knows nothing of
# robots or scenes; depends on vdt::core and the GL libraries only.
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
find_path(VDT_STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)

add_library(vdt_render
  draw_list.cpp
  camera.cpp
  renderer.cpp
  shaders.cpp
  headless_context.cpp
  current_context.cpp
  png.cpp)
add_library(vdt::render ALIAS vdt_render)
target_include_directories(vdt_render PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_include_directories(vdt_render SYSTEM PRIVATE ${VDT_STB_INCLUDE_DIR})
target_link_libraries(vdt_render PUBLIC vdt::core PRIVATE PkgConfig::EPOXY)
